/// System tests of runtime injection: `otaform inject` changes the channel of a running
/// `otaform run` (real processes over Fast DDS). An accepted command takes effect at the round
/// its ack names, rounds.csv and summary.json record that round, and the run is exactly the
/// simulator's run of the scenario with the event in its timeline; malformed or late commands
/// are refused with their reason and change nothing. Domains 150..159.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)
using nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kScenario = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_inject.json";

std::size_t column(const std::vector<std::vector<std::string>>& table, const std::string& name) {
  for (std::size_t c = 0; c < table.at(0).size(); ++c) {
    if (table[0][c] == name) return c;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

/// The JSON line `otaform inject --json` printed (stderr lines are in the same log).
json answer_of(const std::string& output) {
  for (const std::string& line : text_lines(output)) {
    if (!line.empty() && line[0] == '{') return json::parse(line, nullptr, false);
  }
  return json();
}

struct Injected {
  int code = 0;
  std::string output;
};

Injected inject(const fs::path& deployment, const std::string& event, const fs::path& log) {
  Injected r;
  r.code = run_to_completion({kBin + "/otaform", "inject", "--deployment", deployment.string(),
                              "--timeout", "20", "--json", event},
                             log, milliseconds(45000));
  r.output = read_text(log);
  return r;
}

/// Waits until the run has recorded `rows` instants (rounds.csv data rows).
bool wait_for_rows(const fs::path& rounds, std::size_t rows, Child& run) {
  const auto deadline = Clock::now() + milliseconds(30000);
  while (Clock::now() < deadline && run.running()) {
    if (text_lines(read_text(rounds)).size() >= rows + 1) return true;
    std::this_thread::sleep_for(milliseconds(20));
  }
  return false;
}

TEST(RuntimeInject, CommandsTakeEffectAtTheRoundTheMetricsNameAndRefusalsChangeNothing) {
  TempDir dir("inject");
  const fs::path out = dir.path() / "run";
  // Paced at twice real time: 200 rounds of 0.1 s take 10 s, time enough to inject.
  Child run({kBin + "/otaform", "run", kScenario, "--out", out.string(), "--domain", "150",
             "--no-plots", "--real-time-factor", "2", "--discovery-timeout", "20"},
            dir.path() / "run.log");
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 11, run)) << run.output();

  // At the next round boundary: the ack names the round.
  const Injected now =
      inject(out, R"({"coefficients": {"kind": "rayleigh"}})", dir.path() / "now.log");
  ASSERT_EQ(now.code, 0) << now.output;
  const json a = answer_of(now.output);
  ASSERT_TRUE(a.value("accepted", false)) << now.output;
  const int round_a = a["applied_round"].get<int>();
  EXPECT_GE(round_a, 11);
  EXPECT_LT(round_a, 150);
  EXPECT_EQ(a["event"]["coefficients"]["kind"], "rayleigh");

  // At a named later round.
  const Injected later = inject(out, R"({"leave": [1], "round": 150})", dir.path() / "later.log");
  ASSERT_EQ(later.code, 0) << later.output;
  const json b = answer_of(later.output);
  ASSERT_TRUE(b.value("accepted", false)) << later.output;
  EXPECT_EQ(b["applied_round"], 150);
  EXPECT_NEAR(b["applied_t"].get<double>(), 15.0, 1e-9);

  // Refused, each with its reason.
  const Injected bad_id = inject(out, R"({"leave": [7]})", dir.path() / "bad_id.log");
  EXPECT_EQ(bad_id.code, 1) << bad_id.output;
  EXPECT_NE(bad_id.output.find("refused by the channel service: command.leave[0] = 7, expected "
                               "an agent id in 0..3 (of 4 agents)"),
            std::string::npos)
      << bad_id.output;
  const Injected past = inject(out, R"({"join": [1], "round": 2})", dir.path() / "past.log");
  EXPECT_EQ(past.code, 1) << past.output;
  EXPECT_NE(past.output.find("command.round = 2, expected a round >= "), std::string::npos)
      << past.output;
  const Injected garbled = inject(out, R"({"leave": [1)", dir.path() / "garbled.log");
  EXPECT_EQ(garbled.code, 1) << garbled.output;
  EXPECT_NE(garbled.output.find("command: invalid JSON at line 1"), std::string::npos)
      << garbled.output;

  ASSERT_EQ(run.wait(milliseconds(60000)), 0) << run.output();
  // Once the deployment is over, its record says so at once.
  const Injected after = inject(out, R"({"leave": [1]})", dir.path() / "after.log");
  EXPECT_EQ(after.code, 1);
  EXPECT_NE(after.output.find("that deployment has ended (its launcher, pid "), std::string::npos)
      << after.output;

  // The metrics name the rounds: rounds.csv counts one channel event at each, none elsewhere...
  const auto rounds = read_rounds_without_latency(out / "default" / "rounds.csv");
  ASSERT_EQ(rounds.size(), 202u);  // header, instants 0..200
  const std::size_t events = column(rounds, "channel_events");
  for (std::size_t r = 1; r < rounds.size(); ++r) {
    const int k = std::stoi(rounds[r][0]);
    EXPECT_EQ(rounds[r][events], (k == round_a || k == 150) ? "1" : "0") << "instant " << k;
  }
  // ... and summary.json lists the accepted commands (only those) with their rounds.
  const json summary = json::parse(read_text(out / "summary.json"));
  const json& injections = summary["runs"][0]["injections"];
  ASSERT_EQ(injections.size(), 2u) << injections.dump();
  EXPECT_EQ(injections[0]["applied_round"], round_a);
  EXPECT_EQ(injections[0]["event"], a["event"]);
  EXPECT_EQ(injections[1]["applied_round"], 150);
  EXPECT_EQ(injections[1]["event"], b["event"]);
  EXPECT_EQ(summary["runs"][0]["channel_events"], 2);

  // The run is the simulator's run of the scenario with the two events in its timeline: the
  // injections took effect exactly where the metrics say, and the refusals changed nothing.
  json replay = json::parse(read_text(kScenario));
  replay["base"]["channel"]["timeline"] = json::array({a["event"], b["event"]});
  const fs::path replay_file = dir.path() / "replay.json";
  std::ofstream(replay_file) << replay.dump(2);
  const fs::path sim = dir.path() / "sim";
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "sim", replay_file.string(), "--out",
                               sim.string(), "--no-plots"},
                              dir.path() / "sim.log", milliseconds(30000)),
            0)
      << read_text(dir.path() / "sim.log");
  const std::string run_agents = read_text(out / "default" / "agents.csv");
  EXPECT_TRUE(read_text(sim / "default" / "agents.csv") == run_agents)
      << "agents.csv differs from the replay";
  EXPECT_EQ(read_rounds_without_latency(sim / "default" / "rounds.csv"), rounds);

  // DIR/scenario.json records what ran, injections included: it replays the deployment too.
  const fs::path record = dir.path() / "record";
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "sim", (out / "scenario.json").string(), "--out",
                               record.string(), "--no-plots"},
                              dir.path() / "record.log", milliseconds(30000)),
            0)
      << read_text(dir.path() / "record.log");
  EXPECT_TRUE(read_text(record / "default" / "agents.csv") == run_agents)
      << "agents.csv differs from the run of DIR/scenario.json";

  // Without the injections the run would have been another one, identical up to round_a.
  const fs::path plain = dir.path() / "plain";
  ASSERT_EQ(run_to_completion(
                {kBin + "/otaform", "sim", kScenario, "--out", plain.string(), "--no-plots"},
                dir.path() / "plain.log", milliseconds(30000)),
            0);
  const auto plain_rows = text_lines(read_text(plain / "default" / "agents.csv"));
  const auto run_rows = text_lines(run_agents);
  ASSERT_EQ(plain_rows.size(), run_rows.size());
  for (std::size_t r = 1; r < run_rows.size(); ++r) {
    const int k = std::stoi(csv_cells(run_rows[r])[0]);
    if (k < round_a) {
      EXPECT_EQ(plain_rows[r], run_rows[r]) << "agents.csv row " << r;
    }
  }
  EXPECT_NE(plain_rows.back(), run_rows.back());
}

TEST(RuntimeInject, WithoutADeploymentInjectSaysWhereItLooked) {
  TempDir dir("inject_none");
  const fs::path log = dir.path() / "none.log";
  EXPECT_EQ(run_to_completion({kBin + "/otaform", "inject", "--domain", "159", "--timeout", "1",
                               R"({"leave": [0]})"},
                              log, milliseconds(20000)),
            3);
  EXPECT_NE(read_text(log).find("no channel service on DDS domain 159 (transport shm) within 1 s"),
            std::string::npos)
      << read_text(log);
  // Neither --deployment nor --domain nor $OTAFORM_DOMAIN: a usage error (64), before anything.
  EXPECT_EQ(run_to_completion({kBin + "/otaform", "inject", R"({"leave": [0]})"},
                              dir.path() / "which.log", milliseconds(20000)),
            64);
  EXPECT_NE(read_text(dir.path() / "which.log").find("give --deployment DIR"), std::string::npos)
      << read_text(dir.path() / "which.log");
}

}  // namespace
