#include "deploy/shm_cleanup.h"

#include <fstream>
#include <set>
#include <string>
#include <system_error>

namespace otaform::deploy {
namespace {

namespace fs = std::filesystem;

bool fast_dds_file(const std::string& name) {
  for (const char* prefix : {"fastrtps_", "fast_datasharing_", "sem.fastrtps_"}) {
    if (name.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

/// Every file under `dir` that some live process has open (fd) or mapped (maps).
std::set<fs::path> files_in_use(const fs::path& dir) {
  std::set<fs::path> used;
  const std::string prefix = dir.string() + "/";
  std::error_code ec;
  for (const auto& proc : fs::directory_iterator("/proc", ec)) {
    const std::string pid = proc.path().filename().string();
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream maps(proc.path() / "maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find(prefix);
      if (at == std::string::npos) continue;
      std::string file = line.substr(at);
      if (const auto deleted = file.find(" (deleted)"); deleted != std::string::npos) {
        file.resize(deleted);
      }
      used.insert(file);
    }
    std::error_code fd_ec;
    for (const auto& fd : fs::directory_iterator(proc.path() / "fd", fd_ec)) {
      std::error_code link_ec;
      const fs::path target = fs::read_symlink(fd.path(), link_ec);
      if (!link_ec && target.string().rfind(prefix, 0) == 0) used.insert(target);
    }
  }
  return used;
}

}  // namespace

std::vector<fs::path> abandoned_shm_files(fs::file_time_type since, const fs::path& dir) {
  std::vector<fs::path> candidates;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!fast_dds_file(entry.path().filename().string())) continue;
    std::error_code time_ec;
    const auto written = fs::last_write_time(entry.path(), time_ec);
    if (!time_ec && written >= since) candidates.push_back(entry.path());
  }
  if (candidates.empty()) return candidates;
  const std::set<fs::path> used = files_in_use(dir);
  std::vector<fs::path> abandoned;
  for (const fs::path& file : candidates) {
    if (used.count(file) == 0) abandoned.push_back(file);
  }
  return abandoned;
}

int remove_abandoned_shm_files(fs::file_time_type since, const fs::path& dir) {
  int removed = 0;
  for (const fs::path& file : abandoned_shm_files(since, dir)) {
    std::error_code ec;
    removed += fs::remove(file, ec) ? 1 : 0;
  }
  return removed;
}

}  // namespace otaform::deploy
