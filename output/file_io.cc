#include "output/file_io.h"

#include <stdio_ext.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

namespace otaform::output {

WriteError::WriteError(std::filesystem::path path, int error)
    : std::runtime_error("cannot write " + path.string() + ": " + std::strerror(error)),
      path_(std::move(path)),
      error_(error) {}

OutputFile::OutputFile(std::filesystem::path path) : path_(std::move(path)) {
  file_ = std::fopen(path_.c_str(), "w");
  if (file_ == nullptr) fail(errno);
}

OutputFile::~OutputFile() {
  if (file_ != nullptr) std::fclose(file_);
}

void OutputFile::cut_back_and_close() {
  if (file_ == nullptr) return;
  // What is still buffered would go out on fclose, after the cut (or fail again): dropped.
  __fpurge(file_);
  if (committed_ >= 0 && ::ftruncate(::fileno(file_), static_cast<off_t>(committed_)) != 0) {
    // Nothing more to do: the error being reported is the write's, and a cut needs no space.
  }
  std::fclose(file_);
  file_ = nullptr;
}

void OutputFile::fail(int error) {
  if (error == 0) error = EIO;
  cut_back_and_close();
  throw WriteError(path_, error);
}

void OutputFile::write(std::string_view text) {
  if (file_ == nullptr) fail(EBADF);
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) fail(errno);
  written_ += static_cast<std::intmax_t>(text.size());
}

void OutputFile::flush() {
  if (file_ == nullptr) fail(EBADF);
  errno = 0;
  if (std::fflush(file_) != 0) fail(errno);
}

void OutputFile::commit() {
  flush();
  committed_ = written_;
}

void OutputFile::abandon() { cut_back_and_close(); }

void OutputFile::close() {
  if (file_ == nullptr) return;
  flush();
  errno = 0;
  std::FILE* f = std::exchange(file_, nullptr);
  if (std::fclose(f) != 0) {
    const int error = errno != 0 ? errno : EIO;
    // Everything was flushed, yet the system reports a failure (a deferred I/O error): the
    // file may hold less than was written, so it too goes back to what was whole.
    if (committed_ >= 0 && ::truncate(path_.c_str(), static_cast<off_t>(committed_)) != 0) {
      // as in cut_back_and_close: the error reported is the close's
    }
    throw WriteError(path_, error);
  }
}

void write_file(const std::filesystem::path& path, std::string_view text) {
  OutputFile file(path);
  file.write(text);
  file.close();
}

void write_file_atomically(const std::filesystem::path& path, std::string_view text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  try {
    write_file(tmp, text);
  } catch (const WriteError&) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);  // no half file left behind
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw WriteError(path, ec.value());
}

}  // namespace otaform::output
