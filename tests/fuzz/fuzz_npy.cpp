// The .npy reader: any bytes either give a (rows, 1 + d) float64 table whose size matches the
// bytes, or an Error naming what is wrong.
#include "fuzz.hpp"
#include "io.hpp"
#include "npy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = as_text(data, size);
  refuse_with_message([&] {
    const bspline::cli::NpyView view = bspline::cli::read_npy("fuzz.npy", bytes);
    std::size_t elements = 1;
    for (std::size_t extent : view.shape) elements *= extent;
    FUZZ_REQUIRE(view.data.size() == elements * 8);
    if (elements > 0) (void)view.at(elements - 1);
  });
  refuse_with_message([&] {
    const bspline::cli::PointTable table = bspline::cli::parse_points("fuzz.npy", bytes);
    FUZZ_REQUIRE(table.dimension >= 1);
    FUZZ_REQUIRE(table.values.size() == table.t.size() * table.dimension);
  });
  return 0;
}
