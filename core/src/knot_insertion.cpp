#include "bspline/knot_insertion.hpp"

#include <algorithm>
#include <cassert>
#include <span>

namespace bspline {
namespace {

using Wide = long double;

// Knots and coefficients (rows of d) of one end of a spline, in long double.
struct Window {
  std::vector<Wide> knots, coefficients;
};

// Inserts x once (Boehm): with mu the last knot <= x and s the knots equal to x, rows
// mu - n + 1 .. mu - s become convex combinations (1 - a_j) c_{j-1} + a_j c_j, a_j = (x - l_j)
// / (l_{j+n} - l_j), of the rows around them; the rows after them move up one (for the s rows
// whose l_j is x, a_j = 0: c_{j-1} itself, and c_mu may be past the window's last row).
// Precondition: l_n <= x < l_{mu+1}, mu + n inside the window.
void insert_knot(Window& w, int degree, std::size_t d, Wide x) {
  const auto n = static_cast<std::size_t>(degree);
  const auto above = std::upper_bound(w.knots.begin(), w.knots.end(), x);
  assert(above != w.knots.begin() && above != w.knots.end());
  const auto mu = static_cast<std::size_t>(above - w.knots.begin()) - 1;
  assert(mu >= n && mu + n < w.knots.size());
  std::size_t s = 0;
  while (s < n && w.knots[mu - s] == x) ++s;
  const std::size_t rows = w.coefficients.size() / d;
  std::vector<Wide> c((rows + 1) * d);
  for (std::size_t j = 0; j <= rows; ++j) {
    for (std::size_t k = 0; k < d; ++k) {
      if (j + n <= mu) {
        c[j * d + k] = w.coefficients[j * d + k];
      } else if (j + s > mu) {
        c[j * d + k] = w.coefficients[(j - 1) * d + k];
      } else {
        const Wide a = (x - w.knots[j]) / (w.knots[j + n] - w.knots[j]);
        c[j * d + k] = (1 - a) * w.coefficients[(j - 1) * d + k] + a * w.coefficients[j * d + k];
      }
    }
  }
  w.knots.insert(w.knots.begin() + static_cast<std::ptrdiff_t>(mu) + 1, x);
  w.coefficients = std::move(c);
}

// The first `count` knots of `knots` and their coefficients (count - n - 1 rows), or with
// `right` the last ones, in long double.
Window window_of(std::span<const double> knots, std::span<const long double> c, std::size_t count, int degree,
                 std::size_t d, bool right) {
  const std::size_t rows = count - static_cast<std::size_t>(degree) - 1;
  const std::size_t first_knot = right ? knots.size() - count : 0;
  const std::size_t first_row = right ? c.size() / d - rows : 0;
  Window w;
  w.knots.assign(knots.begin() + first_knot, knots.begin() + first_knot + count);
  w.coefficients.assign(c.begin() + first_row * d, c.begin() + (first_row + rows) * d);
  return w;
}

// Clamps one end of `form` in place: inserts the end knot n times into a window of the 3n + 2
// knots nearest it (insertions there read no further), drops the n knots and rows of the
// functions that now lie past the end, and writes the window back.
void clamp_end(KnotsAndCoefficients& form, int degree, std::size_t d, bool right) {
  const auto n = static_cast<std::size_t>(degree);
  const std::size_t count = std::min(form.knots.size(), 3 * n + 2);
  Window w = window_of(form.knots, form.coefficients, count, degree, d, right);
  const Wide end = right ? w.knots[count - 1 - n] : w.knots[n];
  for (std::size_t q = 0; q < n; ++q) insert_knot(w, degree, d, end);
  const auto drop_knots = static_cast<std::ptrdiff_t>(n), drop_values = static_cast<std::ptrdiff_t>(n * d);
  if (right) {
    w.knots.erase(w.knots.end() - drop_knots, w.knots.end());
    w.coefficients.erase(w.coefficients.end() - drop_values, w.coefficients.end());
  } else {
    w.knots.erase(w.knots.begin(), w.knots.begin() + drop_knots);
    w.coefficients.erase(w.coefficients.begin(), w.coefficients.begin() + drop_values);
  }
  const std::size_t first_knot = right ? form.knots.size() - count : 0;
  const std::size_t first_value = right ? form.coefficients.size() - w.coefficients.size() : 0;
  std::transform(w.knots.begin(), w.knots.end(), form.knots.begin() + static_cast<std::ptrdiff_t>(first_knot),
                 [](Wide knot) { return static_cast<double>(knot); });  // each one of the spline's own
  std::copy(w.coefficients.begin(), w.coefficients.end(),
            form.coefficients.begin() + static_cast<std::ptrdiff_t>(first_value));
}

}  // namespace

KnotsAndCoefficients clamped_form(const Spline& spline) {
  assert(!spline.periodic());
  KnotsAndCoefficients form{{spline.knots().begin(), spline.knots().end()},
                            {spline.coefficients().begin(), spline.coefficients().end()}};
  if (spline.degree() == 0) return form;  // nothing extends past the ends
  clamp_end(form, spline.degree(), spline.dimension(), false);
  clamp_end(form, spline.degree(), spline.dimension(), true);
  return form;
}

}  // namespace bspline
