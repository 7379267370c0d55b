#pragma once
/// Writing files so that a full disk or an I/O error is never silent: every write, flush and
/// close is checked, and a failure throws WriteError naming the file and the system's reason
/// (e.g. "No space left on device"). Used for everything otaform writes (CSVs flushed instant by
/// instant, summary.json, scenario.json, the theory tables, report.html, plot scripts, keys).

#include <cstdint>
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
///
/// A file written in whole pieces (a CSV's rows, instant by instant) calls commit() after each:
/// once it has, a write, flush or close that fails cuts the file back to the last commit before
/// WriteError is thrown, so that on a full disk it still ends with a whole row (the system may
/// have taken part of the failed write: a row cut in the middle). A file never committed keeps
/// what arrived (an MCAP recording: its readers take a cut-off tail).
class OutputFile {
 public:
  explicit OutputFile(std::filesystem::path path);
  ~OutputFile();  ///< closes without checking: call close() to know that everything arrived
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(std::string_view text);
  /// Hands everything written so far to the system (what a crash after it keeps).
  void flush();
  /// Flushes and marks everything written so far as whole: what a later failure cuts back to.
  void commit();
  /// Cuts the file back to its last commit and closes it, unchecked: a file written together with
  /// one that failed drops the same piece (a run's CSVs all end at the same instant). Without a
  /// commit, only closes. Later writes throw.
  void abandon();
  /// Flushes and closes; later writes throw.
  void close();
  const std::filesystem::path& path() const { return path_; }
  /// Bytes of the file up to its last commit (0 before the first).
  std::uintmax_t committed_size() const { return committed_ < 0 ? 0 : committed_; }

 private:
  [[noreturn]] void fail(int error);
  /// Drops what is buffered, cuts the file back to the last commit (if any) and closes it.
  void cut_back_and_close();
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  std::intmax_t written_ = 0;     ///< bytes handed to write() so far
  std::intmax_t committed_ = -1;  ///< written_ at the last commit(); -1: never committed
};

/// Writes `text` to `path` (truncating it), checked through close.
void write_file(const std::filesystem::path& path, std::string_view text);
/// Writes `text` to PATH.tmp and renames it over `path`: readers see the old file or the new one,
/// never a part (summary.json, rewritten after every run).
void write_file_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace otaform::output
