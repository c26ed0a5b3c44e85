// Writing results: a file that appears only when complete (written to a temporary file beside
// it, then renamed), and the sample formats (.csv, .f32, .f64, .npy).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>

#include "bspline/detail/memory.hpp"

namespace bspline::cli {

// An output destination: "-" (or empty) is stdout; a path is written through a temporary file
// in the same folder and renamed over `path` by commit(). Destroying an uncommitted file
// removes the temporary, so a failed run leaves no output. Movable, not copyable.
class OutputFile {
 public:
  explicit OutputFile(std::string path);
  OutputFile(OutputFile&&) noexcept;
  OutputFile& operator=(OutputFile&&) = delete;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile();

  // Throws Error(data) "PATH: write failed: ..." on any error.
  void write(std::string_view bytes);
  // Whether write_at() may be used: a file rather than stdout.
  bool seekable() const noexcept { return !temporary_.empty(); }
  // Hands what write() buffered to the file, so that write_at() can place bytes after it.
  void flush();
  // Writes bytes at a byte offset from the file's start, past everything write() wrote and
  // flushed; several threads may call it at once for disjoint ranges. Preconditions: seekable().
  // Throws like write().
  void write_at(std::uint64_t offset, std::string_view bytes) const;
  void commit();
  const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
  std::string temporary_;
  std::FILE* stream_ = nullptr;
  bool committed_ = false;
};

enum class SampleFormat { csv, f32, f64, npy };

// The format for an output path by its extension; stdout ("-" or empty) is CSV.
// Throws Error(parameter) for any other extension.
SampleFormat sample_format_for(const std::string& path);

// Bytes a job of `count` samples of `dimension` values needs in a format (CSV: a lower bound).
double sample_output_bytes(SampleFormat format, double count, std::size_t dimension);

// Streams samples (t, v_1..v_d) into an OutputFile in one of the sample formats.
class SampleWriter {
 public:
  // `total` is the number of samples that will be written (the .npy header holds it);
  // `header` the CSV comment line (without '#').
  SampleWriter(OutputFile& file, SampleFormat format, std::size_t dimension, std::size_t total,
               std::string_view header);
  // values: rows of `dimension` values, one per sample; t: the samples' positions, which only
  // formats that hold them read (see writes_positions(); the others take an empty t).
  void write(std::span<const double> t, std::span<const double> values);
  // The same for SampleFormat::f32, from floats: written as they are.
  void write(std::span<const float> values);
  bool writes_positions() const { return format_ == SampleFormat::csv || format_ == SampleFormat::npy; }
  SampleFormat format() const { return format_; }

  // Whether write_at() may be used: a binary format (a fixed number of bytes a sample) into a
  // file, so that every sample's place in it is known before the ones before it are written.
  bool writes_at_positions() const { return format_ != SampleFormat::csv && file_.seekable(); }
  // Writes samples first, first + 1, ... (t and values as for write()) at their place in the
  // file, through `scratch` (the caller's, one per thread): chunks may come in any order and from
  // several threads at once. Preconditions: writes_at_positions(); each sample written once.
  void write_at(std::size_t first, std::span<const double> t, std::span<const double> values,
                detail::Vector<char>& scratch) const;

 private:
  // A binary format's bytes of the samples, in `bytes` or (.f64) values' own.
  std::string_view encode(std::span<const double> t, std::span<const double> values, detail::Vector<char>& bytes) const;

  OutputFile& file_;
  SampleFormat format_;
  std::size_t dimension_;
  std::size_t header_bytes_ = 0;  // .npy's header, before the first sample
  std::string text_;              // CSV
  detail::Vector<char> binary_;   // .f32, .f64, .npy (a chunk is megabytes: huge pages)
};

}  // namespace bspline::cli
