// The --bc parser: any text is refused with a message or parsed to a boundary whose canonical
// text reads back to the same boundary; resolving it against a degree and dimension either
// works or says why.
#include "bspline/boundary.hpp"
#include "fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int degree = 1 + data[0] % 15;
  const std::size_t dimension = 1 + (data[0] >> 4) % 4;
  refuse_with_message([&] {
    const bspline::Boundary boundary = bspline::parse_boundary(as_text(data + 1, size - 1));
    FUZZ_REQUIRE(bspline::parse_boundary(bspline::to_string(boundary)) == boundary);
    refuse_with_message([&] {
      const auto conditions = bspline::resolve_conditions(boundary, degree, dimension, 2 + (data[0] % 7));
      for (const auto& condition : conditions) {
        FUZZ_REQUIRE(condition.order >= 1 && condition.order <= degree);
        FUZZ_REQUIRE(condition.value.size() == dimension);
      }
    });
  });
  return 0;
}
