#pragma once
/// Writing files so that a full disk or an I/O error is never silent: every write, flush and
/// close is checked, and a failure throws WriteError naming the file and the system's reason
/// (e.g. "No space left on device"). Used for everything otaform writes (CSVs flushed instant by
/// instant, summary.json, scenario.json, the theory tables, report.html, plot scripts, keys).

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace otaform::output {

/// A file that could not be written: what() is "cannot write PATH: REASON".
class WriteError : public std::runtime_error {
 public:
  WriteError(std::filesystem::path path, int error);
  const std::filesystem::path& path() const { return path_; }
  int error() const { return error_; }  ///< errno of the failure

 private:
  std::filesystem::path path_;
  int error_;
};

/// A file opened for writing (truncated), written through in order.
class OutputFile {
 public:
  explicit OutputFile(std::filesystem::path path);
  ~OutputFile();  ///< closes without checking: call close() to know that everything arrived
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(std::string_view text);
  /// Hands everything written so far to the system (what a crash after it keeps).
  void flush();
  /// Flushes and closes; later writes throw.
  void close();
  const std::filesystem::path& path() const { return path_; }

 private:
  [[noreturn]] void fail();
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
};

/// Writes `text` to `path` (truncating it), checked through close.
void write_file(const std::filesystem::path& path, std::string_view text);
/// Writes `text` to PATH.tmp and renames it over `path`: readers see the old file or the new one,
/// never a part (summary.json, rewritten after every run).
void write_file_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace otaform::output
