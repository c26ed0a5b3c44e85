// Reading what the CLI is given: point tables (text or .npy) and sample positions. Every
// problem becomes an Error whose message names the file and the line (or row) and the value.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "bspline/detail/memory.hpp"
#include "bspline/error.hpp"
#include "bspline/interpolate.hpp"

namespace bspline::cli {

// Points read from a file: rows t, v1..vd.
struct PointTable {
  std::string path;
  detail::Vector<double> t;
  detail::Vector<double> values;  // row-major, t.size() rows of `dimension` values
  std::size_t dimension = 0;
  std::vector<std::size_t> lines;  // source line of each row (text files; empty for .npy)

  Points points() const { return {t, values, dimension}; }
  // "file:line" (text) or "file: row i" (.npy) for row i, to prefix a message about that row.
  std::string where(std::size_t row) const;
};

// Reads `path` by its extension: .npy (float64, shape (rows, 1 + d), C or Fortran order) or
// text (rows "t,v1,...,vd" split by commas or whitespace, '#' comments, an optional header
// row, every row as wide). Throws Error(data) naming the file, line and value.
PointTable read_points(const std::string& path);
// The same for a file's content already in memory (`path` names it in messages and chooses
// the format by its extension).
PointTable parse_points(const std::string& path, std::string_view bytes);

// Reads one finite t per line ('#' comments and blank lines allowed).
std::vector<double> read_sample_positions(const std::string& path);
std::vector<double> parse_sample_positions(const std::string& path, std::string_view text);

// Re-throws a core Error about row `index` of the table with the row's location in front.
[[noreturn]] void rethrow_located(const Error& error, const PointTable& table);

// A file's bytes, in huge pages where it is large (on virtual machines 4 KiB page faults are
// costly).
using FileBytes = detail::Vector<char>;
inline std::string_view view(const FileBytes& bytes) { return {bytes.data(), bytes.size()}; }
// The whole content of a file (or pipe). Throws Error(data) naming the file.
FileBytes read_file(const std::string& path);

// Parses a whole string as a double (leading '+' allowed); false if it is not one.
bool parse_double(std::string_view text, double& value);

}  // namespace bspline::cli
