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

TEST(ShmCleanup, FindsOnlyTheDeploymentsFilesWrittenSinceThatNoProcessHolds) {
  const fs::path dir = fs::path(::testing::TempDir()) / "otaform_shm_cleanup";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto touch = [&](const std::string& name) { std::ofstream(dir / name) << "x"; };
  touch("fastrtps_0123456789abcdef");  // old: written before `since`
  const auto since = fs::file_time_type::clock::now() - std::chrono::seconds(1);
  touch("fastrtps_fedcba9876543210");          // the deployment's (seen held), abandoned
  touch("fastrtps_fedcba9876543210_el");       // the deployment's, abandoned
  touch("fast_datasharing_01.0f.aa_0.0.3.4");  // the deployment's, abandoned
  touch("fastrtps_0badc0ffee000000");          // abandoned, never seen: another deployment's
  touch("sem.fastrtps_port7410_mutex");        // a port of domain 0: the deployment's domain
  touch("fastrtps_port7649_el");               // the last port of domain 0
  touch("sem.fastrtps_port7660_mutex");        // a port of domain 1: not its domain
  touch("fastrtps_port7411");                  // open below
  touch("fastrtps_port7412");                  // mapped below
  touch("not_fast_dds");                       // someone else's
  fs::last_write_time(dir / "fastrtps_0123456789abcdef",
                      fs::file_time_type::clock::now() - std::chrono::hours(1));
  ShmFootprint footprint(0, dir);
  {  // this process holds the deployment's segments for a moment: observe() sees them
    std::vector<int> held;
    for (const char* name :
         {"fastrtps_0123456789abcdef", "fastrtps_fedcba9876543210", "fastrtps_fedcba9876543210_el",
          "fast_datasharing_01.0f.aa_0.0.3.4", "not_fast_dds"}) {
      held.push_back(::open((dir / name).c_str(), O_RDONLY));
      ASSERT_GE(held.back(), 0) << name;
    }
    footprint.observe(::getpid());
    for (const int fd : held) ::close(fd);
  }
  EXPECT_EQ(footprint.observed().size(), 4u) << "Fast DDS's files only";
  const int fd = ::open((dir / "fastrtps_port7411").c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  const int mapped_fd = ::open((dir / "fastrtps_port7412").c_str(), O_RDONLY);
  ASSERT_GE(mapped_fd, 0);
  void* map = ::mmap(nullptr, 1, PROT_READ, MAP_SHARED, mapped_fd, 0);
  ASSERT_NE(map, MAP_FAILED);
  ::close(mapped_fd);  // held by the mapping alone

  const auto found = names(abandoned_shm_files(footprint, since));

  EXPECT_EQ(found,
            (std::vector<std::string>{"fast_datasharing_01.0f.aa_0.0.3.4",
                                      "fastrtps_fedcba9876543210", "fastrtps_fedcba9876543210_el",
                                      "fastrtps_port7649_el", "sem.fastrtps_port7410_mutex"}));
  EXPECT_EQ(remove_abandoned_shm_files(footprint, since), 5);
  for (const char* kept :
       {"fastrtps_port7411", "fastrtps_port7412", "fastrtps_0123456789abcdef",
        "fastrtps_0badc0ffee000000", "sem.fastrtps_port7660_mutex", "not_fast_dds"}) {
    EXPECT_TRUE(fs::exists(dir / kept)) << kept;
  }
  ::munmap(map, 1);
  ::close(fd);
  EXPECT_EQ(names(abandoned_shm_files(footprint, since)),
            (std::vector<std::string>{"fastrtps_port7411", "fastrtps_port7412"}));
  fs::remove_all(dir);
}

TEST(ShmCleanup, BeforeAStartEveryPortFileOfTheDomainNoProcessHoldsGoesHoweverOld) {
  const fs::path dir = fs::path(::testing::TempDir()) / "otaform_shm_stale_ports";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto touch = [&](const std::string& name) { std::ofstream(dir / name) << "x"; };
  // What a deployment of domain 0 killed whole left, a day ago.
  for (const char* name : {"fastrtps_port7400", "fastrtps_port7400_el", "fastrtps_port7400_sl",
                           "sem.fastrtps_port7400_mutex", "fastrtps_port7413"}) {
    touch(name);
    fs::last_write_time(dir / name, fs::file_time_type::clock::now() - std::chrono::hours(24));
  }
  touch("fastrtps_port7412");            // held below: a live deployment's
  touch("fastrtps_port7650");            // domain 1
  touch("fastrtps_0123456789abcdef");    // a segment: nobody knows whose, it stays
  touch("fast_datasharing_01.0f.aa_0");  // the same
  const int fd = ::open((dir / "fastrtps_port7412").c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);

  EXPECT_EQ(remove_stale_domain_ports(0, dir), 5);

  for (const char* gone : {"fastrtps_port7400", "fastrtps_port7400_el", "fastrtps_port7400_sl",
                           "sem.fastrtps_port7400_mutex", "fastrtps_port7413"}) {
    EXPECT_FALSE(fs::exists(dir / gone)) << gone;
  }
  for (const char* kept : {"fastrtps_port7412", "fastrtps_port7650", "fastrtps_0123456789abcdef",
                           "fast_datasharing_01.0f.aa_0"}) {
    EXPECT_TRUE(fs::exists(dir / kept)) << kept;
  }
  ::close(fd);
  EXPECT_EQ(remove_stale_domain_ports(0, dir), 1);  // no longer held
  fs::remove_all(dir);
}

TEST(ShmCleanup, ADeploymentOwnsThePortFilesOfItsDomainOnly) {
  const ShmFootprint d7(7, "/dev/shm");  // ports 7400 + 1750 = 9150 .. 9399
  EXPECT_TRUE(d7.owns("/dev/shm/fastrtps_port9150"));
  EXPECT_TRUE(d7.owns("/dev/shm/fastrtps_port9161_el"));
  EXPECT_TRUE(d7.owns("/dev/shm/fastrtps_port9399_sl"));
  EXPECT_TRUE(d7.owns("/dev/shm/sem.fastrtps_port9160_mutex"));
  EXPECT_FALSE(d7.owns("/dev/shm/fastrtps_port9149"));
  EXPECT_FALSE(d7.owns("/dev/shm/fastrtps_port9400"));
  EXPECT_FALSE(d7.owns("/dev/shm/fastrtps_port9150_other"));
  EXPECT_FALSE(d7.owns("/dev/shm/fastrtps_port"));
  EXPECT_FALSE(d7.owns("/dev/shm/fastrtps_port99999999999999999999"));
  EXPECT_FALSE(d7.owns("/dev/shm/fastrtps_9150"));
}

}  // namespace
}  // namespace otaform::deploy
