/// Linked into every system-test executable: when it ends, the Fast DDS files in /dev/shm that its
/// processes left and nobody holds are removed. Launchers clean up after their own deployments,
/// but these tests also start processes by hand (rogues, strays, inject clients, hand-started
/// orchestrators) and SIGKILL some of them, which no launcher knows of. Only files written since
/// the executable started and held by no live process are touched: safe beside the other
/// tests' deployments, whose own checks (runtime_test.cc's leftovers) look at their footprints.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "deploy/shm_cleanup.h"

namespace {

class ShmLeftovers : public ::testing::Environment {
 public:
  void TearDown() override {
    const auto all = otaform::deploy::ShmFootprint::everything();
    if (const int removed = otaform::deploy::remove_abandoned_shm_files(all, since_); removed > 0) {
      std::printf("removed %d Fast DDS file(s) left in /dev/shm by this test's processes\n",
                  removed);
    }
  }

 private:
  std::filesystem::file_time_type since_ =
      std::filesystem::file_time_type::clock::now() - std::chrono::seconds(1);
};

[[maybe_unused]] ::testing::Environment* const kShmLeftovers =
    ::testing::AddGlobalTestEnvironment(new ShmLeftovers);

}  // namespace
