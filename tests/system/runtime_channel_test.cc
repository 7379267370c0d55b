/// System tests of the channel models in the distributed runtime: `otaform run` (real processes
/// over Fast DDS) reproduces `otaform sim` bit for bit under every channel family, including
/// transmitter dropout, Gilbert-Elliott outages, geometric topologies and path loss from the
/// agents' reported positions, switching topologies, timeline events and slot impairments; and
/// the node-to-node baseline matches over-the-air under TDMA without noise, dropout and agents
/// leaving the channel included. Domains 120..129. Scenarios:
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

}  // namespace
