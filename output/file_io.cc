#include "output/file_io.h"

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
  if (file_ == nullptr) fail();
}

OutputFile::~OutputFile() {
  if (file_ != nullptr) std::fclose(file_);
}

void OutputFile::fail() {
  const int error = errno != 0 ? errno : EIO;
  if (file_ != nullptr) {
    std::fclose(file_);  // what was buffered is lost either way
    file_ = nullptr;
  }
  throw WriteError(path_, error);
}

void OutputFile::write(std::string_view text) {
  if (file_ == nullptr) {
    errno = EBADF;
    fail();
  }
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) fail();
}

void OutputFile::flush() {
  if (file_ == nullptr) {
    errno = EBADF;
    fail();
  }
  errno = 0;
  if (std::fflush(file_) != 0) fail();
}

void OutputFile::close() {
  if (file_ == nullptr) return;
  flush();
  errno = 0;
  std::FILE* f = std::exchange(file_, nullptr);
  if (std::fclose(f) != 0) throw WriteError(path_, errno != 0 ? errno : EIO);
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
