/// System tests of the channel models in the distributed runtime: `otaform run` (real processes
/// over Fast DDS) reproduces `otaform sim` bit for bit under every channel family, including
/// transmitter dropout, Gilbert-Elliott outages, geometric topologies and path loss from the
/// agents' reported positions, switching topologies, timeline events and slot impairments; and
/// the node-to-node baseline matches over-the-air under TDMA without noise, dropout and agents
/// leaving the channel included; the radio (power modulation with clipping, noise against the
/// budget, half duplex, a trace with groups and noise) under the lockstep clock and replayed
/// from a deadline run's DIR/scenario.json. Domains 120..129. Scenarios:
/// tests/system/runtime_channel_scenarios.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kScenarios = RUNTIME_CHANNEL_SCENARIO_DIR;

int run(std::vector<std::string> args, const fs::path& log, milliseconds timeout) {
  return run_to_completion(std::move(args), log, timeout);
}

int otaform_sim(const std::string& file, const fs::path& out) {
  return run(
      {kBin + "/otaform", "sim", kScenarios + "/" + file, "--out", out.string(), "--no-plots"},
      out.string() + ".log", milliseconds(20000));
}

int otaform_run(const std::string& file, const fs::path& out, int domain) {
  return run({kBin + "/otaform", "run", kScenarios + "/" + file, "--out", out.string(), "--domain",
              std::to_string(domain), "--transport", "shm", "--no-plots", "--discovery-timeout",
              "10", "--round-timeout", "5"},
             out.string() + ".log", milliseconds(45000));
}

const std::vector<std::string> kModelSlugs = {"rayleigh_outages", "rician",   "dropout",
                                              "geometric",        "timeline", "drift_noise"};
const std::vector<std::string> kN2nSlugs = {"dropout", "geometric", "timeline"};

TEST(RuntimeChannel, RunMatchesSimUnderEveryChannelFamily) {
  constexpr int kDomain = 120;
  TempDir dir("models");
  const fs::path sim = dir.path() / "sim";
  const fs::path dist = dir.path() / "run";
  ASSERT_EQ(otaform_sim("runtime_channel_models.json", sim), 0) << read_text(sim.string() + ".log");
  ASSERT_EQ(otaform_run("runtime_channel_models.json", dist, kDomain), 0)
      << read_text(dist.string() + ".log");
  for (const auto& slug : kModelSlugs) {
    SCOPED_TRACE(slug);
    const std::string sim_agents = read_text(sim / slug / "agents.csv");
    ASSERT_GT(text_lines(sim_agents).size(), 10u);
    EXPECT_TRUE(sim_agents == read_text(dist / slug / "agents.csv"))
        << "agents.csv differs between sim and run";
    const auto sim_rounds = read_rounds_without_latency(sim / slug / "rounds.csv");
    const auto run_rounds = read_rounds_without_latency(dist / slug / "rounds.csv");
    ASSERT_EQ(sim_rounds.size(), run_rounds.size());
    for (std::size_t r = 0; r < sim_rounds.size(); ++r) {
      EXPECT_EQ(sim_rounds[r], run_rounds[r]) << "rounds.csv row " << r;
    }
  }
  // The distributed metrics show the aggregates leaving the convex hull exactly where TDMA is
  // broken (slot drift, noise), and never elsewhere (fading, outages, dropout, timelines).
  const auto summary = nlohmann::json::parse(read_text(dist / "summary.json"));
  for (const auto& run : summary["runs"]) {
    SCOPED_TRACE(run["slug"].get<std::string>());
    const double excess = run["hull_excess_max"].get<double>();
    if (run["slug"] == "drift_noise") {
      EXPECT_GT(excess, 1e-3);
    } else {
      EXPECT_LE(excess, 1e-12);
    }
  }
}

TEST(RuntimeChannel, NodeToNodeMatchesOtaWithDropoutAndAgentsLeaving) {
  constexpr int kOtaDomain = 121;
  constexpr int kN2nDomain = 122;
  TempDir dir("n2n");
  const fs::path ota = dir.path() / "ota";
  const fs::path n2n = dir.path() / "n2n";
  ASSERT_EQ(otaform_run("runtime_channel_ota.json", ota, kOtaDomain), 0)
      << read_text(ota.string() + ".log");
  ASSERT_EQ(otaform_run("runtime_channel_n2n.json", n2n, kN2nDomain), 0)
      << read_text(n2n.string() + ".log");
  for (const auto& slug : kN2nSlugs) {
    SCOPED_TRACE(slug);
    const std::string a = read_text(ota / slug / "agents.csv");
    ASSERT_GT(text_lines(a).size(), 10u);
    EXPECT_TRUE(a == read_text(n2n / slug / "agents.csv"))
        << "agents.csv differs between OTA and node-to-node";
  }
}

const std::vector<std::string> kRadioSlugs = {"clip_noise_g2", "rotating_g3", "timeline", "trace"};

TEST(RuntimeChannel, RunMatchesSimWithTheRadioUnderEveryOption) {
  constexpr int kDomain = 123;
  TempDir dir("radio");
  const fs::path sim = dir.path() / "sim";
  const fs::path dist = dir.path() / "run";
  ASSERT_EQ(otaform_sim("runtime_channel_radio.json", sim), 0) << read_text(sim.string() + ".log");
  ASSERT_EQ(otaform_run("runtime_channel_radio.json", dist, kDomain), 0)
      << read_text(dist.string() + ".log");
  expect_same_run(sim, dist, kRadioSlugs);
  for (const auto& slug : kRadioSlugs) {
    EXPECT_EQ(read_text(sim / slug / "weights.csv"), read_text(dist / slug / "weights.csv"))
        << slug;
  }
  // The radio's counts crossed the wire (ChannelReport.clipped, .unnormalized) as the simulator
  // counted them, per agent too; the example clips and loses normalizations.
  const nlohmann::json a = read_json(sim / "summary.json");
  const nlohmann::json b = read_json(dist / "summary.json");
  ASSERT_EQ(a["runs"].size(), kRadioSlugs.size());
  long long clipped = 0, unnormalized = 0;
  for (std::size_t r = 0; r < a["runs"].size(); ++r) {
    SCOPED_TRACE(a["runs"][r]["slug"].get<std::string>());
    for (const char* key : {"clipped_transmissions", "unnormalized_receptions", "transmissions",
                            "duplex_groups", "agents"}) {
      EXPECT_EQ(a["runs"][r].value(key, nlohmann::json()),
                b["runs"][r].value(key, nlohmann::json()))
          << key;
    }
    clipped += a["runs"][r].value("clipped_transmissions", 0LL);
    unnormalized += a["runs"][r].value("unnormalized_receptions", 0LL);
  }
  EXPECT_GT(clipped, 0);
  EXPECT_GT(unnormalized, 0);
  // Half duplex: 3 G slots a round.
  EXPECT_EQ(a["runs"][0]["transmissions"]["ota"], 30 * 3 * 2);
  EXPECT_EQ(a["runs"][1]["transmissions"]["ota"], 30 * 3 * 3);
}

TEST(RuntimeChannel, ADeadlineRunWithTheRadioReplaysFromItsScenarioJson) {
  constexpr int kDomain = 124;
  TempDir dir("radio_deadline");
  const fs::path dist = dir.path() / "run";
  const fs::path replay = dir.path() / "replay";
  ASSERT_EQ(
      run({kBin + "/otaform", "run", kScenarios + "/runtime_channel_radio.json", "--out",
           dist.string(), "--domain", std::to_string(kDomain), "--transport", "shm", "--no-plots",
           "--clock", "deadline", "--real-time-factor", "50", "--discovery-timeout", "20"},
          dist.string() + ".log", milliseconds(60000)),
      0)
      << read_text(dist.string() + ".log");
  // DIR/scenario.json carries every radio option of every run.
  const nlohmann::json scenario = read_json(dist / "scenario.json");
  EXPECT_EQ(scenario["base"]["channel"]["radio"]["power"], 2.5) << scenario.dump();
  EXPECT_EQ(scenario["base"]["channel"]["duplex"]["groups"], 2);
  const std::string text = scenario.dump();
  for (const char* field :
       {"\"rotating\"", "\"min_power\":0.2", "\"self_weight\":0.5", "radio_trace.json"}) {
    EXPECT_NE(text.find(field), std::string::npos) << field;
  }
  ASSERT_EQ(run({kBin + "/otaform", "sim", (dist / "scenario.json").string(), "--out",
                 replay.string(), "--no-plots"},
                replay.string() + ".log", milliseconds(30000)),
            0)
      << read_text(replay.string() + ".log");
  // At 50 times real time (2 ms periods) a loaded machine misses some slots (not asserted: an
  // idle one may miss none); the replay holds what was missed.
  expect_same_run(dist, replay, kRadioSlugs);
}

}  // namespace
