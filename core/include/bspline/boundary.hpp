// The end conditions that close the system: seed step 3 gives n - 1 extra rows (derivatives at
// t_0 and t_m) beside the m + 1 interpolation rows; periodic splines need none.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace bspline {

enum class End { left, right };

// d^order f / dt^order at one end equals value (one number for every component, or one per
// component). With `across` = k >= 1 (not-a-knot's rows, from resolve_conditions), the jump of
// d^order f across the k-th interior knot from that end (t_k, or t_{m-k}) equals value instead.
struct EndCondition {
  End end = End::left;
  int order = 1;
  std::vector<double> value;
  int across = 0;
  bool operator==(const EndCondition&) const = default;
};

// How a spline's ends are closed. natural, not_a_knot and clamped are rules for odd degrees
// n = 2k - 1 (see resolve_conditions); conditions lists them; periodic needs none. open is no
// rule: it records a spline made by calculus (Spline::derivative, antiderivative) rather than
// by a fit, and a fit refuses it.
struct Boundary {
  enum class Kind { natural, conditions, periodic, not_a_knot, clamped, open };
  Kind kind = Kind::natural;
  std::vector<EndCondition> conditions;  // only for Kind::conditions

  static Boundary natural() { return {}; }
  static Boundary periodic() { return {Kind::periodic, {}}; }
  static Boundary not_a_knot() { return {Kind::not_a_knot, {}}; }
  static Boundary clamped() { return {Kind::clamped, {}}; }
  static Boundary open() { return {Kind::open, {}}; }
  static Boundary explicit_conditions(std::vector<EndCondition> conditions) {
    return {Kind::conditions, std::move(conditions)};
  }
  bool operator==(const Boundary&) const = default;
};

// Parses the --bc syntax: "natural" | "not-a-knot" | "clamped" | "periodic" | "open" |
// space-separated items L<order>=<v> / R<order>=<v>, v one number or several joined by commas
// ("L1=0.5 R1=-2", "L1=1,0,0 R1=0,1,0"). Checks the syntax only (orders >= 1, finite numbers);
// counts and dimensions are checked against the degree and the points by resolve_conditions().
// Throws Error(parameter) naming the offending item.
Boundary parse_boundary(std::string_view spec);

// The canonical text of a boundary, which parse_boundary() reads back to the same value.
std::string to_string(const Boundary& boundary);

// The rows that close a fit of `intervals` intervals (m), left end first, each end by
// increasing order (not-a-knot: by knot, outward last), every value expanded to `dimension`
// components. For odd n = 2k - 1: natural sets orders k .. n-1 to zero at both ends; clamped
// orders 1 .. k-1 (the cubic's L1=0 R1=0, SciPy's "clamped"); not-a-knot makes the n-th
// derivative continuous across t_1 .. t_{k-1} and t_{m-k+1} .. t_{m-1} (for the cubic through
// 3 points, where the two coincide, f''' = 0 at both ends: the parabola, as SciPy's
// CubicSpline gives). Periodic: none.
// Throws Error(parameter): natural, clamped or not-a-knot with an even degree (naming what
// even degrees can use), open, a count other than n - 1, an order out of 1..n, an (end, order)
// given twice, a value with neither 1 nor `dimension` components; Error(data): not-a-knot with
// fewer than n + 1 points (3 for the cubic), naming how many it needs.
std::vector<EndCondition> resolve_conditions(const Boundary& boundary, int degree, std::size_t dimension,
                                             std::size_t intervals);

}  // namespace bspline
