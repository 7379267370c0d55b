#include "output/directory_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <string_view>

#include "output/file_io.h"

namespace otaform::output {
namespace {

/// The lock file's first line: "<pid> <holder> <seconds since the epoch>".
struct Holder {
  long pid = 0;
  std::string what;
  long long since = 0;
};

Holder read_holder(int fd) {
  char buffer[512] = {};
  const ssize_t got = ::pread(fd, buffer, sizeof buffer - 1, 0);
  Holder h;
  if (got <= 0) return h;
  const std::string_view text(buffer, static_cast<std::size_t>(got));
  const std::string line(text.substr(0, text.find('\n')));
  const auto first = line.find(' ');
  const auto last = line.rfind(' ');
  try {
    h.pid = std::stol(line.substr(0, first));
    if (first != std::string::npos && last > first) {
      h.what = line.substr(first + 1, last - first - 1);
      h.since = std::stoll(line.substr(last + 1));
    }
  } catch (const std::exception&) {  // not ours, or written halfway: nothing to name
    h.pid = 0;
  }
  return h;
}

}  // namespace

DirectoryLock::DirectoryLock(const std::filesystem::path& dir, const std::string& holder) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw WriteError(dir, ec.value());
  const std::filesystem::path path = dir / ".otaform.lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw WriteError(path, errno);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const Holder h = read_holder(fd);
    ::close(fd);
    if (error != EWOULDBLOCK) throw WriteError(path, error);
    if (h.pid != 0 && h.pid == static_cast<long>(::getppid())) return;  // the launcher's
    std::string who = h.pid != 0 ? "pid " + std::to_string(h.pid) : "another process";
    if (!h.what.empty()) who = h.what + " (" + who + ")";
    if (h.since > 0) {
      const auto age = std::chrono::duration_cast<std::chrono::seconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count() -
                       h.since;
      who += ", started " + std::to_string(age) + " s ago";
    }
    throw DirectoryBusy("output directory " + dir.string() + " is in use by " + who +
                        ": wait for it to finish, or give this run another --out");
  }
  const std::string line = std::to_string(::getpid()) + " " + holder + " " +
                           std::to_string(std::chrono::duration_cast<std::chrono::seconds>(
                                              std::chrono::system_clock::now().time_since_epoch())
                                              .count()) +
                           "\n";
  if (::ftruncate(fd, 0) != 0 ||
      ::pwrite(fd, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size())) {
    const int error = errno;
    ::close(fd);
    throw WriteError(path, error);
  }
  fd_ = fd;
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

}  // namespace otaform::output
