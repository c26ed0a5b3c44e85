#include "arrays.hpp"

#include <algorithm>
#include <cstdlib>
#include <new>
#include <numeric>

#include "bspline/detail/memory.hpp"

namespace bspline::python {

void value_error(const std::string& message) { throw py::value_error(message); }

Doubles as_doubles(py::handle value, const std::string& name) {
  const py::array array = py::array::ensure(value);  // null where numpy cannot read it
  if (!array)
    value_error(name + ": expected an array of real numbers, got " + std::string(py::str(py::type::of(value))));
  const char kind = array.dtype().kind();
  if (kind == 'c')
    value_error(name + ": expected real numbers, got complex values (dtype " +
                std::string(py::str(py::handle(array.dtype()))) + ")");
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    value_error(name + ": expected real numbers, got dtype " + std::string(py::str(py::handle(array.dtype()))));
  }
  if (py::isinstance<Doubles>(array)) return py::reinterpret_borrow<Doubles>(array);
  Doubles converted = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!converted)
    value_error(name + ": cannot be read as float64 (dtype " + std::string(py::str(py::handle(array.dtype()))) + ")");
  return converted;
}

std::size_t ValueShape::dimension() const {
  const auto count = std::accumulate(shape.begin(), shape.end(), py::ssize_t{1}, std::multiplies<>());
  return static_cast<std::size_t>(count) * (complex ? 2 : 1);
}

py::array copy_of(const double* data, const std::vector<py::ssize_t>& shape, bool complex) {
  py::array array(py::dtype(complex ? "complex128" : "float64"), shape);
  std::copy_n(data, array.nbytes() / sizeof(double), static_cast<double*>(array.mutable_data()));
  return array;
}

py::dtype value_dtype(const ValueShape& shape, bool single) {
  if (shape.complex) return py::dtype(single ? "complex64" : "complex128");
  return py::dtype(single ? "float32" : "float64");
}

namespace {
std::vector<py::ssize_t> full_shape(std::vector<py::ssize_t> leading, const ValueShape& shape) {
  leading.insert(leading.end(), shape.shape.begin(), shape.shape.end());
  return leading;
}

std::string shape_text(const std::vector<py::ssize_t>& shape) {
  std::string text = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) text += (i ? ", " : "") + std::to_string(shape[i]);
  return text + (shape.size() == 1 ? ",)" : ")");
}

// Large arrays in whole transparent huge pages: the first write to fresh memory faults once a
// page, 512 times less often in 2 MiB pages than in 4 KiB ones, and for a fast evaluation those
// faults are a large part of the call. The core's advice, as the Vulkan library's mapped
// buffers take it: where huge pages are off, an ordinary aligned array.
constexpr std::size_t huge_page = std::size_t{2} << 20;
constexpr std::size_t huge_enough = std::size_t{8} << 20;

py::array huge_page_array(const py::dtype& dtype, const std::vector<py::ssize_t>& shape, std::size_t bytes) {
  const std::size_t rounded = (bytes + huge_page - 1) / huge_page * huge_page;
  void* data = std::aligned_alloc(huge_page, rounded);
  if (data == nullptr) throw std::bad_alloc();
  detail::advise_huge_pages(data, rounded);
  const py::capsule owner(data, [](void* memory) { std::free(memory); });
  return py::array(dtype, shape, {}, data, owner);
}
}  // namespace

py::array new_values(std::vector<py::ssize_t> leading, const ValueShape& shape, bool single) {
  const py::dtype dtype = value_dtype(shape, single);
  const std::vector<py::ssize_t> dims = full_shape(std::move(leading), shape);
  const auto count = std::accumulate(dims.begin(), dims.end(), py::ssize_t{1}, std::multiplies<>());
  const std::size_t bytes = static_cast<std::size_t>(count) * static_cast<std::size_t>(dtype.itemsize());
  if (bytes < huge_enough) return py::array(dtype, dims);
  return huge_page_array(dtype, dims, bytes);
}

void check_out(const py::array& out, const std::vector<py::ssize_t>& leading, const ValueShape& shape, bool single) {
  const py::dtype dtype = value_dtype(shape, single);
  if (!out.dtype().is(dtype) && !out.dtype().equal(dtype)) {
    value_error("out: expected dtype " + std::string(py::str(py::handle(dtype))) + ", got " +
                std::string(py::str(py::handle(out.dtype()))));
  }
  const std::vector<py::ssize_t> expected = full_shape(leading, shape);
  const std::vector<py::ssize_t> got(out.shape(), out.shape() + out.ndim());
  if (got != expected) value_error("out: expected shape " + shape_text(expected) + ", got " + shape_text(got));
  if (!(out.flags() & py::array::c_style)) value_error("out: must be C-contiguous (use numpy.ascontiguousarray)");
  if (!out.writeable()) value_error("out: is read-only");
}

}  // namespace bspline::python
