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
  };
}

TEST(RuntimeHostileInject, EveryHostileCommandIsRefusedAndTheRunStillMatchesTheSimulator) {
  TempDir dir("hostile_inject");
  const fs::path out = dir.path() / "run";
  Child run({kBin + "/otaform", "run", kScenario, "--out", out.string(), "--domain", "186",
             "--no-plots", "--real-time-factor", "0.5", "--discovery-timeout", "20"},
            dir.path() / "run.log");
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 5, run)) << run.output();

  // Three times over: more commands than the ack topic's history holds (16), so the later
  // injects match late a writer with a full history. Standard output is the answer alone, one
  // JSON object; the diagnostics go to standard error, none of them a rejected or lost sample.
  int k = 0;
  for (int pass = 0; pass < 3; ++pass) {
    for (const Hostile& h : hostile_commands()) {
      SCOPED_TRACE(h.name + ", pass " + std::to_string(pass));
      const fs::path file = dir.path() / ("command" + std::to_string(k) + ".json");
      std::ofstream(file, std::ios::binary) << h.body;
      const fs::path log = dir.path() / ("inject" + std::to_string(k) + ".log");
      const fs::path err = dir.path() / ("inject" + std::to_string(k++) + ".err");
      const int code =
          run_to_completion({"/bin/sh", "-c", "exec \"$0\" \"$@\" 2>'" + err.string() + "'",
                             kBin + "/otaform", "inject", "--deployment", out.string(), "--timeout",
                             "10", "--json", "--file", file.string()},
                            log, milliseconds(30000));
      const std::string output = read_text(log);
      const std::string diagnostics = read_text(err);
      // Refused by the channel service (1), with its reason; never "no answer" (the channel died).
      EXPECT_EQ(code, 1) << output << diagnostics;
      const std::vector<std::string> lines = text_lines(output);
      ASSERT_EQ(lines.size(), 1u) << "standard output:\n" << output;
      const json answer = json::parse(lines[0], nullptr, false);
      ASSERT_TRUE(answer.is_object()) << "no --json answer:\n" << output;
      EXPECT_FALSE(answer.value("accepted", true)) << output;
      EXPECT_NE(answer.value("reason", "").find(h.reason), std::string::npos) << output;
      EXPECT_EQ(diagnostics.find("sample(s)"), std::string::npos) << diagnostics;
      EXPECT_TRUE(run.running()) << "the deployment ended:\n" << run.output();
    }
  }

  // A body beyond the channel's 64 KiB: refused by otaform inject itself, nothing sent (the
  // channel's own refusal of such a sample: tests/config/channel_command_test.cc).
  const fs::path large = dir.path() / "large.json";
  std::ofstream(large) << R"({"leave": [1], "x": ")" + std::string(70000, 'b') + "\"}";
  const int large_code = run_to_completion({kBin + "/otaform", "inject", "--deployment",
                                            out.string(), "--json", "--file", large.string()},
                                           dir.path() / "large.log", milliseconds(30000));
  EXPECT_EQ(large_code, 64) << read_text(dir.path() / "large.log");
  EXPECT_NE(read_text(dir.path() / "large.log").find("expected a file of at most 64 KiB"),
            std::string::npos)
      << read_text(dir.path() / "large.log");
  EXPECT_TRUE(run.running()) << "the deployment ended:\n" << run.output();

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
