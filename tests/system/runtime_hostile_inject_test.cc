/// Hostile channel commands against a running deployment (real processes over Fast DDS): each is
/// refused with its reason, the channel service stays up, and the run finishes exactly as the
/// simulator runs the scenario (nothing was accepted). Anyone on an unsecured domain can send
/// these; before the checked JSON reader, one of them ended the channel (exit 1, SIGSEGV) and the
/// run. Domain 186.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)
using nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kScenario = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_inject.json";

struct Hostile {
  std::string name;
  std::string body;    ///< the command, as bytes
  std::string reason;  ///< a part of the refusal
};

std::vector<Hostile> hostile_commands() {
  std::string long_control = R"({"leave": [1], "x": ")" + std::string(50000, 'a');
  long_control += "\x01\"}";
  return {
      {"number overflow", R"({"time": 1e999, "leave": [1]})",
       "time = 1e999, expected a number within"},
      {"deep nesting", std::string(32000, '[') + std::string(32000, ']'),
       "nesting deeper than 64 levels"},
      {"long string with a control character", long_control, "invalid JSON"},
      {"invalid UTF-8", "{\"leave\": [1], \"x\": \"\xff\xfe\"}", "ill-formed UTF-8"},
      {"duplicate field", R"({"leave": [1], "leave": [2]})", "duplicate field 'leave'"},
      {"not an event", R"([1, 2, 3])", "command"},
      {"too large", R"({"leave": [1], "x": ")" + std::string(70000, 'b') + "\"}",
       "expected at most 65536"},
  };
}

TEST(RuntimeHostileInject, EveryHostileCommandIsRefusedAndTheRunStillMatchesTheSimulator) {
  TempDir dir("hostile_inject");
  const fs::path out = dir.path() / "run";
  Child run({kBin + "/otaform", "run", kScenario, "--out", out.string(), "--domain", "186",
             "--no-plots", "--real-time-factor", "1", "--discovery-timeout", "20"},
            dir.path() / "run.log");
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 5, run)) << run.output();

  int k = 0;
  for (const Hostile& h : hostile_commands()) {
    SCOPED_TRACE(h.name);
    const fs::path file = dir.path() / ("command" + std::to_string(k) + ".json");
    std::ofstream(file, std::ios::binary) << h.body;
    const fs::path log = dir.path() / ("inject" + std::to_string(k++) + ".log");
    const int code = run_to_completion({kBin + "/otaform", "inject", "--deployment", out.string(),
                                        "--timeout", "10", "--json", "--file", file.string()},
                                       log, milliseconds(30000));
    const std::string output = read_text(log);
    // Refused by the channel service (1), with its reason; never "no answer" (the channel died).
    EXPECT_EQ(code, 1) << output;
    json answer;
    for (const std::string& line : text_lines(output)) {
      if (!line.empty() && line[0] == '{') answer = json::parse(line, nullptr, false);
    }
    ASSERT_TRUE(answer.is_object()) << "no --json answer:\n" << output;
    EXPECT_FALSE(answer.value("accepted", true)) << output;
    EXPECT_NE(answer.value("reason", "").find(h.reason), std::string::npos) << output;
    EXPECT_TRUE(run.running()) << "the deployment ended:\n" << run.output();
  }

  ASSERT_EQ(run.wait(milliseconds(60000)), 0) << run.output();
  const json summary = json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(summary.value("status", ""), "complete");
  EXPECT_TRUE(summary["runs"][0]["injections"].empty()) << summary["runs"][0].dump(2);
  const fs::path sim = dir.path() / "sim";
  const int sim_code =
      run_to_completion({kBin + "/otaform", "sim", kScenario, "--out", sim.string(), "--no-plots"},
                        dir.path() / "sim.log", milliseconds(30000));
  ASSERT_EQ(sim_code, 0) << read_text(dir.path() / "sim.log");
  expect_same_agents(sim, out, {"default"});
}

}  // namespace
