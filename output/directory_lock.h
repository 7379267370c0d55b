#pragma once
/// One writer per output directory: `otaform sim`, `otaform run` (and `otaform host` with the
/// orchestrator role) and a hand-started orchestrator hold DIR/.otaform.lock (flock, released
/// by the system when the holder exits, however it exits) while they write DIR. A second run
/// into the same directory (two `otaform run scenarios/paper.json` share out/paper) is refused
/// before it writes anything, instead of overwriting the first one's deployment.json, logs and
/// summary.json.
///
///   output::DirectoryLock lock(out_dir, "otaform sim");  // throws DirectoryBusy
///
/// A process started by the holder (the launcher's orchestrator) shares its lock: the lock file
/// names the holder's pid, and a process whose parent that is goes on.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace otaform::output {

/// DIR is being written by another live process: what() names the directory, that process (pid,
/// what it is, since when) and what to do.
class DirectoryBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DirectoryLock {
 public:
  /// Creates `dir` if needed and takes its lock for `holder` ("otaform run"); throws
  /// DirectoryBusy when another process holds it (and is not this process's parent), WriteError
  /// when the lock file cannot be written.
  DirectoryLock(const std::filesystem::path& dir, const std::string& holder);
  ~DirectoryLock();  ///< releases the lock (the file stays: it is harmless and names the last run)
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

  /// True when the lock is held by this process's parent and this one goes on under it.
  bool shared_with_parent() const { return fd_ < 0; }

 private:
  int fd_ = -1;
};

}  // namespace otaform::output
