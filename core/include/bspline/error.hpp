// Errors of the core: one exception type carrying a kind, a message and, where the problem
// is tied to one input row (a point, a sample), that row's index, so that a caller that knows
// where the row came from (a file line) can say so.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

namespace bspline {

enum class ErrorKind {
  parameter,  // a choice of the caller: degree, boundary conditions, derivative order, mode
  data,       // the points or sample positions themselves
  numerical,  // a singular or numerically singular system
  domain,     // a sample outside the domain under Extrapolation::error
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message, std::optional<std::size_t> index = {})
      : std::runtime_error(message), kind_(kind), index_(index) {}

  ErrorKind kind() const noexcept { return kind_; }
  // Index of the input row (point or sample) the message is about, when there is one.
  std::optional<std::size_t> index() const noexcept { return index_; }

 private:
  ErrorKind kind_;
  std::optional<std::size_t> index_;
};

// Formats a double for messages: shortest text that reads back to the same value.
std::string format_number(double value);

}  // namespace bspline
