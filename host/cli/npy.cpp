#include "npy.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>

#include "bspline/error.hpp"

namespace bspline::cli {
namespace {

Error npy_error(const std::string& path, const std::string& what) {
  return Error(ErrorKind::data, path + ": not a readable .npy file: " + what);
}

// The value text of `key` in the header dict, e.g. "'<f8'" or "(3, 2)".
std::string_view dict_value(std::string_view header, std::string_view key, const std::string& path) {
  std::string quoted_key(1, '\'');
  quoted_key.append(key).push_back('\'');
  std::size_t at = header.find(quoted_key);
  if (at == std::string_view::npos) throw npy_error(path, "the header has no " + quoted_key);
  at = header.find(':', at + quoted_key.size());
  if (at == std::string_view::npos) throw npy_error(path, "the header's " + quoted_key + " has no value");
  ++at;
  while (at < header.size() && header[at] == ' ') ++at;
  std::size_t end = at;
  if (at < header.size() && header[at] == '(') {
    end = header.find(')', at);
    if (end == std::string_view::npos) throw npy_error(path, "unterminated shape tuple");
    ++end;
  } else if (at < header.size() && header[at] == '\'') {
    end = header.find('\'', at + 1);
    if (end == std::string_view::npos) throw npy_error(path, "unterminated string in the header");
    ++end;
  } else {
    while (end < header.size() && header[end] != ',' && header[end] != '}') ++end;
    while (end > at && header[end - 1] == ' ') --end;
  }
  return header.substr(at, end - at);
}

std::vector<std::size_t> parse_shape(std::string_view text, const std::string& path) {
  std::vector<std::size_t> shape;
  text.remove_prefix(1);
  text.remove_suffix(1);
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == ',')) ++i;
    if (i == text.size()) break;
    std::size_t value = 0;
    std::size_t digits = 0;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
      const std::size_t digit = static_cast<std::size_t>(text[i] - '0');
      if (value > (std::numeric_limits<std::size_t>::max() - digit) / 10) throw npy_error(path, "shape too large");
      value = value * 10 + digit;
      ++i;
      ++digits;
    }
    if (digits == 0) throw npy_error(path, "bad shape '(" + std::string(text) + ")'");
    shape.push_back(value);
  }
  return shape;
}

}  // namespace

std::string describe_shape(const std::vector<std::size_t>& shape) {
  std::string text = "(";
  for (std::size_t k = 0; k < shape.size(); ++k) {
    if (k > 0) text += ", ";
    text += std::to_string(shape[k]);
  }
  if (shape.size() == 1) text += ",";
  return text + ")";
}

NpyView read_npy(const std::string& path, std::string_view bytes) {
  static constexpr char magic[] = "\x93NUMPY";
  if (bytes.size() < 10 || bytes.substr(0, 6) != std::string_view(magic, 6)) {
    throw npy_error(path, "missing the \\x93NUMPY magic");
  }
  const auto major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_length = 0;
  std::size_t header_start = 0;
  const auto byte = [&](std::size_t i) { return static_cast<std::size_t>(static_cast<unsigned char>(bytes[i])); };
  if (major == 1) {
    header_length = byte(8) | byte(9) << 8;
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw npy_error(path, "truncated header");
    header_length = byte(8) | byte(9) << 8 | byte(10) << 16 | byte(11) << 24;
    header_start = 12;
  } else {
    throw npy_error(path, "format version " + std::to_string(major) + " is not 1, 2 or 3");
  }
  if (bytes.size() - header_start < header_length) throw npy_error(path, "truncated header");
  const std::string_view header = bytes.substr(header_start, header_length);
  const std::string_view descr = dict_value(header, "descr", path);
  const bool little = descr == "'<f8'";
  if (!little && descr != "'>f8'") {
    throw Error(ErrorKind::data, path + ": dtype " + std::string(descr) +
                                     " is not float64 ('<f8'); save with "
                                     "np.save(path, array.astype(np.float64))");
  }
  const std::string_view order = dict_value(header, "fortran_order", path);
  if (order != "False" && order != "True") throw npy_error(path, "bad fortran_order " + std::string(order));
  const std::string_view shape_text = dict_value(header, "shape", path);
  if (shape_text.empty() || shape_text.front() != '(') throw npy_error(path, "bad shape " + std::string(shape_text));

  NpyView array;
  array.shape = parse_shape(shape_text, path);
  array.fortran_order = order == "True";
  array.little_endian = little;
  std::size_t count = 1;
  for (std::size_t extent : array.shape) {
    if (extent != 0 && count > std::numeric_limits<std::size_t>::max() / 8 / extent) {
      throw npy_error(path, "shape " + describe_shape(array.shape) + " is too large");
    }
    count *= extent;
  }
  const std::size_t data_start = header_start + header_length;
  const std::size_t available = bytes.size() - data_start;
  if (available != count * 8) {
    throw Error(ErrorKind::data, path + ": shape " + describe_shape(array.shape) + " needs " +
                                     std::to_string(count * 8) + " bytes of data, the file has " +
                                     std::to_string(available));
  }
  array.data = bytes.substr(data_start);
  return array;
}

double NpyView::at(std::size_t index) const {
  if (fortran_order && shape.size() == 2) {  // C index (i, j) lies at j * rows + i
    index = (index % shape[1]) * shape[0] + index / shape[1];
  }
  std::uint64_t bits;
  std::memcpy(&bits, data.data() + index * 8, 8);
  if (little_endian != (std::endian::native == std::endian::little)) bits = __builtin_bswap64(bits);
  return std::bit_cast<double>(bits);
}

std::string npy_header(const std::vector<std::size_t>& shape) {
  std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': " + describe_shape(shape) + ", }";
  // magic (6) + version (2) + length (2) + dict + padding + '\n', a multiple of 64.
  const std::size_t unpadded = 10 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  std::string header("\x93NUMPY\x01\x00", 8);
  header += static_cast<char>(dict.size() & 0xff);
  header += static_cast<char>(dict.size() >> 8);
  return header + dict;
}

}  // namespace bspline::cli
