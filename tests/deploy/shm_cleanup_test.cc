#include "deploy/shm_cleanup.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace otaform::deploy {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> names(const std::vector<fs::path>& files) {
  std::vector<std::string> out;
  for (const auto& f : files) out.push_back(f.filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ShmCleanup, FindsOnlyFastDdsFilesWrittenSinceThatNoProcessHolds) {
  const fs::path dir = fs::path(::testing::TempDir()) / "otaform_shm_cleanup";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto touch = [&](const std::string& name) { std::ofstream(dir / name) << "x"; };
  touch("fastrtps_0123456789abcdef");  // old: written before `since`
  fs::last_write_time(dir / "fastrtps_0123456789abcdef",
                      fs::file_time_type::clock::now() - std::chrono::hours(1));
  const auto since = fs::file_time_type::clock::now() - std::chrono::seconds(1);
  touch("fastrtps_fedcba9876543210");          // abandoned
  touch("fastrtps_fedcba9876543210_el");       // abandoned
  touch("fast_datasharing_01.0f.aa_0.0.3.4");  // abandoned
  touch("sem.fastrtps_port7410_mutex");        // abandoned
  touch("fastrtps_port7411");                  // open below
  touch("fastrtps_port7412");                  // mapped below
  touch("not_fast_dds");                       // someone else's
  const int fd = ::open((dir / "fastrtps_port7411").c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  const int mapped_fd = ::open((dir / "fastrtps_port7412").c_str(), O_RDONLY);
  ASSERT_GE(mapped_fd, 0);
  void* map = ::mmap(nullptr, 1, PROT_READ, MAP_SHARED, mapped_fd, 0);
  ASSERT_NE(map, MAP_FAILED);
  ::close(mapped_fd);  // held by the mapping alone

  const auto found = names(abandoned_shm_files(since, dir));

  EXPECT_EQ(found, (std::vector<std::string>{
                       "fast_datasharing_01.0f.aa_0.0.3.4", "fastrtps_fedcba9876543210",
                       "fastrtps_fedcba9876543210_el", "sem.fastrtps_port7410_mutex"}));
  EXPECT_EQ(remove_abandoned_shm_files(since, dir), 4);
  EXPECT_TRUE(fs::exists(dir / "fastrtps_port7411"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_port7412"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_0123456789abcdef"));
  EXPECT_TRUE(fs::exists(dir / "not_fast_dds"));
  ::munmap(map, 1);
  ::close(fd);
  EXPECT_EQ(names(abandoned_shm_files(since, dir)),
            (std::vector<std::string>{"fastrtps_port7411", "fastrtps_port7412"}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace otaform::deploy
