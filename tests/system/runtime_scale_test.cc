/// Scale tests (ctest label `long`, not in the CI suite: `OTAFORM_TEST_ARGS="-L long"
/// tools/test.sh`): deployments of n = 25 and 50 agent processes over shared memory and of 100
/// over UDP on loopback reproduce `otaform sim` bit for bit and converge. (At n = 100 on 2 cores
/// Fast DDS 2.9's shared-memory transport aborted an agent with "Interprocess mutex timeout when
/// locking" during the minutes of discovery; UDP has no such lock.) One case per n, on domains
/// 90..99, run serially (a 100-process deployment needs the whole machine).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "bench/scale_scenario.h"
#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)
using nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;

struct ScaleCase {
  int n;
  const char* transport;
};

class Scale : public ::testing::TestWithParam<ScaleCase> {};

TEST_P(Scale, ADeploymentOfNAgentProcessesMatchesTheSimulator) {
  const int n = GetParam().n;
  TempDir dir("scale_" + std::to_string(n));
  const fs::path file = dir.path() / "scale.json";
  std::ofstream(file) << otaform::bench::scale_scenario(n, 20).dump(2);
  const fs::path sim = dir.path() / "sim";
  const fs::path run = dir.path() / "run";
  ASSERT_EQ(run_to_completion(
                {kBin + "/otaform", "sim", file.string(), "--out", sim.string(), "--no-plots"},
                dir.path() / "sim.log", milliseconds(60000)),
            0)
      << read_text(dir.path() / "sim.log");
  const int domain = n == 25 ? 90 : n == 50 ? 91 : 92;
  ASSERT_EQ(run_to_completion(
                {kBin + "/otaform", "run", file.string(), "--out", run.string(), "--no-plots",
                 "--domain", std::to_string(domain), "--transport", GetParam().transport,
                 "--discovery-timeout", "480", "--round-timeout", "60"},
                dir.path() / "run.log", milliseconds(900000)),
            0)
      << read_text(dir.path() / "run.log");
  const std::string agents = read_text(sim / "default" / "agents.csv");
  EXPECT_TRUE(agents == read_text(run / "default" / "agents.csv")) << "agents.csv differs";
  const json summary = json::parse(read_text(run / "summary.json"));
  EXPECT_EQ(summary["runs"][0]["n_agents"], n);
  EXPECT_EQ(summary["runs"][0]["rounds"], 20);
  EXPECT_LT(summary["runs"][0]["mse_final"].get<double>(),
            summary["runs"][0]["mse_initial"].get<double>());
  std::printf("n = %d: round latency %s ms\n", n,
              summary["runs"][0]["round_latency_ms"].dump().c_str());
}

INSTANTIATE_TEST_SUITE_P(Agents, Scale,
                         ::testing::Values(ScaleCase{25, "shm"}, ScaleCase{50, "shm"},
                                           ScaleCase{100, "udp_loopback"}),
                         [](const auto& p) { return "n" + std::to_string(p.param.n); });

}  // namespace
