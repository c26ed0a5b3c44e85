// What the benchmark programs share on their command lines: counts read strictly, usage errors
// that name the argument, and exceptions turned into a message. Bad input exits 2 (1 for a
// failure such as no Vulkan device) before any figure is printed.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace bench {

// Prints "PROGRAM: MESSAGE" and "usage: USAGE" to stderr and exits 2.
[[noreturn]] inline void usage_error(const char* program, const std::string& message, const char* usage) {
  std::fprintf(stderr, "%s: %s\nusage: %s\n", program, message.c_str(), usage);
  std::exit(2);
}

// `text` as a whole number from 1 to `most`, written as an integer or in e-notation ("1e8");
// anything else is a usage error naming `what` and the text.
inline std::size_t count_argument(const char* program, const char* usage, const char* what, const char* text,
                                  double most = 1e12) {
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(value >= 1 && value <= most) || value != std::floor(value)) {
    usage_error(program,
                std::string(what) + " '" + text + "' is not a whole number from 1 to " +
                    std::to_string(static_cast<long long>(most)),
                usage);
  }
  return static_cast<std::size_t>(value);
}

// Runs body() and returns its exit status; an exception becomes "PROGRAM: what()" and 1.
template <typename Body>
int run_main(const char* program, Body&& body) {
  try {
    return body();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s\n", program, error.what());
    return 1;
  }
}

}  // namespace bench
