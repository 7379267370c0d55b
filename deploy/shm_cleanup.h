#pragma once
/// Fast DDS's shared-memory transport keeps its segments, ports and their locks as files in
/// /dev/shm; a process that dies without leaving the domain (kill -9, a crash, an abort) leaves
/// them behind (14-22 files per fault, measured). The launcher knows when its deployment started:
/// after its processes are gone it removes the Fast DDS files that changed since then and that no
/// live process has open or mapped (what `fastdds shm clean` does, also for data-sharing segments
/// and port files without a lock file).

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace otaform::deploy {

/// Fast DDS's files in `dir` (fastrtps_*, fast_datasharing_*, sem.fastrtps_*) modified at or
/// after `since` that no live process has open or mapped.
std::vector<std::filesystem::path> abandoned_shm_files(
    std::filesystem::file_time_type since, const std::filesystem::path& dir = "/dev/shm");

/// Removes abandoned_shm_files(since, dir); returns how many were removed.
int remove_abandoned_shm_files(std::filesystem::file_time_type since,
                               const std::filesystem::path& dir = "/dev/shm");

}  // namespace otaform::deploy
