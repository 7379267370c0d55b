#include "sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/convex_hull.h"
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
  run.channel.topology.kind = core::TopologyKind::kErdosRenyi;
  run.channel.topology.edge_probability = 0.3;
  for (int i = 0; i < 5; ++i) {
    core::AgentSpec a;
    a.id = i;
    const double phi = 2.0 * M_PI * i / 5.0;
    a.displacement = core::Vec2(3.0 * std::cos(phi), 3.0 * std::sin(phi));
    a.position = core::Vec2(0.7 * i - 1.0, 1.3 - 0.4 * i * i);
    a.heading = 0.5 * i;
    a.dynamics = core::UnicycleParams{{2.0 + 0.3 * i, 0.0, 0.9}};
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

TEST_F(SimulatorTest, HullExcessIsZeroUnderTdmaAndPositiveWithSlotDriftOrNoise) {
  const core::RunSpec tdma = small_run(8);
  core::RunSpec drift = tdma, noise = tdma;
  drift.channel.impairments.slot_drift = 0.2;
  noise.channel.impairments.noise = true;
  noise.channel.impairments.snr_db = 20;
  auto worst = [&](const core::RunSpec& run, const std::string& name) {
    const fs::path d = dir(name);
    output::RunRecorder rec(d, run);
    simulate_run(run, rec);
    output::CsvTable rounds;
    EXPECT_EQ(rounds.read(d / run.slug / "rounds.csv"), "");
    const int col = rounds.column("hull_excess");
    double column_max = 0.0;
    for (std::size_t r = 0; r + 1 < rounds.rows().size(); ++r) {
      column_max = std::max(column_max, rounds.rows()[r][col]);
    }
    EXPECT_TRUE(std::isnan(rounds.rows().back()[col]));  // the final instant has no round
    EXPECT_EQ(rec.summary()["hull_excess_max"].get<double>(), column_max);
    return column_max;
  };
  EXPECT_LE(worst(tdma, "tdma"), 1e-12);
  EXPECT_GT(worst(drift, "drift"), 1e-3);
  EXPECT_GT(worst(noise, "noise"), 1e-3);
}

TEST_F(SimulatorTest, HullExcessColumnIsTheDistanceOfEachReferenceFromItsNeighboursHull) {
  // Recomputed from the other files: zeta_i = r_i+ - d_i (agents.csv), the values heard are the
  // shifted positions of the j with h_ij > 0 (weights.csv). Slot drift only (the normalization
  // slot is untouched, so every receiver with a weight row jumps).
  core::RunSpec run = small_run(9);
  run.channel.impairments.slot_drift = 0.3;
  const auto d = simulate(run, "cross");
  output::CsvTable rounds, agents, weights;
  ASSERT_EQ(rounds.read(d / "rounds.csv"), "");
  ASSERT_EQ(agents.read(d / "agents.csv"), "");
  ASSERT_EQ(weights.read(d / "weights.csv"), "");
  const int n = 5;
  const int rx = agents.column("ref_x"), ry = agents.column("ref_y"),
            sx = agents.column("shifted_x"), sy = agents.column("shifted_y");
  std::vector<std::vector<std::vector<int>>> heard(rounds.rows().size(),
                                                   std::vector<std::vector<int>>(n));
  for (const auto& w : weights.rows()) {
    heard[static_cast<std::size_t>(w[0])][static_cast<std::size_t>(w[1])].push_back(
        static_cast<int>(w[2]));
  }
  double positive = 0;
  for (std::size_t k = 0; k + 1 < rounds.rows().size(); ++k) {
    double expected = 0.0;
    for (int i = 0; i < n; ++i) {
      if (heard[k][i].empty()) continue;
      const auto& row = agents.rows()[k * n + i];
      const core::Vec2 zeta = core::Vec2(row[rx], row[ry]) - run.agents[i].displacement;
      std::vector<core::Vec2> values;
      for (int j : heard[k][i]) {
        values.emplace_back(agents.rows()[k * n + j][sx], agents.rows()[k * n + j][sy]);
      }
      expected = std::max(expected, core::hull_distance(zeta, values));
    }
    EXPECT_NEAR(rounds.rows()[k][rounds.column("hull_excess")], expected, 1e-9) << "round " << k;
    positive += expected > 1e-6;
  }
  EXPECT_GT(positive, 10);  // drift of 0.3 throws many aggregates out of their hull
}

TEST_F(SimulatorTest, ChannelEventsColumnNamesTheRoundsOfTimelineEvents) {
  core::RunSpec run = small_run(4);
  core::ChannelEvent event;
  event.round = 12;
  event.leave = {1};
  run.channel.timeline = {event, event};
  event.round = 20;
  run.channel.timeline.push_back(event);
  const auto d = simulate(run, "events");
  output::CsvTable rounds;
  ASSERT_EQ(rounds.read(d / "rounds.csv"), "");
  for (const auto& row : rounds.rows()) {
    const int k = static_cast<int>(row[rounds.column("k")]);
    EXPECT_EQ(row[rounds.column("channel_events")], k == 12 ? 2 : k == 20 ? 1 : 0) << "k " << k;
  }
}

/// Agent `agent`'s row of instant k in agents.csv (rows are k-major, agents in id order).
output::CsvTable::Row agent_row(const output::CsvTable& agents, int k, int agent, int n = 5) {
  return agents.rows()[static_cast<std::size_t>(k * n + agent)];
}

/// A restore of agent 1: a unicycle state [x, y, th] and a reference, values whose last bits count.
core::StateRestore agent_1_restore() {
  core::StateRestore restore;
  restore.agent = 1;
  restore.state = core::State(3);
  restore.state << 0.1 + 0.2, -1.0 / 3.0, 2.5;
  restore.reference = core::Vec2(1e-300, 4.0 / 7.0);
  return restore;
}

/// Rows of instants before `k` are equal in both tables, and some row of instant k differs.
void expect_same_until(const output::CsvTable& a, const output::CsvTable& b, int k, int n = 5) {
  ASSERT_EQ(a.rows().size(), b.rows().size());
  const auto first = static_cast<std::size_t>(k * n);
  for (std::size_t r = 0; r < first; ++r) EXPECT_EQ(a.rows()[r], b.rows()[r]) << "row " << r;
  bool differs = false;
  for (std::size_t r = first; r < first + static_cast<std::size_t>(n); ++r) {
    differs = differs || a.rows()[r] != b.rows()[r];
  }
  EXPECT_TRUE(differs) << "instant " << k;
}

TEST_F(SimulatorTest, ARestoreSetsTheAgentsStateBeforeItsRoundsBroadcast) {
  const core::RunSpec plain = small_run(4);
  core::RunSpec restored = plain;
  core::ChannelEvent event;
  event.round = 5;
  event.restore = {agent_1_restore()};
  restored.channel.timeline = {event};
  output::CsvTable without, with;
  ASSERT_EQ(without.read(simulate(plain, "plain") / "agents.csv"), "");
  ASSERT_EQ(with.read(simulate(restored, "restored") / "agents.csv"), "");
  const int x = with.column("x"), y = with.column("y"), heading = with.column("heading"),
            sx = with.column("shifted_x");

  const auto& row = agent_row(with, 5, 1);
  EXPECT_EQ(row[x], 0.1 + 0.2);  // bit for bit: positions do not jump
  EXPECT_EQ(row[y], -1.0 / 3.0);
  EXPECT_EQ(row[heading], 2.5);
  EXPECT_EQ(row[sx], 0.1 + 0.2 - plain.agents[1].displacement.x());
  expect_same_until(without, with, 5);
}

TEST_F(SimulatorTest, ARestoredReferenceIsHeldWhenTheRoundsAggregateIsHeld) {
  core::RunSpec run = small_run(4);
  core::ChannelEvent event;
  event.round = 5;
  event.held = {1};
  event.restore = {agent_1_restore()};
  run.channel.timeline = {event};
  output::CsvTable agents;
  ASSERT_EQ(agents.read(simulate(run, "held") / "agents.csv"), "");

  const auto& row = agent_row(agents, 5, 1);
  EXPECT_EQ(row[agents.column("ref_x")], 1e-300);
  EXPECT_EQ(row[agents.column("ref_y")], 4.0 / 7.0);
}

TEST_F(SimulatorTest, AnAgentThatLeftRejoinsFromItsRestoredState) {
  core::RunSpec rejoined = small_run(4);
  core::ChannelEvent leave;
  leave.round = 3;
  leave.leave = {1};
  core::ChannelEvent join;
  join.round = 8;
  join.join = {1};
  rejoined.channel.timeline = {leave, join};
  const core::RunSpec plain_join = rejoined;
  rejoined.channel.timeline[1].restore = {agent_1_restore()};
  output::CsvTable without, with;
  ASSERT_EQ(without.read(simulate(plain_join, "join") / "agents.csv"), "");
  ASSERT_EQ(with.read(simulate(rejoined, "rejoin") / "agents.csv"), "");

  const auto& row = agent_row(with, 8, 1);
  EXPECT_EQ(row[with.column("x")], 0.1 + 0.2);
  EXPECT_EQ(row[with.column("y")], -1.0 / 3.0);
  expect_same_until(without, with, 8);
  // Its restored position is in round 8's sums: some other agent's reference moved with it.
  bool heard = false;
  for (int i : {0, 2, 3, 4}) {
    heard = heard || agent_row(with, 8, i)[with.column("ref_x")] !=
                         agent_row(without, 8, i)[without.column("ref_x")];
  }
  EXPECT_TRUE(heard);
}

TEST_F(SimulatorTest, ARestoreOfAnotherStateSizeIsRefusedBeforeTheFirstRound) {
  core::RunSpec run = small_run(4);
  core::ChannelEvent event;
  event.round = 5;
  event.restore = {agent_1_restore()};
  event.restore[0].state = core::State::Zero(2);
  run.channel.timeline = {event};
  const fs::path d = dir("wrong_size");
  output::RunRecorder rec(d, run);
  EXPECT_THROW(simulate_run(run, rec), std::invalid_argument);
  EXPECT_EQ(rec.last_instant(), -1);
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
