#include "deploy/shm_cleanup.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fstream>
#include <set>
#include <string>
#include <system_error>
#include <utility>

namespace otaform::deploy {
namespace {

namespace fs = std::filesystem;

bool fast_dds_file(const std::string& name) {
  for (const char* prefix : {"fastrtps_", "fast_datasharing_", "sem.fastrtps_"}) {
    if (name.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

/// The files under `dir` that process directory `proc` (/proc/<pid>) has open (fd) or mapped
/// (maps), added to `out`.
void files_held_by(const fs::path& proc, const fs::path& dir, std::set<fs::path>& out) {
  const std::string prefix = dir.string() + "/";
  std::ifstream maps(proc / "maps");
  for (std::string line; std::getline(maps, line);) {
    const auto at = line.find(prefix);
    if (at == std::string::npos) continue;
    std::string file = line.substr(at);
    if (const auto deleted = file.find(" (deleted)"); deleted != std::string::npos) {
      file.resize(deleted);
    }
    out.insert(file);
  }
  std::error_code fd_ec;
  for (const auto& fd : fs::directory_iterator(proc / "fd", fd_ec)) {
    std::error_code link_ec;
    const fs::path target = fs::read_symlink(fd.path(), link_ec);
    if (!link_ec && target.string().rfind(prefix, 0) == 0) out.insert(target);
  }
}

/// Every file under `dir` that some live process has open or mapped.
std::set<fs::path> files_in_use(const fs::path& dir) {
  std::set<fs::path> used;
  std::error_code ec;
  for (const auto& proc : fs::directory_iterator("/proc", ec)) {
    const std::string pid = proc.path().filename().string();
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    files_held_by(proc.path(), dir, used);
  }
  return used;
}

/// The port P of "fastrtps_port<P>", "fastrtps_port<P>_el", "fastrtps_port<P>_sl" or
/// "sem.fastrtps_port<P>_mutex"; -1 for any other name.
long port_of(const std::string& name) {
  std::string rest;
  for (const char* prefix : {"fastrtps_port", "sem.fastrtps_port"}) {
    if (name.rfind(prefix, 0) == 0) rest = name.substr(std::string(prefix).size());
  }
  const auto digits = rest.find_first_not_of("0123456789");
  if (digits == 0 || rest.empty()) return -1;
  const std::string tail = digits == std::string::npos ? "" : rest.substr(digits);
  if (!tail.empty() && tail != "_el" && tail != "_sl" && tail != "_mutex") return -1;
  if (rest.size() - tail.size() > 6) return -1;
  return std::stol(rest.substr(0, rest.size() - tail.size()));
}

}  // namespace

ShmFootprint::ShmFootprint(int domain, fs::path dir) : domain_(domain), dir_(std::move(dir)) {}

ShmFootprint ShmFootprint::everything(fs::path dir) {
  ShmFootprint all(-1, std::move(dir));
  all.everything_ = true;
  return all;
}

void ShmFootprint::observe(pid_t pid) {
  std::set<fs::path> held;
  files_held_by(fs::path("/proc") / std::to_string(pid), dir_, held);
  for (const fs::path& file : held) {
    if (fast_dds_file(file.filename().string())) observed_.insert(file);
  }
}

bool ShmFootprint::owns(const fs::path& file) const {
  if (everything_ || observed_.count(file) != 0) return true;
  // Fast DDS's ports of domain d: 7400 + 250 d + offsets below 250 (participant ids included).
  const long port = port_of(file.filename().string());
  const long first = 7400L + 250L * domain_;
  return port >= first && port < first + 250;
}

std::vector<fs::path> abandoned_shm_files(const ShmFootprint& footprint, fs::file_time_type since) {
  std::vector<fs::path> candidates;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(footprint.dir(), ec)) {
    if (!fast_dds_file(entry.path().filename().string()) || !footprint.owns(entry.path())) {
      continue;
    }
    std::error_code time_ec;
    const auto written = fs::last_write_time(entry.path(), time_ec);
    if (!time_ec && written >= since) candidates.push_back(entry.path());
  }
  if (candidates.empty()) return candidates;
  const std::set<fs::path> used = files_in_use(footprint.dir());
  std::vector<fs::path> abandoned;
  for (const fs::path& file : candidates) {
    if (used.count(file) == 0) abandoned.push_back(file);
  }
  return abandoned;
}

int remove_abandoned_shm_files(const ShmFootprint& footprint, fs::file_time_type since) {
  int removed = 0;
  for (const fs::path& file : abandoned_shm_files(footprint, since)) {
    std::error_code ec;
    removed += fs::remove(file, ec) ? 1 : 0;
  }
  return removed;
}

int remove_stale_domain_ports(int domain, const fs::path& dir) {
  // A footprint that has observed nothing owns just the domain's port files.
  return remove_abandoned_shm_files(ShmFootprint(domain, dir), fs::file_time_type::min());
}

DiscoveryPortKeeper::DiscoveryPortKeeper(int domain, std::filesystem::path dir)
    : port_(dir / ("fastrtps_port" + std::to_string(7400 + 250 * domain))),
      lock_(port_.string() + "_sl") {}

bool DiscoveryPortKeeper::keep() {
  if (fd_ >= 0) return true;
  std::error_code ignored;
  if (!fs::exists(port_, ignored)) return false;
  // As Fast DDS's RobustSharedLock: the file as it is, or made if its creator removed it.
  int fd = ::open(lock_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fd = ::open(lock_.c_str(), O_CREAT | O_RDONLY | O_CLOEXEC, 0666);
  if (fd < 0) return false;
  if (::flock(fd, LOCK_SH | LOCK_NB) != 0) {  // a zombie test holds it exclusively for a moment
    ::close(fd);
    return false;
  }
  fd_ = fd;
  return true;
}

void DiscoveryPortKeeper::release() {
  if (fd_ < 0) return;
  ::flock(fd_, LOCK_UN);
  ::close(fd_);
  fd_ = -1;
}

}  // namespace otaform::deploy
