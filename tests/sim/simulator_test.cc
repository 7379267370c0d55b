#include "sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/scenario.h"
#include "output/csv_table.h"
#include "output/run_recorder.h"

namespace otaform::sim {
namespace {

namespace fs = std::filesystem;

core::RunSpec small_run(std::uint64_t seed, core::Protocol protocol = core::Protocol::kOverTheAir) {
  core::RunSpec run;
  run.label = "test";
  run.slug = "test";
  run.seed = seed;
  run.timing = {0.1, 0.1, 3.0};
  run.channel.protocol = protocol;
  run.channel.topology = {core::TopologyKind::kErdosRenyi, 0.3};
  for (int i = 0; i < 5; ++i) {
    core::AgentSpec a;
    a.id = i;
    const double phi = 2.0 * M_PI * i / 5.0;
    a.displacement = core::Vec2(3.0 * std::cos(phi), 3.0 * std::sin(phi));
    a.position = core::Vec2(0.7 * i - 1.0, 1.3 - 0.4 * i * i);
    a.heading = 0.5 * i;
    a.dynamics = core::UnicycleParams{2.0 + 0.3 * i, 0.0, 0.9};
    run.agents.push_back(a);
  }
  return run;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

class SimulatorTest : public ::testing::Test {
 protected:
  fs::path dir(const std::string& name) {
    const fs::path d =
        fs::temp_directory_path() / ("otaform_sim_test_" + std::to_string(::getpid())) / name;
    fs::remove_all(d);
    return d;
  }
  fs::path simulate(const core::RunSpec& run, const std::string& name) {
    const fs::path d = dir(name);
    output::RunRecorder rec(d, run);
    simulate_run(run, rec);
    return d / run.slug;
  }
  void TearDown() override {
    fs::remove_all(fs::temp_directory_path() / ("otaform_sim_test_" + std::to_string(::getpid())));
  }
};

TEST_F(SimulatorTest, SameSeedGivesByteIdenticalRun) {
  const auto a = simulate(small_run(11), "a");
  const auto b = simulate(small_run(11), "b");
  EXPECT_EQ(slurp(a / "agents.csv"), slurp(b / "agents.csv"));
  EXPECT_EQ(slurp(a / "rounds.csv"), slurp(b / "rounds.csv"));
}

TEST_F(SimulatorTest, DifferentSeedGivesDifferentChannelAndTrajectories) {
  const auto a = simulate(small_run(11), "a");
  const auto b = simulate(small_run(12), "b");
  EXPECT_NE(slurp(a / "agents.csv"), slurp(b / "agents.csv"));
  EXPECT_NE(slurp(a / "rounds.csv"), slurp(b / "rounds.csv"));
}

TEST_F(SimulatorTest, NodeToNodeProtocolGivesIdenticalTrajectories) {
  const auto ota = simulate(small_run(5), "ota");
  const auto n2n = simulate(small_run(5, core::Protocol::kNodeToNode), "n2n");
  EXPECT_EQ(slurp(ota / "agents.csv"), slurp(n2n / "agents.csv"));
}

TEST_F(SimulatorTest, WritesOneRowPerInstantAndCountsThreeSlotsPerRound) {
  const core::RunSpec run = small_run(3);
  const auto d = simulate(run, "rows");
  output::CsvTable rounds, agents;
  ASSERT_EQ(rounds.read(d / "rounds.csv"), "");
  ASSERT_EQ(agents.read(d / "agents.csv"), "");
  ASSERT_EQ(rounds.rows().size(), 31u);  // instants t_0..t_30
  EXPECT_EQ(agents.rows().size(), 31u * 5u);
  const int ota = rounds.column("ota_cumulative");
  const int n2n = rounds.column("node_to_node_cumulative");
  const int links = rounds.column("active_links");
  EXPECT_EQ(rounds.rows().back()[ota], 90.0);
  double link_sum = 0;
  for (const auto& row : rounds.rows()) link_sum += row[links];
  EXPECT_EQ(rounds.rows().back()[n2n], 2.0 * link_sum);
  EXPECT_GT(link_sum, 0.0);
}

TEST_F(SimulatorTest, ReferencesAreConvexCombinationsShiftedByDisplacement) {
  const core::RunSpec run = small_run(8);
  const auto d = simulate(run, "hull");
  output::CsvTable agents;
  ASSERT_EQ(agents.read(d / "agents.csv"), "");
  const int k = agents.column("k"), id = agents.column("agent"), rx = agents.column("ref_x"),
            sx = agents.column("shifted_x");
  // At each instant, r_i - d_i lies within the range of the broadcast shifted positions (x).
  for (std::size_t row = 0; row + 5 <= agents.rows().size(); row += 5) {
    double lo = 1e300, hi = -1e300;
    for (int i = 0; i < 5; ++i) {
      lo = std::min(lo, agents.rows()[row + i][sx]);
      hi = std::max(hi, agents.rows()[row + i][sx]);
    }
    if (agents.rows()[row][k] == 30) break;  // final instant: no jump
    for (int i = 0; i < 5; ++i) {
      const auto& r = agents.rows()[row + i];
      const double zeta_x = r[rx] - run.agents[static_cast<int>(r[id])].displacement.x();
      EXPECT_GE(zeta_x, lo - 1e-12);
      EXPECT_LE(zeta_x, hi + 1e-12);
    }
  }
}

TEST_F(SimulatorTest, SummaryReportsConvergingForAWellMixedSwarm) {
  core::RunSpec run = small_run(4);
  run.timing.horizon = 20.0;
  const fs::path d = dir("summary");
  output::RunRecorder rec(d, run);
  simulate_run(run, rec);
  const auto s = rec.summary();
  EXPECT_EQ(s["outcome"], "converging");
  EXPECT_EQ(s["rounds"], 200);
  EXPECT_EQ(s["transmissions"]["ota"], 600);
  EXPECT_LT(s["mse_final"].get<double>(), s["mse_initial"].get<double>());
}

}  // namespace
}  // namespace otaform::sim
