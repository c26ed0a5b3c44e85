// The positions of `bspline sample`'s uniform grid, numpy.linspace's rule: sample i of `total`
// over [a, b] is i * step + a with step = (b - a) / (total - 1), and the last is b exactly (the
// rule the Vulkan evaluator computes on the device). Shared by the CLI (sample, plot) and the
// Python module.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace bspline {

// Writes the positions of samples first .. first + t.size() - 1 into t.
inline void grid_positions(std::size_t first, std::size_t total, double a, double b, std::span<double> t) {
  const double step = total > 1 ? (b - a) / static_cast<double>(total - 1) : 0.0;
  // The index converted as a signed integer, the same value below 2^63: one instruction, where
  // an unsigned 64-bit conversion takes a branch on processors without AVX-512.
  for (std::size_t i = 0; i < t.size(); ++i)
    t[i] = static_cast<double>(static_cast<std::int64_t>(first + i)) * step + a;
  if (!t.empty() && first + t.size() == total && total > 1) t.back() = b;
}

}  // namespace bspline
