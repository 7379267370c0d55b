/// Every ready scenario under scenarios/ (every file with a "base" run; sweep files are not
/// scenarios) runs as a distributed deployment with `otaform run` (real processes over Fast DDS)
/// and reproduces `otaform sim` bit for bit: agents.csv byte-identical, rounds.csv identical but
/// for the wall-clock latency column, the same outcome per run. One case per file, each on its
/// own DDS domain in 100..119.

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)
using nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;
const fs::path kScenarios = OTAFORM_SCENARIOS_DIR;
constexpr int kFirstDomain = 100;
constexpr int kLastDomain = 119;

std::vector<std::string> ready_scenarios() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kScenarios)) {
    if (entry.path().extension() != ".json") continue;
    const json doc = json::parse(read_text(entry.path()), nullptr, false);
    if (doc.is_object() && doc.contains("base")) names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

class ReadyScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(ReadyScenario, RunsDistributedAndMatchesTheSimulator) {
  const std::string name = GetParam();
  const auto all = ready_scenarios();
  const int domain =
      kFirstDomain + static_cast<int>(std::find(all.begin(), all.end(), name) - all.begin());
  ASSERT_LE(domain, kLastDomain) << "more ready scenarios than domains reserved for them";
  const fs::path file = kScenarios / (name + ".json");
  TempDir dir("ready_" + name);
  const fs::path sim = dir.path() / "sim";
  const fs::path run = dir.path() / "run";
  ASSERT_EQ(run_to_completion(
                {kBin + "/otaform", "sim", file.string(), "--out", sim.string(), "--no-plots"},
                dir.path() / "sim.log", milliseconds(60000)),
            0)
      << read_text(dir.path() / "sim.log");
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "run", file.string(), "--out", run.string(),
                               "--no-plots", "--domain", std::to_string(domain),
                               "--discovery-timeout", "20", "--round-timeout", "10"},
                              dir.path() / "run.log", milliseconds(90000)),
            0)
      << read_text(dir.path() / "run.log");
  const json sim_summary = json::parse(read_text(sim / "summary.json"));
  const json run_summary = json::parse(read_text(run / "summary.json"));
  ASSERT_EQ(sim_summary["runs"].size(), run_summary["runs"].size());
  ASSERT_FALSE(sim_summary["runs"].empty());
  for (std::size_t r = 0; r < sim_summary["runs"].size(); ++r) {
    const std::string slug = sim_summary["runs"][r]["slug"];
    SCOPED_TRACE(slug);
    EXPECT_EQ(run_summary["runs"][r]["outcome"], sim_summary["runs"][r]["outcome"]);
    const std::string agents = read_text(sim / slug / "agents.csv");
    ASSERT_FALSE(agents.empty());
    EXPECT_TRUE(agents == read_text(run / slug / "agents.csv")) << "agents.csv differs";
    EXPECT_EQ(read_rounds_without_latency(sim / slug / "rounds.csv"),
              read_rounds_without_latency(run / slug / "rounds.csv"));
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, ReadyScenario, ::testing::ValuesIn(ready_scenarios()),
                         [](const auto& p) {
                           std::string id = p.param;
                           std::replace(id.begin(), id.end(), '-', '_');
                           return id;
                         });

}  // namespace
