#pragma once
/// Fast DDS's shared-memory transport keeps its segments, ports and their locks as files in
/// /dev/shm; a process that dies without leaving the domain (kill -9, a crash, an abort) leaves
/// them behind (14-22 files per fault, measured). The launcher removes what its own deployment
/// left, and nothing of anybody else's (another deployment on this machine may be running, or
/// crashing, at the same time):
///   - the files its processes were seen holding while they ran (ShmFootprint::observe, every
///     250 ms of the launcher's supervision: segments are named at random, so seeing them held is
///     the only way to know whose they are), and
///   - the port files of its DDS domain (fastrtps_port<P>, P in 7400 + 250 d .. + 249: Fast DDS's
///     port formula),
/// that changed since the launch and that no live process has open or mapped (what `fastdds shm
/// clean` does, also for data-sharing segments and port files without a lock file).
///
///   ShmFootprint footprint(domain);
///   while (running) footprint.observe(child_pid);
///   remove_abandoned_shm_files(footprint, started);

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace otaform::deploy {

/// The files in /dev/shm (or `dir`) that belong to one deployment on DDS domain `domain`.
class ShmFootprint {
 public:
  explicit ShmFootprint(int domain, std::filesystem::path dir = "/dev/shm");
  /// Every Fast DDS file in `dir`, whoever's: for the system tests' executables, whose processes
  /// (hand-started or killed, beside the launchers) leave files no launcher knows of. Safe beside
  /// running deployments all the same: a file some live process holds is never abandoned.
  static ShmFootprint everything(std::filesystem::path dir = "/dev/shm");

  /// Adds the Fast DDS files that process `pid` has open or mapped now (none if it is gone).
  void observe(pid_t pid);
  /// A file seen held by one of the deployment's processes, or a port file of its domain.
  bool owns(const std::filesystem::path& file) const;

  const std::filesystem::path& dir() const { return dir_; }
  const std::set<std::filesystem::path>& observed() const { return observed_; }

 private:
  int domain_;
  bool everything_ = false;
  std::filesystem::path dir_;
  std::set<std::filesystem::path> observed_;
};

/// Fast DDS's files in footprint.dir() (fastrtps_*, fast_datasharing_*, sem.fastrtps_*) that the
/// footprint owns, modified at or after `since`, that no live process has open or mapped.
std::vector<std::filesystem::path> abandoned_shm_files(const ShmFootprint& footprint,
                                                       std::filesystem::file_time_type since);

/// Removes abandoned_shm_files(footprint, since); returns how many were removed.
int remove_abandoned_shm_files(const ShmFootprint& footprint,
                               std::filesystem::file_time_type since);

/// Before a deployment starts: removes the port files of DDS domain `domain` (fastrtps_port<P>,
/// its _el, _sl and mutex) that no live process has open or mapped, however old; returns how many.
/// A deployment killed whole (its launcher too: kill -9 of the process group, a reboot of a
/// container) leaves them, and nobody else removes them: the next deployment on the domain would
/// take a dead discovery port for its own (DiscoveryPortKeeper locks what exists), whose mutex the
/// killed processes may have died holding. Measured: the third run on such a domain failed its
/// discovery (6 of 7 processes not discovered in 30 s), 2 of 2 times; with these files removed,
/// 4 of 4 runs passed. A port some live process holds (another deployment's) is never removed.
int remove_stale_domain_ports(int domain, const std::filesystem::path& dir = "/dev/shm");

/// Keeps DDS domain `domain`'s shared-memory discovery port (fastrtps_port<7400 + 250 d>, the
/// multicast port every participant of the domain reads) alive for as long as it is held.
///
/// Why: Fast DDS takes that port for dead ("zombie") when nobody holds the shared file lock on
/// its `_sl` file, and only the process that created the port holds it. Once that process is
/// killed (kill -9, a crash), the next participant to join removes the port and makes a new one,
/// while every participant already there goes on reading the old one: from then on nobody on the
/// domain hears a newcomer (a rejoining agent or channel, `otaform inject`). Measured: 1 in 3 to
/// 1 in 10 kills of an agent (whichever process started first created the port). The launcher
/// holds the same shared lock (flock LOCK_SH on the `_sl` file, as Fast DDS's RobustSharedLock),
/// so a killed creator takes nobody's port with it.
class DiscoveryPortKeeper {
 public:
  explicit DiscoveryPortKeeper(int domain, std::filesystem::path dir = "/dev/shm");
  ~DiscoveryPortKeeper() { release(); }
  DiscoveryPortKeeper(const DiscoveryPortKeeper&) = delete;
  DiscoveryPortKeeper& operator=(const DiscoveryPortKeeper&) = delete;

  /// Takes the lock once the port exists (call it while the processes start and run: the first
  /// of them creates it); whether it is held.
  bool keep();
  /// Lets go: before the leftovers are removed (a file the launcher holds is nobody's leftover).
  void release();
  bool held() const { return fd_ >= 0; }
  /// The port's lock file.
  const std::filesystem::path& lock_file() const { return lock_; }

 private:
  std::filesystem::path port_;
  std::filesystem::path lock_;
  int fd_ = -1;
};

}  // namespace otaform::deploy
