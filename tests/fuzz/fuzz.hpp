// What every fuzz target shares: libFuzzer's entry point, and the rule that a rejected input
// is a bspline::Error with a message (anything else escaping, or a crash, is a finding).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "bspline/error.hpp"

// A broken promise of the code under test: report it and abort, so the fuzzer keeps the input.
#define FUZZ_REQUIRE(condition)                                                             \
  do {                                                                                      \
    if (!(condition)) {                                                                     \
      std::fprintf(stderr, "%s:%d: fuzz check failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                         \
    }                                                                                       \
  } while (false)

// Runs body(); an Error must carry a message, and is otherwise the expected way to refuse.
template <typename Body>
void refuse_with_message(Body&& body) {
  try {
    body();
  } catch (const bspline::Error& error) {
    FUZZ_REQUIRE(std::string_view(error.what()).size() > 0);
  }
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}
