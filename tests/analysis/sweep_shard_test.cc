#include "analysis/sweep_shard.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "analysis/scenarios.h"
#include "config/temp_dir.h"

namespace otaform::analysis {
namespace {

using config::testing::TempDir;
using ::testing::HasSubstr;

TEST(SweepShard, IsIOfNOrNamesTheVariableHoldingI) {
  SweepShard s;
  EXPECT_EQ(parse_shard("2/5", s), "");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  EXPECT_TRUE(s.has(7));
  EXPECT_FALSE(s.has(8));
  ::setenv("OTAFORM_TEST_SHARD_INDEX", "3", 1);
  EXPECT_EQ(parse_shard("OTAFORM_TEST_SHARD_INDEX/4", s), "");
  EXPECT_EQ(s.index, 3);
  EXPECT_THAT(parse_shard("4/4", s), HasSubstr("I = '4'"));
  EXPECT_THAT(parse_shard("1/0", s), HasSubstr("expected I/N"));
  EXPECT_THAT(parse_shard("1", s), HasSubstr("expected I/N"));
  EXPECT_THAT(parse_shard("-1/3", s), HasSubstr("expected I/N"));
  ::unsetenv("OTAFORM_TEST_SHARD_UNSET");
  EXPECT_THAT(parse_shard("OTAFORM_TEST_SHARD_UNSET/3", s),
              HasSubstr("$OTAFORM_TEST_SHARD_UNSET is not set"));
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

class SweepShards : public ::testing::Test {
 protected:
  SweepShards() {
    tmp_.write_json("scenario.json", testing::straight_line_scenario());
    file_ = tmp_.write_json("sweep.json",
                            {{"name", "tiny"},
                             {"scenario", "scenario.json"},
                             {"run", "straight"},
                             {"axes",
                              {{{"path", "timing/T"}, {"values", {0.2, 0.5}}},
                               {{"path", "agents/dynamics/k"}, {"values", {1.0, 2.0, 5.0}}}}},
                             {"seeds", {1, 2}}});
    spec_ = load_sweep(file_);
  }
  /// Runs shard `index` of `count` into DIR/shard-<index>.
  std::filesystem::path shard(int index, int count) {
    const auto dir = tmp_.path() / ("shard-" + std::to_string(index));
    const SweepShard s{index, count};
    write_sweep_csv(dir, spec_, run_sweep(spec_, dir, 1, false, {}, s));
    write_shard_record(dir, spec_, s);
    return dir;
  }
  TempDir tmp_;
  std::filesystem::path file_;
  SweepSpec spec_;
};

TEST_F(SweepShards, MergedTheyWriteTheWholeSweepsCsvAndHeatmapByteForByte) {
  const auto whole = tmp_.path() / "whole";
  const SweepResult all = run_sweep(spec_, whole, 2, false);
  write_sweep_csv(whole, spec_, all);
  ASSERT_EQ(plot_heatmap(whole, spec_, all), "");
  const MergedSweep merged = merge_sweep_shards({shard(2, 3), shard(0, 3), shard(1, 3)});
  const auto out = tmp_.path() / "merged";
  write_sweep_csv(out, merged.spec, merged.result);
  ASSERT_EQ(plot_heatmap(out, merged.spec, merged.result), "");
  EXPECT_EQ(slurp(out / "sweep.csv"), slurp(whole / "sweep.csv"));
  EXPECT_EQ(slurp(out / "heatmap.dat"), slurp(whole / "heatmap.dat"));
  EXPECT_EQ(slurp(out / "heatmap.png"), slurp(whole / "heatmap.png"));
  EXPECT_EQ(merged.result.rows.size(), 12u);
}

TEST_F(SweepShards, AMergeOfAnythingButTheNShardsOfOneSweepIsRefused) {
  const auto a = shard(0, 2);
  const auto b = shard(1, 2);
  const auto error_of = [](const std::vector<std::filesystem::path>& dirs) {
    try {
      merge_sweep_shards(dirs);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  };
  EXPECT_EQ(error_of({a, b}), "<no error>");
  EXPECT_THAT(error_of({a}), HasSubstr("shard 1/2 of sweep"));
  EXPECT_THAT(error_of({a}), HasSubstr("is missing (merged: 1 of 2)"));
  EXPECT_THAT(error_of({a, a}), HasSubstr("shard 0/2 again"));
  EXPECT_THAT(error_of({tmp_.path()}), HasSubstr("shard.json"));
  // A shard of another sweep (the scenario changed under it).
  nlohmann::json scenario = testing::straight_line_scenario();
  scenario["base"]["agents"]["count"] = 4;
  tmp_.write_json("scenario.json", scenario);
  spec_ = load_sweep(file_);
  const auto other = tmp_.path() / "other";
  write_sweep_csv(other, spec_, run_sweep(spec_, other, 1, false, {}, {1, 2}));
  write_shard_record(other, spec_, {1, 2});
  EXPECT_THAT(error_of({a, other}), HasSubstr("expected a shard of 2 parts of sweep"));
  // A shard whose run broke off: a point without its row.
  const std::string rows = slurp(b / "sweep.csv");
  const std::string without_last = rows.substr(0, rows.rfind('\n', rows.size() - 2) + 1);
  std::ofstream(b / "sweep.csv", std::ios::trunc) << without_last;
  EXPECT_THAT(error_of({a, b}), HasSubstr("11 of the sweep's 12 points have rows"));
}

}  // namespace
}  // namespace otaform::analysis
