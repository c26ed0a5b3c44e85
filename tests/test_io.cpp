// The CLI's readers and writers: text and .npy points, sample positions, spline JSON.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "bspline/error.hpp"
#include "bspline/interpolate.hpp"
#include "io.hpp"
#include "npy.hpp"
#include "spline_json.hpp"

using namespace bspline;
using namespace bspline::cli;

namespace {

std::string temp_file(const std::string& name, const std::string& content) {
  const auto path = std::filesystem::temp_directory_path() / ("bspline_test_io_" + name);
  std::ofstream(path, std::ios::binary) << content;
  return path.string();
}

std::string data_error(auto&& call) {
  try {
    call();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::data) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

template <typename Range>
std::vector<double> as_vector(const Range& r) {
  return std::vector<double>(r.begin(), r.end());
}

std::string npy_bytes(const std::vector<std::size_t>& shape, const std::vector<double>& data) {
  return npy_header(shape) + std::string(reinterpret_cast<const char*>(data.data()), data.size() * 8);
}

}  // namespace

TEST(Io, TextPointsWithHeaderCommentsAndEitherSeparator) {
  const std::string path = temp_file("a.csv", "# a comment\nt, x, y\n0, 1, 2  # trailing\n\n1,3,4\n2.5e0 , -5 , +6\n");
  const PointTable table = read_points(path);
  EXPECT_EQ(table.dimension, 2u);
  EXPECT_EQ(as_vector(table.t), (std::vector<double>{0, 1, 2.5}));
  EXPECT_EQ(as_vector(table.values), (std::vector<double>{1, 2, 3, 4, -5, 6}));
  EXPECT_EQ(table.lines, (std::vector<std::size_t>{3, 5, 6}));
  const PointTable spaces = read_points(temp_file("b.txt", "0 1\n1\t2\r\n2   3"));
  EXPECT_EQ(as_vector(spaces.t), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(as_vector(spaces.values), (std::vector<double>{1, 2, 3}));
}

TEST(Io, TextErrorsNameFileLineAndValue) {
  std::string m = data_error([] { read_points(temp_file("c.csv", "0,1\n1,abc\n")); });
  EXPECT_NE(m.find("bspline_test_io_c.csv:2: field 2 'abc' is not a number"), std::string::npos) << m;
  m = data_error([] { read_points(temp_file("d.csv", "0,1\n1,2,3\n")); });
  EXPECT_NE(m.find(":2: expected 2 fields"), std::string::npos) << m;
  m = data_error([] { read_points(temp_file("e.csv", "0,,1\n")); });
  EXPECT_NE(m.find(":1: empty field"), std::string::npos) << m;
  m = data_error([] { read_points(temp_file("f.csv", "# nothing\n")); });
  EXPECT_NE(m.find("no points"), std::string::npos) << m;
  m = data_error([] { read_points(temp_file("g.csv", "1\n2\n")); });
  EXPECT_NE(m.find("at least one value"), std::string::npos) << m;
  m = data_error([] { read_points("/nonexistent/pts.csv"); });
  EXPECT_NE(m.find("/nonexistent/pts.csv: cannot open"), std::string::npos) << m;
  // A core error about row 1 is reported at that row's line.
  const PointTable table = read_points(temp_file("h.csv", "#\n0,1\n\n0,2\n"));
  m = data_error([&] {
    try {
      interpolate(table.points(), 1);
    } catch (const Error& e) {
      rethrow_located(e, table);
    }
  });
  EXPECT_NE(m.find("bspline_test_io_h.csv:4: t[1] = 0 is not greater than t[0] = 0"), std::string::npos) << m;
}

TEST(Io, NpyPointsInCAndFortranOrder) {
  const PointTable c = read_points(temp_file("c.npy", npy_bytes({3, 2}, {0, 1, 1, 2, 2, 4})));
  EXPECT_EQ(as_vector(c.t), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(as_vector(c.values), (std::vector<double>{1, 2, 4}));
  std::string header = npy_header({3, 2});
  header.replace(header.find("False"), 5, "True ");
  const std::vector<double> columns = {0, 1, 2, 1, 2, 4};
  const PointTable f =
      read_points(temp_file("f.npy", header + std::string(reinterpret_cast<const char*>(columns.data()), 48)));
  EXPECT_EQ(as_vector(f.t), as_vector(c.t));
  EXPECT_EQ(as_vector(f.values), as_vector(c.values));
  EXPECT_EQ(npy_header({3, 2}).size() % 64, 0u);
}

TEST(Io, NpyErrors) {
  std::string m = data_error([] { read_points(temp_file("x.npy", "not numpy")); });
  EXPECT_NE(m.find("magic"), std::string::npos) << m;
  m = data_error([] { read_points(temp_file("y.npy", npy_bytes({3, 2}, {0, 1, 1, 2, 2}))); });
  EXPECT_NE(m.find("needs 48 bytes of data, the file has 40"), std::string::npos) << m;
  m = data_error([] { read_points(temp_file("z.npy", npy_bytes({6}, {0, 1, 1, 2, 2, 3}))); });
  EXPECT_NE(m.find("shape (6,)"), std::string::npos) << m;
  std::string f4 = npy_bytes({2, 2}, {0, 1, 1, 2});
  f4.replace(f4.find("<f8"), 3, "<f4");
  m = data_error([&] { read_points(temp_file("w.npy", f4)); });
  EXPECT_NE(m.find("'<f4' is not float64"), std::string::npos) << m;
}

TEST(Io, SamplePositions) {
  EXPECT_EQ(read_sample_positions(temp_file("s.txt", "# t\n1\n\n-2.5\n1e3\n")), (std::vector<double>{1, -2.5, 1000}));
  std::string m = data_error([] { read_sample_positions(temp_file("s2.txt", "1\n2,3\n")); });
  EXPECT_NE(m.find(":2: '2,3' is not a number"), std::string::npos) << m;
  m = data_error([] { read_sample_positions(temp_file("s3.txt", "nan\n")); });
  EXPECT_NE(m.find(":1: t = nan is not finite"), std::string::npos) << m;
}

TEST(Io, SplineJsonRoundTripsBitForBit) {
  const std::vector<double> t = {0, 0.1, 0.35, 0.7, 1.3};
  const std::vector<double> p = {0.1, -0.2, 1.0 / 3, 0.5, 0.1, 2.0 / 7, 0.3, 0.4, 0.1, -0.2};
  for (const Boundary& b : {Boundary::natural(), Boundary::periodic(), parse_boundary("L1=0.5,1 R1=-2")}) {
    const Spline s = interpolate({t, p, 2}, 3, b);
    const std::string text = spline_to_json(s);
    const Spline back = spline_from_json("s.json", text);
    EXPECT_EQ(back.degree(), 3);
    EXPECT_EQ(back.dimension(), 2u);
    EXPECT_EQ(back.boundary(), b);
    EXPECT_TRUE(std::equal(s.knots().begin(), s.knots().end(), back.knots().begin(), back.knots().end()));
    EXPECT_TRUE(std::equal(s.coefficients().begin(), s.coefficients().end(), back.coefficients().begin(),
                           back.coefficients().end()));
  }
  const Spline seed =
      interpolate({std::vector<double>{0, 2, 4, 6, 8, 10, 12}, std::vector<double>{1, 2, 2.5, 1.5, 0.5, 0.25, 0}, 1});
  const std::string text = spline_to_json(seed);
  EXPECT_EQ(text.rfind("{\"degree\":3,\"dimension\":1,\"domain\":[0,12],\"boundary\":\"natural\",\"periodic\":false,"
                       "\"knots\":[-6,-4,",
                       0),
            0u)
      << text;
  // 17 significant digits: c_0 = -47/1560 = -0.0301282051282051282...
  const std::size_t c0 = text.find("\"coefficients\":[[") + 17;
  const std::string first = text.substr(c0, text.find(']', c0) - c0);
  EXPECT_EQ(first.substr(0, 17), "-0.03012820512820") << first;
  EXPECT_EQ(first.size(), 21u) << first;  // "-0.0" + 17 digits
}

TEST(Io, SplineJsonErrors) {
  std::string m = data_error([] { spline_from_json("s.json", "{\"degree\":3,"); });
  EXPECT_NE(m.find("s.json: parse error at line 1"), std::string::npos) << m;
  m = data_error([] { spline_from_json("s.json", "{\"degree\":3}"); });
  EXPECT_NE(m.find("missing key \"dimension\""), std::string::npos) << m;
  m = data_error([] {
    spline_from_json(
        "s.json",
        R"({"degree":1,"dimension":1,"domain":[0,1],"boundary":"natural","periodic":false,"knots":[-1,0,1,"x"],"coefficients":[[0],[1]]})");
  });
  EXPECT_NE(m.find("\"knots\"[3] is a string"), std::string::npos) << m;
  m = data_error([] {
    spline_from_json(
        "s.json",
        R"({"degree":1,"dimension":1,"domain":[0,1],"boundary":"natural","periodic":false,"knots":[-1,0,1,2],"coefficients":[[0]]})");
  });
  EXPECT_NE(m.find("need 2 coefficients"), std::string::npos) << m;
  m = data_error([] {
    spline_from_json(
        "s.json",
        R"({"degree":1,"dimension":1,"domain":[0,5],"boundary":"natural","periodic":false,"knots":[-1,0,1,2],"coefficients":[[0],[1]]})");
  });
  EXPECT_NE(m.find("\"domain\""), std::string::npos) << m;
}
