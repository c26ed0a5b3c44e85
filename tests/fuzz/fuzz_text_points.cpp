// The text point reader: any bytes either give a table of finite-or-not numbers with one row
// per data line, or an Error naming the file and line.
#include "fuzz.hpp"
#include "io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  refuse_with_message([&] {
    const bspline::cli::PointTable table = bspline::cli::parse_points("fuzz.txt", as_text(data, size));
    FUZZ_REQUIRE(table.dimension >= 1);
    FUZZ_REQUIRE(!table.t.empty());
    FUZZ_REQUIRE(table.values.size() == table.t.size() * table.dimension);
    FUZZ_REQUIRE(table.lines.size() == table.t.size());
  });
  refuse_with_message([&] { bspline::cli::parse_sample_positions("fuzz.txt", as_text(data, size)); });
  return 0;
}
