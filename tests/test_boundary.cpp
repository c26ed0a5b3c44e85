#include <gtest/gtest.h>

#include "bspline/boundary.hpp"
#include "bspline/error.hpp"

using namespace bspline;

namespace {
std::string parameter_error(auto&& call) {
  try {
    call();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::parameter) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}
}  // namespace

TEST(Boundary, ParsesTheSpecForms) {
  EXPECT_EQ(parse_boundary("natural"), Boundary::natural());
  EXPECT_EQ(parse_boundary(" periodic "), Boundary::periodic());
  const Boundary clamped = parse_boundary("L1=0.5 R1=-2");
  ASSERT_EQ(clamped.kind, Boundary::Kind::conditions);
  ASSERT_EQ(clamped.conditions.size(), 2u);
  EXPECT_EQ(clamped.conditions[0], (EndCondition{End::left, 1, {0.5}}));
  EXPECT_EQ(clamped.conditions[1], (EndCondition{End::right, 1, {-2.0}}));
  const Boundary vector = parse_boundary("L1=1,0,0 R1=0,1,0");
  EXPECT_EQ(vector.conditions[1].value, (std::vector<double>{0, 1, 0}));
  const Boundary left_only = parse_boundary("L1=0.2 L2=0.1");
  EXPECT_EQ(left_only.conditions[1], (EndCondition{End::left, 2, {0.1}}));
}

TEST(Boundary, TextRoundTrips) {
  for (const char* spec :
       {"natural", "periodic", "L1=0.5 R1=-2", "L1=1,0,0 R1=0,1,0", "L2=0.10000000000000001 R3=1e-300"}) {
    const Boundary b = parse_boundary(spec);
    EXPECT_EQ(parse_boundary(to_string(b)), b) << spec;
  }
}

TEST(Boundary, BadSyntaxNamesTheItem) {
  EXPECT_NE(parameter_error([] { parse_boundary(""); }).find("empty"), std::string::npos);
  EXPECT_NE(parameter_error([] { parse_boundary("X1=0"); }).find("'X1=0'"), std::string::npos);
  EXPECT_NE(parameter_error([] { parse_boundary("L1"); }).find("missing '=<value>'"), std::string::npos);
  EXPECT_NE(parameter_error([] { parse_boundary("L0=1"); }).find("order '0'"), std::string::npos);
  EXPECT_NE(parameter_error([] { parse_boundary("Lx=1"); }).find("order 'x'"), std::string::npos);
  EXPECT_NE(parameter_error([] { parse_boundary("L1=abc"); }).find("'abc' is not a finite number"), std::string::npos);
  EXPECT_NE(parameter_error([] { parse_boundary("L1=inf"); }).find("'inf'"), std::string::npos);
  EXPECT_NE(parameter_error([] { parse_boundary("L1=1,,2"); }).find("'' is not"), std::string::npos);
  EXPECT_NE(parameter_error([] { parse_boundary("natural L1=0"); }).find("cannot be combined"), std::string::npos);
}

TEST(Boundary, NaturalResolvesByDegree) {
  EXPECT_TRUE(resolve_conditions(Boundary::natural(), 1, 1, 10).empty());
  const auto cubic = resolve_conditions(Boundary::natural(), 3, 2, 10);
  ASSERT_EQ(cubic.size(), 2u);
  EXPECT_EQ(cubic[0], (EndCondition{End::left, 2, {0, 0}}));
  EXPECT_EQ(cubic[1], (EndCondition{End::right, 2, {0, 0}}));
  const auto quintic = resolve_conditions(Boundary::natural(), 5, 1, 10);
  ASSERT_EQ(quintic.size(), 4u);
  EXPECT_EQ(quintic[0].order, 3);
  EXPECT_EQ(quintic[1].order, 4);
  EXPECT_EQ(quintic[2].end, End::right);
  EXPECT_NE(parameter_error([] { resolve_conditions(Boundary::natural(), 4, 1, 10); }).find("odd degree"),
            std::string::npos);
}

TEST(Boundary, ExplicitConditionsAreChecked) {
  EXPECT_NE(parameter_error([] { resolve_conditions(parse_boundary("L1=0"), 3, 1, 10); }).find("exactly 2"),
            std::string::npos);
  EXPECT_NE(parameter_error([] { resolve_conditions(parse_boundary("L1=0 L1=2"), 3, 1, 10); }).find("given twice"),
            std::string::npos);
  EXPECT_NE(parameter_error([] { resolve_conditions(parse_boundary("L1=0 R4=2"), 3, 1, 10); }).find("1..3"),
            std::string::npos);
  EXPECT_NE(parameter_error([] { resolve_conditions(parse_boundary("L1=0,1 R1=2"), 3, 3, 10); }).find("2 components"),
            std::string::npos);
  // One value serves every component; the result is sorted left first, by order.
  const auto resolved = resolve_conditions(parse_boundary("R1=2 L2=1 L1=0,1,2"), 4, 3, 10);
  ASSERT_EQ(resolved.size(), 3u);
  EXPECT_EQ(resolved[0], (EndCondition{End::left, 1, {0, 1, 2}}));
  EXPECT_EQ(resolved[1], (EndCondition{End::left, 2, {1, 1, 1}}));
  EXPECT_EQ(resolved[2], (EndCondition{End::right, 1, {2, 2, 2}}));
}
