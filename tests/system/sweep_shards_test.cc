/// `otaform sweep --shard I/N` in N separate processes, as a Kubernetes Indexed Job or a Slurm
/// job array runs them (I from JOB_COMPLETION_INDEX, SLURM_ARRAY_TASK_ID), then `otaform sweep
/// merge`: the sweep.csv, heatmap.png and floor.png of the whole sweep, byte for byte. A merge of
/// a missing shard is refused naming it. No DDS.

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kSweep = std::string(OTAFORM_SCENARIOS_DIR) + "/sweep-radio.json";

TEST(SweepShards, FourProcessesOfAShardEachMergeIntoTheWholeSweep) {
  TempDir dir("sweep_shards");
  const fs::path whole = dir.path() / "whole";
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "sweep", kSweep, "--out", whole.string()},
                              dir.path() / "whole.log", milliseconds(120000)),
            0)
      << read_text(dir.path() / "whole.log");
  std::vector<std::unique_ptr<Child>> shards;
  for (int i = 0; i < 4; ++i) {
    const std::string var = i % 2 == 0 ? "JOB_COMPLETION_INDEX" : "SLURM_ARRAY_TASK_ID";
    const fs::path out = dir.path() / ("shard-" + std::to_string(i));
    shards.push_back(std::make_unique<Child>(
        std::vector<std::string>{kBin + "/otaform", "sweep", kSweep, "--shard", var + "/4",
                                 "--threads", "1", "--out", out.string()},
        out.string() + ".log", std::vector<std::string>{var + "=" + std::to_string(i)}));
  }
  for (auto& s : shards) ASSERT_EQ(s->wait(milliseconds(120000)), 0) << s->output();
  for (int i = 0; i < 4; ++i) {
    const fs::path out = dir.path() / ("shard-" + std::to_string(i));
    EXPECT_TRUE(fs::exists(out / "shard.json")) << i;
    EXPECT_FALSE(fs::exists(out / "heatmap.png")) << "a shard draws no figure of its own";
  }
  const fs::path merged = dir.path() / "merged";
  std::vector<std::string> merge = {kBin + "/otaform", "sweep", "merge", "--out", merged.string()};
  for (int i : {3, 1, 0, 2})
    merge.push_back((dir.path() / ("shard-" + std::to_string(i))).string());
  ASSERT_EQ(run_to_completion(merge, dir.path() / "merge.log", milliseconds(60000)), 0)
      << read_text(dir.path() / "merge.log");
  for (const char* file : {"sweep.csv", "heatmap.png", "floor.png"}) {
    const std::string expected = read_text(whole / file);
    ASSERT_FALSE(expected.empty()) << file;
    EXPECT_TRUE(read_text(merged / file) == expected) << file << " differs from the whole sweep's";
  }
  // Three of the four: refused, naming the missing shard, writing nothing.
  merge.pop_back();
  merge[4] = (dir.path() / "three").string();
  EXPECT_EQ(run_to_completion(merge, dir.path() / "three.log", milliseconds(60000)), 2);
  EXPECT_NE(read_text(dir.path() / "three.log").find("shard 2/4 of sweep"), std::string::npos)
      << read_text(dir.path() / "three.log");
  EXPECT_FALSE(fs::exists(dir.path() / "three" / "sweep.csv"));
}

}  // namespace
