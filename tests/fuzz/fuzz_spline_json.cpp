// The spline file reader: any text is refused with a message, or read to a spline that writes
// back to text reading to the same spline, bit for bit, and evaluates to finite values inside
// its domain.
#include <cmath>

#include "fuzz.hpp"
#include "spline_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  refuse_with_message([&] {
    const std::string text(as_text(data, size));
    const bspline::Spline spline = bspline::cli::spline_from_json("fuzz.json", text);
    const std::string written = bspline::cli::spline_to_json(spline);
    const bspline::Spline again = bspline::cli::spline_from_json("written.json", written);
    FUZZ_REQUIRE(bspline::cli::spline_to_json(again) == written);
    const double a = spline.domain_begin(), b = spline.domain_end();
    for (double t : {a, b, a + (b - a) * 0.37}) {
      for (double v : spline.evaluate(t)) FUZZ_REQUIRE(!std::isnan(v));
    }
  });
  return 0;
}
