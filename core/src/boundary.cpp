#include "bspline/boundary.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <string>

#include "bspline/error.hpp"

namespace bspline {
namespace {

Error bad_spec(const std::string& what) { return Error(ErrorKind::parameter, what); }

// The boundaries a single word names (natural, not-a-knot, clamped, periodic, open), if `item`
// is one.
std::optional<Boundary> named_boundary(std::string_view item) {
  for (const Boundary& named : {Boundary::natural(), Boundary::not_a_knot(), Boundary::clamped(), Boundary::periodic(),
                                Boundary::open()}) {
    if (item == to_string(named)) return named;
  }
  return std::nullopt;
}

char end_letter(End end) { return end == End::left ? 'L' : 'R'; }

std::string end_name(End end) { return end == End::left ? "left" : "right"; }

double parse_value(std::string_view text, std::string_view item) {
  double value = 0.0;
  const char* first = text.data();
  const char* last = first + text.size();
  if (!text.empty() && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (text.empty() || ec != std::errc() || ptr != last || !std::isfinite(value)) {
    throw bad_spec("boundary condition '" + std::string(item) + "': '" + std::string(text) +
                   "' is not a finite number");
  }
  return value;
}

EndCondition parse_item(std::string_view item) {
  const std::string quoted = "boundary condition '" + std::string(item) + "'";
  if (item[0] != 'L' && item[0] != 'R' && item[0] != 'l' && item[0] != 'r') {
    throw bad_spec(quoted + ": expected L<order>=<value> or R<order>=<value> (or natural, not-a-knot, clamped, periodic)");
  }
  EndCondition condition;
  condition.end = (item[0] == 'L' || item[0] == 'l') ? End::left : End::right;
  const std::size_t equals = item.find('=');
  if (equals == std::string_view::npos) throw bad_spec(quoted + ": missing '=<value>'");
  const std::string_view order_text = item.substr(1, equals - 1);
  const auto [ptr, ec] = std::from_chars(order_text.data(), order_text.data() + order_text.size(), condition.order);
  if (order_text.empty() || ec != std::errc() || ptr != order_text.data() + order_text.size() || condition.order < 1) {
    throw bad_spec(quoted + ": the derivative order '" + std::string(order_text) + "' is not an integer >= 1");
  }
  std::string_view values = item.substr(equals + 1);
  for (;;) {
    const std::size_t comma = values.find(',');
    condition.value.push_back(parse_value(values.substr(0, comma), item));
    if (comma == std::string_view::npos) break;
    values.remove_prefix(comma + 1);
  }
  return condition;
}

}  // namespace

Boundary parse_boundary(std::string_view spec) {
  auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  std::vector<std::string_view> items;
  for (std::size_t i = 0; i < spec.size();) {
    if (is_space(spec[i])) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < spec.size() && !is_space(spec[j])) ++j;
    items.push_back(spec.substr(i, j - i));
    i = j;
  }
  if (items.empty())
    throw bad_spec("boundary conditions: empty specification (use natural, periodic or L<order>=<value> items)");
  if (items.size() == 1) {
    if (std::optional<Boundary> named = named_boundary(items[0])) return *named;
  }
  std::vector<EndCondition> conditions;
  for (std::string_view item : items) {
    if (named_boundary(item)) {
      throw bad_spec("boundary conditions: '" + std::string(item) + "' cannot be combined with other items");
    }
    conditions.push_back(parse_item(item));
  }
  return Boundary::explicit_conditions(std::move(conditions));
}

std::string to_string(const Boundary& boundary) {
  switch (boundary.kind) {
    case Boundary::Kind::natural:
      return "natural";
    case Boundary::Kind::periodic:
      return "periodic";
    case Boundary::Kind::not_a_knot:
      return "not-a-knot";
    case Boundary::Kind::clamped:
      return "clamped";
    case Boundary::Kind::open:
      return "open";
    case Boundary::Kind::conditions:
      break;
  }
  std::string text;
  for (const EndCondition& c : boundary.conditions) {
    if (!text.empty()) text += ' ';
    text += end_letter(c.end) + std::to_string(c.order) + '=';
    for (std::size_t k = 0; k < c.value.size(); ++k) {
      if (k > 0) text += ',';
      text += format_number(c.value[k]);
    }
  }
  return text;
}

namespace {

// Orders first .. last vanish at both ends.
std::vector<EndCondition> vanishing_orders(int first, int last, std::size_t dimension) {
  std::vector<EndCondition> rows;
  for (End end : {End::left, End::right}) {
    for (int order = first; order <= last; ++order) rows.push_back({end, order, std::vector<double>(dimension, 0.0)});
  }
  return rows;
}

// not-a-knot's rows for n = 2k - 1 over m intervals (see resolve_conditions).
std::vector<EndCondition> not_a_knot_rows(int degree, std::size_t dimension, std::size_t intervals) {
  const auto n = static_cast<std::size_t>(degree);
  if (degree == 3 && intervals == 2) return vanishing_orders(3, 3, dimension);
  if (intervals < n) {
    throw Error(ErrorKind::data, "not-a-knot end conditions of degree " + std::to_string(degree) + " need at least " +
                                     std::to_string(degree == 3 ? 3 : n + 1) + " points, got " +
                                     std::to_string(intervals + 1));
  }
  const int k = (degree + 1) / 2;
  std::vector<EndCondition> rows;
  for (int across = 1; across < k; ++across) rows.push_back({End::left, degree, std::vector<double>(dimension, 0.0), across});
  for (int across = k - 1; across >= 1; --across) {
    rows.push_back({End::right, degree, std::vector<double>(dimension, 0.0), across});
  }
  return rows;
}

}  // namespace

std::vector<EndCondition> resolve_conditions(const Boundary& boundary, int degree, std::size_t dimension,
                                             std::size_t intervals) {
  const std::string degree_text = "degree " + std::to_string(degree);
  const bool rule = boundary.kind == Boundary::Kind::natural || boundary.kind == Boundary::Kind::not_a_knot ||
                    boundary.kind == Boundary::Kind::clamped;
  if (rule && degree % 2 == 0) {
    throw Error(ErrorKind::parameter, to_string(boundary) +
                                          " end conditions need an odd degree n = 2k - 1; " + degree_text +
                                          " needs " + std::to_string(degree - 1) +
                                          " explicit conditions (e.g. --bc \"L1=0\") or periodic");
  }
  const int k = (degree + 1) / 2;
  std::vector<EndCondition> resolved;
  switch (boundary.kind) {
    case Boundary::Kind::periodic:
      return resolved;
    case Boundary::Kind::natural:
      return vanishing_orders(k, degree - 1, dimension);
    case Boundary::Kind::clamped:
      return vanishing_orders(1, k - 1, dimension);
    case Boundary::Kind::not_a_knot:
      return not_a_knot_rows(degree, dimension, intervals);
    case Boundary::Kind::open:
      throw Error(ErrorKind::parameter,
                  "'open' names no end conditions (it marks splines made by derivative or antiderivative); a fit "
                  "needs natural, not-a-knot, clamped, periodic or L<order>=<value> items");
    case Boundary::Kind::conditions:
      break;
  }
  if (boundary.conditions.size() != static_cast<std::size_t>(degree - 1)) {
    throw Error(ErrorKind::parameter, degree_text + " needs exactly " + std::to_string(degree - 1) +
                                          " end conditions, but " + std::to_string(boundary.conditions.size()) +
                                          " were given (" + to_string(boundary) + ")");
  }
  for (const EndCondition& c : boundary.conditions) {
    const std::string name = std::string(1, end_letter(c.end)) + std::to_string(c.order);
    if (c.order < 1 || c.order > degree) {
      throw Error(ErrorKind::parameter, "end condition " + name + ": the derivative order must be 1.." +
                                            std::to_string(degree) + " for " + degree_text);
    }
    if (c.value.size() != 1 && c.value.size() != dimension) {
      throw Error(ErrorKind::parameter, "end condition " + name + " has " + std::to_string(c.value.size()) +
                                            " components, but the points have dimension " + std::to_string(dimension));
    }
    const bool repeated = std::any_of(resolved.begin(), resolved.end(),
                                      [&](const EndCondition& r) { return r.end == c.end && r.order == c.order; });
    if (repeated) {
      throw Error(ErrorKind::parameter, "end condition " + name + " is given twice (" + end_name(c.end) +
                                            " end, order " + std::to_string(c.order) + ")");
    }
    EndCondition expanded = c;
    if (expanded.value.size() == 1) expanded.value.assign(dimension, c.value[0]);
    resolved.push_back(std::move(expanded));
  }
  std::stable_sort(resolved.begin(), resolved.end(), [](const EndCondition& a, const EndCondition& b) {
    return a.end != b.end ? a.end == End::left : a.order < b.order;
  });
  return resolved;
}

}  // namespace bspline
