#include "io.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>

#include "npy.hpp"

namespace bspline::cli {
namespace {

Error data_error(const std::string& message) { return Error(ErrorKind::data, message); }

}  // namespace

FileBytes read_file(const std::string& path) {
  // A folder opens as a stream on Linux, and reports an absurd size.
  if (std::error_code ignored; std::filesystem::is_directory(path, ignored)) {
    throw data_error(path + ": is a folder, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw data_error(path + ": cannot open: " + std::strerror(errno));
  FileBytes text;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size >= 0) {  // a regular file: one read
    text.resize(static_cast<std::size_t>(size));
    in.seekg(0, std::ios::beg);
    in.read(text.data(), size);
  } else {  // a pipe
    in.clear();
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (in.bad()) throw data_error(path + ": read failed: " + std::strerror(errno));
  return text;
}

namespace {

bool has_extension(const std::string& path, std::string_view extension) {
  if (path.size() < extension.size()) return false;
  for (std::size_t i = 0; i < extension.size(); ++i) {
    const char c = path[path.size() - extension.size() + i];
    if (std::tolower(static_cast<unsigned char>(c)) != extension[i]) return false;
  }
  return true;
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

// Splits a data line into fields: by commas when it has any, else by whitespace.
// An empty field between commas is reported as such.
std::vector<std::string_view> split_fields(std::string_view line, const std::string& where) {
  std::vector<std::string_view> fields;
  if (line.find(',') != std::string_view::npos) {
    for (;;) {
      const std::size_t comma = line.find(',');
      const std::string_view field = trim(line.substr(0, comma));
      if (field.empty()) throw data_error(where + ": empty field in a comma-separated row");
      fields.push_back(field);
      if (comma == std::string_view::npos) break;
      line.remove_prefix(comma + 1);
    }
  } else {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && is_blank(line[i])) ++i;
      std::size_t j = i;
      while (j < line.size() && !is_blank(line[j])) ++j;
      if (j > i) fields.push_back(line.substr(i, j - i));
      i = j;
    }
  }
  return fields;
}

// Calls visit(line_number, content) for every line with data (comments and blanks removed).
template <typename Visit>
void for_each_data_line(std::string_view text, Visit&& visit) {
  std::size_t line_number = 0;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    ++line_number;
    std::string_view line(text.data() + begin, end - begin);
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (!line.empty()) visit(line_number, line);
    begin = end + 1;
  }
}

std::string quote(std::string_view field) {
  constexpr std::size_t shown = 40;
  std::string text(field.substr(0, shown));
  if (field.size() > shown) text += "...";
  for (char& c : text) {
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  }
  return "'" + text + "'";
}

PointTable parse_text_points(const std::string& path, std::string_view text) {
  PointTable table;
  table.path = path;
  std::size_t width = 0;
  bool first_row = true;
  for_each_data_line(text, [&](std::size_t line_number, std::string_view line) {
    const std::string where = path + ":" + std::to_string(line_number);
    const std::vector<std::string_view> fields = split_fields(line, where);
    std::vector<double> numbers(fields.size());
    std::size_t numeric = 0;
    for (std::size_t k = 0; k < fields.size(); ++k) numeric += parse_double(fields[k], numbers[k]) ? 1 : 0;
    if (first_row && numeric == 0) {  // a header row: names, no numbers
      first_row = false;
      width = fields.size();
      return;
    }
    first_row = false;
    if (width == 0) width = fields.size();
    if (fields.size() != width) {
      throw data_error(where + ": expected " + std::to_string(width) + " fields (like the first row), found " +
                       std::to_string(fields.size()));
    }
    if (numeric != fields.size()) {
      for (std::size_t k = 0; k < fields.size(); ++k) {
        double unused;
        if (!parse_double(fields[k], unused)) {
          throw data_error(where + ": field " + std::to_string(k + 1) + " " + quote(fields[k]) + " is not a number");
        }
      }
    }
    table.t.push_back(numbers[0]);
    table.values.insert(table.values.end(), numbers.begin() + 1, numbers.end());
    table.lines.push_back(line_number);
  });
  if (width < 2 && !table.t.empty()) {
    throw data_error(table.where(0) + ": a row needs t and at least one value, found 1 field");
  }
  if (table.t.empty()) throw data_error(path + ": no points (expected rows t,v1,...,vd)");
  table.dimension = width - 1;
  return table;
}

PointTable parse_npy_points(const std::string& path, std::string_view bytes) {
  const NpyView array = read_npy(path, bytes);
  if (array.shape.size() != 2 || array.shape[1] < 2) {
    throw data_error(path + ": shape " + describe_shape(array.shape) +
                     " is not (points, 1 + dimension) with dimension >= 1");
  }
  PointTable table;
  table.path = path;
  const std::size_t rows = array.shape[0];
  const std::size_t columns = array.shape[1];
  if (rows == 0) throw data_error(path + ": no points (shape " + describe_shape(array.shape) + ")");
  table.dimension = columns - 1;
  table.t.resize(rows);
  table.values.resize(rows * table.dimension);
  for (std::size_t i = 0; i < rows; ++i) {
    table.t[i] = array.at(i * columns);
    for (std::size_t k = 0; k < table.dimension; ++k)
      table.values[i * table.dimension + k] = array.at(i * columns + 1 + k);
  }
  return table;
}

}  // namespace

bool parse_double(std::string_view text, double& value) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && ptr == text.data() + text.size();
}

std::string PointTable::where(std::size_t row) const {
  if (row < lines.size()) return path + ":" + std::to_string(lines[row]);
  return path + ": row " + std::to_string(row);
}

PointTable parse_points(const std::string& path, std::string_view bytes) {
  return has_extension(path, ".npy") ? parse_npy_points(path, bytes) : parse_text_points(path, bytes);
}

PointTable read_points(const std::string& path) { return parse_points(path, view(read_file(path))); }

std::vector<double> read_sample_positions(const std::string& path) {
  return parse_sample_positions(path, view(read_file(path)));
}

std::vector<double> parse_sample_positions(const std::string& path, std::string_view text) {
  std::vector<double> positions;
  for_each_data_line(text, [&](std::size_t line_number, std::string_view line) {
    double t = 0.0;
    const std::string where = path + ":" + std::to_string(line_number);
    if (!parse_double(line, t)) throw data_error(where + ": " + quote(line) + " is not a number (one t per line)");
    if (!std::isfinite(t)) throw data_error(where + ": t = " + format_number(t) + " is not finite");
    positions.push_back(t);
  });
  if (positions.empty()) throw data_error(path + ": no sample positions (one t per line)");
  return positions;
}

void rethrow_located(const Error& error, const PointTable& table) {
  if (error.kind() == ErrorKind::parameter) throw error;  // about the options, not the file
  if (error.index()) {
    throw Error(error.kind(), table.where(*error.index()) + ": " + error.what(), error.index());
  }
  throw Error(error.kind(), table.path + ": " + error.what());
}

}  // namespace bspline::cli
