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
// component).
struct EndCondition {
  End end = End::left;
  int order = 1;
  std::vector<double> value;
  bool operator==(const EndCondition&) const = default;
};

struct Boundary {
  enum class Kind { natural, conditions, periodic };
  Kind kind = Kind::natural;
  std::vector<EndCondition> conditions;  // only for Kind::conditions

  static Boundary natural() { return {}; }
  static Boundary periodic() { return {Kind::periodic, {}}; }
  static Boundary explicit_conditions(std::vector<EndCondition> conditions) {
    return {Kind::conditions, std::move(conditions)};
  }
  bool operator==(const Boundary&) const = default;
};

// Parses the --bc syntax: "natural" | "periodic" | space-separated items L<order>=<v> /
// R<order>=<v>, v one number or several joined by commas ("L1=0.5 R1=-2", "L1=1,0,0 R1=0,1,0").
// Checks the syntax only (orders >= 1, finite numbers); counts and dimensions are checked
// against the degree and the points by resolve_conditions().
// Throws Error(parameter) naming the offending item.
Boundary parse_boundary(std::string_view spec);

// The canonical text of a boundary, which parse_boundary() reads back to the same value.
std::string to_string(const Boundary& boundary);

// The explicit conditions for a degree and dimension, left end first, each end by increasing
// order, every value expanded to `dimension` components. Natural for odd n = 2k - 1: orders
// k .. n-1 vanish at both ends. Periodic: none.
// Throws Error(parameter): natural with even degree, a count other than n - 1, an order out of
// 1..n, an (end, order) given twice, a value with neither 1 nor `dimension` components.
std::vector<EndCondition> resolve_conditions(const Boundary& boundary, int degree, std::size_t dimension);

}  // namespace bspline
