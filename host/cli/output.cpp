#include "output.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cassert>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <utility>

#include "bspline/error.hpp"
#include "npy.hpp"
#include "spline_json.hpp"

namespace bspline::cli {
namespace {

bool is_stdout(const std::string& path) { return path.empty() || path == "-"; }

Error write_error(const std::string& path, int error_number) {
  return Error(ErrorKind::data,
               (is_stdout(path) ? std::string("stdout") : path) + ": write failed: " + std::strerror(error_number));
}

// A run stopped by SIGINT, SIGTERM or SIGHUP, or by SIGXFSZ (a write past the file size
// limit, ulimit -f), removes the temporary file it was writing, then dies of the signal as it
// would have. The handler can only reach a static buffer (one output is written at a time);
// unlink is async-signal-safe.
char pending_temporary[4096];
volatile std::sig_atomic_t pending_armed = 0;

extern "C" void remove_temporary_and_die(int signal_number) {
  if (pending_armed != 0) ::unlink(pending_temporary);
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

void arm_interrupt_cleanup(const std::string& temporary) {
  pending_armed = 0;
  if (temporary.size() >= sizeof pending_temporary) return;  // such a path keeps the default
  std::memcpy(pending_temporary, temporary.c_str(), temporary.size() + 1);
  static const bool installed = [] {
    for (int signal_number : {SIGINT, SIGTERM, SIGHUP, SIGXFSZ}) {
      struct sigaction previous {};
      sigaction(signal_number, nullptr, &previous);
      if (previous.sa_handler == SIG_IGN) continue;  // ignored by whoever started us: stays so
      struct sigaction action {};
      action.sa_handler = remove_temporary_and_die;
      sigemptyset(&action.sa_mask);
      sigaction(signal_number, &action, nullptr);
    }
    return true;
  }();
  (void)installed;
  pending_armed = 1;
}

void disarm_interrupt_cleanup() { pending_armed = 0; }

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (is_stdout(path_)) {
    stream_ = stdout;
    return;
  }
  const std::size_t slash = path_.rfind('/');
  const std::string folder = slash == std::string::npos ? "." : path_.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path_ : path_.substr(slash + 1);
  if (name.empty()) throw Error(ErrorKind::parameter, path_ + ": the output path names a folder, not a file");
  std::string pattern = (slash == std::string::npos ? std::string() : folder) + "." + name + ".tmp-XXXXXX";
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0) throw Error(ErrorKind::data, path_ + ": cannot create the output file: " + std::strerror(errno));
  ::fchmod(fd, 0644);
  temporary_ = pattern;
  arm_interrupt_cleanup(temporary_);
  stream_ = ::fdopen(fd, "wb");
  if (stream_ == nullptr) {
    const int saved = errno;
    ::close(fd);
    ::unlink(temporary_.c_str());
    throw write_error(path_, saved);
  }
}

OutputFile::OutputFile(OutputFile&& other) noexcept
    : path_(std::move(other.path_)),
      temporary_(std::move(other.temporary_)),
      stream_(std::exchange(other.stream_, nullptr)),
      committed_(other.committed_) {}

OutputFile::~OutputFile() {
  if (stream_ == nullptr || temporary_.empty()) return;
  if (!committed_) {
    std::fclose(stream_);
    ::unlink(temporary_.c_str());
    disarm_interrupt_cleanup();
  }
}

void OutputFile::write(std::string_view bytes) {
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), stream_) != bytes.size()) throw write_error(path_, errno);
}

void OutputFile::flush() {
  if (std::fflush(stream_) != 0) throw write_error(path_, errno);
}

void OutputFile::write_at(std::uint64_t offset, std::string_view bytes) const {
  assert(seekable());
  const int fd = ::fileno(stream_);
  while (!bytes.empty()) {
    const ssize_t written = ::pwrite(fd, bytes.data(), bytes.size(), static_cast<off_t>(offset));
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) throw write_error(path_, written < 0 ? errno : EIO);
    bytes.remove_prefix(static_cast<std::size_t>(written));
    offset += static_cast<std::uint64_t>(written);
  }
}

void OutputFile::commit() {
  flush();
  if (temporary_.empty()) {  // stdout
    committed_ = true;
    return;
  }
  const int closed = std::fclose(stream_);
  const int saved = errno;
  stream_ = nullptr;
  if (closed != 0) {
    ::unlink(temporary_.c_str());
    disarm_interrupt_cleanup();
    throw write_error(path_, saved);
  }
  const int renamed = std::rename(temporary_.c_str(), path_.c_str());
  disarm_interrupt_cleanup();
  if (renamed != 0) {
    const int rename_errno = errno;
    ::unlink(temporary_.c_str());
    throw Error(ErrorKind::data, path_ + ": cannot create the output file: " + std::strerror(rename_errno));
  }
  committed_ = true;
}

SampleFormat sample_format_for(const std::string& path) {
  if (is_stdout(path)) return SampleFormat::csv;
  const std::size_t dot = path.rfind('.');
  std::string extension = dot == std::string::npos ? "" : path.substr(dot);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".csv") return SampleFormat::csv;
  if (extension == ".f32") return SampleFormat::f32;
  if (extension == ".f64") return SampleFormat::f64;
  if (extension == ".npy") return SampleFormat::npy;
  throw Error(ErrorKind::parameter,
              "-o " + path + ": unknown output format '" + extension + "' (use .csv, .f32, .f64 or .npy)");
}

namespace {
// The bytes of one sample in a binary format (each sample the same size); 0 for CSV.
std::size_t binary_sample_bytes(SampleFormat format, std::size_t dimension) {
  switch (format) {
    case SampleFormat::f32:
      return dimension * sizeof(float);
    case SampleFormat::f64:
      return dimension * sizeof(double);
    case SampleFormat::npy:
      return (dimension + 1) * sizeof(double);  // t, then the values
    case SampleFormat::csv:
      return 0;
  }
  return 0;
}
}  // namespace

double sample_output_bytes(SampleFormat format, double count, std::size_t dimension) {
  if (format == SampleFormat::csv)
    return count * static_cast<double>(dimension + 1) * 2;  // a digit and a separator each
  const double header = format == SampleFormat::npy ? 128 : 0;
  return header + count * static_cast<double>(binary_sample_bytes(format, dimension));
}

SampleWriter::SampleWriter(OutputFile& file, SampleFormat format, std::size_t dimension, std::size_t total,
                           std::string_view header)
    : file_(file), format_(format), dimension_(dimension) {
  static_assert(std::endian::native == std::endian::little, "raw outputs are written little-endian");
  if (format_ == SampleFormat::csv) {
    file_.write("# " + std::string(header) + "\n");
  } else if (format_ == SampleFormat::npy) {
    const std::string npy = npy_header({total, dimension_ + 1});
    header_bytes_ = npy.size();
    file_.write(npy);
  }
  if (writes_at_positions()) file_.flush();  // the samples may then go straight to their places
}

void SampleWriter::write(std::span<const float> values) {
  assert(format_ == SampleFormat::f32);
  file_.write(std::string_view(reinterpret_cast<const char*>(values.data()), values.size_bytes()));
}

void SampleWriter::write(std::span<const double> t, std::span<const double> values) {
  if (format_ != SampleFormat::csv) {
    file_.write(encode(t, values, binary_));
    return;
  }
  const std::size_t d = dimension_;
  assert(t.size() * d == values.size());
  text_.clear();
  for (std::size_t i = 0; i < t.size(); ++i) {
    append_number(text_, t[i]);
    for (std::size_t k = 0; k < d; ++k) {
      text_ += ',';
      append_number(text_, values[i * d + k]);
    }
    text_ += '\n';
  }
  file_.write(text_);
}

void SampleWriter::write_at(std::size_t first, std::span<const double> t, std::span<const double> values,
                            detail::Vector<char>& scratch) const {
  assert(writes_at_positions());
  const std::uint64_t offset =
      header_bytes_ + static_cast<std::uint64_t>(first) * binary_sample_bytes(format_, dimension_);
  file_.write_at(offset, encode(t, values, scratch));
}

std::string_view SampleWriter::encode(std::span<const double> t, std::span<const double> values,
                                      detail::Vector<char>& bytes) const {
  const std::size_t d = dimension_;
  assert(!writes_positions() || t.size() * d == values.size());
  switch (format_) {
    case SampleFormat::f32:
      bytes.resize(values.size() * sizeof(float));
      for (std::size_t i = 0; i < values.size(); ++i) {
        const auto v = static_cast<float>(values[i]);
        std::memcpy(bytes.data() + i * sizeof(float), &v, sizeof(float));
      }
      break;
    case SampleFormat::f64:  // the doubles as they are
      return {reinterpret_cast<const char*>(values.data()), values.size_bytes()};
    case SampleFormat::npy:
      bytes.resize(t.size() * (d + 1) * sizeof(double));
      for (std::size_t i = 0; i < t.size(); ++i) {
        char* row = bytes.data() + i * (d + 1) * sizeof(double);
        std::memcpy(row, &t[i], sizeof(double));
        std::memcpy(row + sizeof(double), values.data() + i * d, d * sizeof(double));
      }
      break;
    case SampleFormat::csv:
      assert(false);  // text: write() formats it
      break;
  }
  return {bytes.data(), bytes.size()};
}

}  // namespace bspline::cli
