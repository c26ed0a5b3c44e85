// The .npy format (NumPy's array file, versions 1-3): float64 arrays in and out.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace bspline::cli {

// A float64 array inside the bytes of a .npy file (which must outlive it).
struct NpyView {
  std::vector<std::size_t> shape;
  bool fortran_order = false;
  bool little_endian = true;
  std::string_view data;  // exactly product(shape) * 8 bytes

  // Element `index` in C (row-major) order.
  double at(std::size_t index) const;
};

// Parses the bytes of a .npy file holding float64 ('<f8' or '>f8'), C or Fortran order.
// Throws Error(data) naming `path` and what is wrong.
NpyView read_npy(const std::string& path, std::string_view bytes);

// The header (magic, version 1.0, dict, padding) of a C-order little-endian float64 array.
std::string npy_header(const std::vector<std::size_t>& shape);

// "(3, 2)" style text of a shape.
std::string describe_shape(const std::vector<std::size_t>& shape);

}  // namespace bspline::cli
