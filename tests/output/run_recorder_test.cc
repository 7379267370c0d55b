#include "output/run_recorder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "output/csv_table.h"
#include "output/summary_writer.h"

namespace otaform::output {
namespace {

namespace fs = std::filesystem;

class RunRecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("otaform_output_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    run_.label = "a run";
    run_.slug = "r1";
    run_.agents.resize(2);
  }
  void TearDown() override { fs::remove_all(dir_); }

  InstantRecord instant(int k, double spread, bool round) {
    InstantRecord in;
    in.k = k;
    in.t = 0.1 * k;
    in.agents = {{core::Vec2(-spread, 0), 0.0, core::Vec2::Zero(), core::Vec2::Zero()},
                 {core::Vec2(spread, 0), 0.0, core::Vec2::Zero(), core::Vec2::Zero()}};
    if (round) {
      in.weights = core::sparse_of(core::Matrix::Constant(2, 2, 0.5));
      in.active_links = 2;
    }
    return in;
  }

  /// Cell (row, column name) of r1/rounds.csv, read once it is whole.
  double rounds_cell(std::size_t row, const char* name) {
    if (rounds_.rows().empty()) {
      EXPECT_EQ(rounds_.read(dir_ / "r1" / "rounds.csv"), "");
    }
    return rounds_.rows().at(row).at(static_cast<std::size_t>(rounds_.column(name)));
  }

  fs::path dir_;
  core::RunSpec run_;
  CsvTable rounds_;
};

TEST_F(RunRecorderTest, RowsAreOnDiskBeforeTheRunEnds) {
  RunRecorder rec(dir_, run_);
  rec.record(instant(0, 1.0, true));
  CsvTable rounds;
  ASSERT_EQ(rounds.read(dir_ / "r1" / "rounds.csv"), "");
  ASSERT_EQ(rounds.rows().size(), 1u);
  EXPECT_DOUBLE_EQ(rounds.rows()[0][rounds.column("mse")], 1.0);  // (1 + 1) / 2
  EXPECT_DOUBLE_EQ(rounds.rows()[0][rounds.column("disagreement")], 2.0);
  EXPECT_DOUBLE_EQ(rounds.rows()[0][rounds.column("tau1")], 0.0);
  EXPECT_EQ(rounds.rows()[0][rounds.column("node_to_node_transmissions")], 4.0);
}

TEST_F(RunRecorderTest, SummaryCountsRoundsNotTheFinalInstant) {
  RunRecorder rec(dir_, run_);
  rec.record(instant(0, 1.0, true));
  rec.record(instant(1, 0.5, true));
  rec.record(instant(2, 1e-3, false));
  const auto s = rec.summary({{"extra_field", 7}});
  EXPECT_EQ(s["rounds"], 2);
  EXPECT_EQ(s["transmissions"]["ota"], 6);
  EXPECT_EQ(s["transmissions"]["node_to_node"], 8);
  EXPECT_EQ(s["outcome"], "converging");
  EXPECT_EQ(s["extra_field"], 7);
  EXPECT_DOUBLE_EQ(s["mse_final"].get<double>(), 1e-6);
}

TEST_F(RunRecorderTest, LatencyPercentilesOnlyWhenMeasured) {
  RunRecorder rec(dir_, run_);
  auto in = instant(0, 1.0, true);
  EXPECT_FALSE(rec.summary().contains("round_latency_ms"));
  for (int k = 0; k < 101; ++k) {
    in.k = k;
    in.latency_ms = k;
    rec.record(in);
  }
  const auto s = rec.summary();
  EXPECT_DOUBLE_EQ(s["round_latency_ms"]["p50"].get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(s["round_latency_ms"]["p99"].get<double>(), 99.0);
}

TEST_F(RunRecorderTest, SlotOutcomesGoIntoRoundsCsvAndThePerAgentSummary) {
  {
    RunRecorder rec(dir_, run_);
    EXPECT_FALSE(rec.summary().contains("agents"));  // nothing missed: no per-agent list
    auto in = instant(0, 1.0, true);
    in.transmitters = 2;
    rec.record(in);
    in = instant(1, 1.0, true);
    in.transmitters = 1;
    in.late = 1;
    in.held = 2;
    in.agents[1].late = true;
    in.agents[0].held = in.agents[1].held = true;
    rec.record(in);
    rec.record(instant(2, 1.0, false));
    const auto s = rec.summary();
    EXPECT_EQ(s["late_broadcasts"], 1);
    EXPECT_EQ(s["held_references"], 2);
    EXPECT_DOUBLE_EQ(s["deadline_miss_rate"].get<double>(), 1.0 / 4.0);  // 1 of 2 x 2 slots
    ASSERT_EQ(s["agents"].size(), 2u);
    EXPECT_EQ(s["agents"][0]["slots_missed"], 0);
    EXPECT_EQ(s["agents"][0]["references_held"], 1);
    EXPECT_EQ(s["agents"][1]["slots_missed"], 1);
    EXPECT_EQ(s["agents"][1]["references_held"], 1);
    rec.close();
  }
  const auto cell = [&](std::size_t row, const char* name) { return rounds_cell(row, name); };
  ASSERT_EQ(rounds_cell(0, "k"), 0);
  ASSERT_EQ(rounds_.rows().size(), 3u);
  EXPECT_EQ(cell(0, "transmitters"), 2);
  EXPECT_EQ(cell(1, "transmitters"), 1);
  EXPECT_EQ(cell(0, "late"), 0);
  EXPECT_EQ(cell(1, "late"), 1);
  EXPECT_EQ(cell(1, "held"), 2);
  EXPECT_TRUE(std::isnan(cell(2, "held")));  // the final instant has no round
}

TEST_F(RunRecorderTest, TheRadiosCountsGoIntoRoundsCsvAndThePerAgentSummary) {
  run_.channel.radio = core::RadioSpec();
  run_.channel.duplex.groups = 2;
  {
    RunRecorder rec(dir_, run_);
    auto in = instant(0, 1.0, true);
    in.clipped = 3;
    in.agents[0].clipped = 1;
    in.agents[1].clipped = 2;
    in.unnormalized = 1;
    in.agents[1].unnormalized = true;
    rec.record(in);
    rec.record(instant(1, 0.5, true));
    rec.record(instant(2, 1e-3, false));
    const auto s = rec.summary();
    EXPECT_EQ(s["clipped_transmissions"], 3);
    EXPECT_EQ(s["unnormalized_receptions"], 1);
    EXPECT_EQ(s["duplex_groups"], 2);
    EXPECT_EQ(s["transmissions"]["ota"], 2 * 3 * 2) << "3 G slots a round";
    ASSERT_EQ(s["agents"].size(), 2u) << "a radio lists the agents";
    EXPECT_EQ(s["agents"][0]["clipped"], 1);
    EXPECT_EQ(s["agents"][1]["clipped"], 2);
    EXPECT_EQ(s["agents"][1]["unnormalized"], 1);
    EXPECT_EQ(s["agents"][0]["unnormalized"], 0);
    rec.close();
  }
  const auto cell = [&](std::size_t row, const char* name) { return rounds_cell(row, name); };
  EXPECT_EQ(cell(0, "clipped"), 3);
  EXPECT_EQ(cell(0, "unnormalized"), 1);
  EXPECT_EQ(cell(1, "clipped"), 0);
  EXPECT_EQ(cell(0, "ota_transmissions"), 6);
  EXPECT_TRUE(std::isnan(cell(2, "clipped")));  // the final instant has no round
  // What a killed writer leaves reads back to the same counts.
  const RecoveredRun recovered = recover_run(dir_, run_);
  EXPECT_EQ(recovered.summary["clipped_transmissions"], 3);
  EXPECT_EQ(recovered.summary["unnormalized_receptions"], 1);
}

TEST_F(RunRecorderTest, WithoutARadioTheSummaryIsAsBefore) {
  RunRecorder rec(dir_, run_);
  rec.record(instant(0, 1.0, true));
  const auto s = rec.summary();
  EXPECT_FALSE(s.contains("clipped_transmissions"));
  EXPECT_FALSE(s.contains("duplex_groups"));
  EXPECT_FALSE(s.contains("agents"));
  EXPECT_EQ(s["unnormalized_receptions"], 0);
}

TEST_F(RunRecorderTest, UnwritableDirectoryNamesThePath) {
  std::ofstream(dir_.string() + "_file") << "x";
  try {
    RunRecorder rec(dir_.string() + "_file", run_);
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("_file"), std::string::npos) << e.what();
  }
  fs::remove(dir_.string() + "_file");
}

TEST_F(RunRecorderTest, SummaryWriterRewritesAfterEveryRun) {
  SummaryWriter w(dir_, {{"scenario", "s"}});
  w.add_run({{"slug", "a"}});
  std::ifstream f(dir_ / "summary.json");
  const auto doc = nlohmann::json::parse(f);
  EXPECT_EQ(doc["scenario"], "s");
  ASSERT_EQ(doc["runs"].size(), 1u);
  EXPECT_EQ(doc["runs"][0]["slug"], "a");
}

TEST(CsvTableTest, MalformedRowNamesFileAndLine) {
  const fs::path p = fs::temp_directory_path() / ("otaform_csv_" + std::to_string(::getpid()));
  std::ofstream(p) << "a,b\n1,2\n3\n";
  CsvTable t;
  const std::string err = t.read(p);
  EXPECT_NE(err.find(":3:"), std::string::npos) << err;
  fs::remove(p);
}

}  // namespace
}  // namespace otaform::output
