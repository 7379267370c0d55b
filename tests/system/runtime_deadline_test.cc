/// The deadline clock (`otaform run --clock deadline`): real processes over Fast DDS, ticks on
/// the wall clock whatever comes back, slots that close at their deadline. What missed its slot
/// (late broadcasts, held references) is counted in rounds.csv and summary.json and written into
/// DIR/scenario.json, and `otaform sim DIR/scenario.json` reproduces the run bit for bit: under
/// a SIGSTOP of one agent for a few dozen slots, and under a clock so fast that most slots are
/// missed, over the air and node to node, with fixed and random periods; a SIGSTOP of the
/// channel makes every agent hold; a killed agent leaves the run (--on-fault continue) and the
/// survivors equal the simulator's, and so does a killed process of two agents (both leave); a
/// run that fails part-way keeps what it missed in DIR/scenario.json. Domains 200..209 and 222.

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)
using nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kScenarios = RUNTIME_SCENARIO_DIR;

/// `otaform sim OUT/scenario.json` into `sim`: the simulator's account of the run.
void simulate_record(const fs::path& out, const fs::path& sim) {
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "sim", (out / "scenario.json").string(), "--out",
                               sim.string(), "--no-plots"},
                              sim.string() + ".log", milliseconds(60000)),
            0)
      << read_text(sim.string() + ".log");
}

/// `otaform sim` of the scenario.json a run wrote: agents.csv byte-identical and rounds.csv
/// identical but for the wall-clock latency, run by run.
void expect_replayed(const fs::path& run, const fs::path& sim,
                     const std::vector<std::string>& slugs) {
  ASSERT_NO_FATAL_FAILURE(simulate_record(run, sim));
  expect_same_run(run, sim, slugs);
}

/// How many timeline events of run `slug` in DIR/scenario.json name `agent` under `key`. The
/// document is a base with per-run overrides: a run's own timeline replaces the base's.
int events_naming(const json& scenario, const std::string& slug, const char* key, int agent) {
  json timeline = scenario.at("base").at("channel").value("timeline", json::array());
  for (const json& run : scenario.value("runs", json::array())) {
    if (run.value("slug", "") != slug) continue;
    const json channel = run.value("override", json::object()).value("channel", json::object());
    if (channel.contains("timeline")) timeline = channel.at("timeline");
  }
  int count = 0;
  for (const json& event : timeline) {
    if (!event.contains(key)) continue;
    for (const json& id : event.at(key)) count += id.get<int>() == agent ? 1 : 0;
  }
  return count;
}

/// A deadline run of runtime_inject.json (200 rounds of T = 0.1 s at four times real time: a
/// 25 ms slot, 5 s of run) in which the process `stopped` picks out is SIGSTOPped for 0.75 s
/// (30 slots) once 20 rounds are on disk. Returns the run's summary.json; the run must succeed.
json run_with_a_stop(const TempDir& dir, int domain,
                     const std::function<bool(const ProcInfo&)>& stopped) {
  const fs::path out = dir.path() / "run";
  Child run({kBin + "/otaform", "run", kScenarios + "/runtime_inject.json", "--out", out.string(),
             "--domain", std::to_string(domain), "--no-plots", "--clock", "deadline",
             "--real-time-factor", "4", "--discovery-timeout", "30"},
            dir.path() / "run.log", {}, ProcessGroup::kOwn);
  EXPECT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 20, run)) << run.output();
  pid_t victim = -1;
  for (const ProcInfo& p : list_processes()) {
    if (has_domain(p, domain) && stopped(p)) victim = p.pid;
  }
  EXPECT_GT(victim, 0) << run.output();
  if (victim <= 0) return json();
  EXPECT_EQ(::kill(victim, SIGSTOP), 0);
  std::this_thread::sleep_for(milliseconds(750));
  EXPECT_EQ(::kill(victim, SIGCONT), 0);
  EXPECT_EQ(run.wait(milliseconds(60000)), 0) << run.output();
  const json summary = read_json(out / "summary.json");
  const json& r = summary.at("runs").at(0);
  EXPECT_EQ(r.at("clock"), "deadline");
  EXPECT_EQ(r.at("rounds"), 200);  // the clock went on
  EXPECT_EQ(r.at("slot_deadline_s"), "half the period");
  for (const char* p : {"p50", "p99", "max"}) {
    EXPECT_GE(r.at("tick_jitter_ms").at(p).get<double>(), 0.0) << p;
  }
  EXPECT_EQ(r.at("tick_jitter_ms").at("samples"), 201);
  return summary;
}

/// rounds.csv of `run`: the number of rounds with a late broadcast; those have at most n - 1
/// transmitters.
int rounds_with_late_broadcasts(const fs::path& run, int n) {
  const auto rounds = read_csv(run / "default" / "rounds.csv");
  const auto& header = rounds.at(0);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  int late_rows = 0;
  for (std::size_t row = 1; row + 1 < rounds.size(); ++row) {
    if (std::stoi(rounds[row].at(column("late"))) == 0) continue;
    ++late_rows;
    EXPECT_LE(std::stoi(rounds[row].at(column("transmitters"))), n - 1) << "row " << row;
  }
  return late_rows;
}

bool is_agent(const ProcInfo& p, int id) { return argument_of(p, "--id") == std::to_string(id); }

TEST(RuntimeDeadline, AStoppedAgentMissesItsSlotsTheOthersGoOnAndTheSimulatorReplaysIt) {
  TempDir dir("deadline_stop_agent");
  const json summary = run_with_a_stop(dir, 200, [](const ProcInfo& p) { return is_agent(p, 2); });
  ASSERT_FALSE(summary.is_null());
  const json& r = summary.at("runs").at(0);
  ASSERT_TRUE(r.contains("agents")) << r.dump();
  const json& stopped = r.at("agents").at(2);
  // About 30 slots went by while it was stopped; however loaded the machine, well over 10. (Its
  // references: on waking it finds ticks and aggregates queued, and holds a round only where
  // the next tick comes before the round's aggregate, so they are not counted on.)
  EXPECT_GE(stopped.at("slots_missed").get<int>(), 10) << r.dump();
  EXPECT_GE(r.at("late_broadcasts").get<int>(), stopped.at("slots_missed").get<int>());
  EXPECT_GT(r.at("deadline_miss_rate").get<double>(), 0.0);
  EXPECT_GE(rounds_with_late_broadcasts(dir.path() / "run", 4), 10);
  // DIR/scenario.json holds the missed slots as the events that replay them.
  const json scenario = read_json(dir.path() / "run" / "scenario.json");
  EXPECT_EQ(events_naming(scenario, "default", "late", 2), stopped.at("slots_missed").get<int>());
  EXPECT_EQ(events_naming(scenario, "default", "held", 2),
            stopped.at("references_held").get<int>());
  expect_replayed(dir.path() / "run", dir.path() / "sim", {"default"});
}

TEST(RuntimeDeadline, AStoppedChannelMakesEveryAgentHoldAndTheSimulatorReplaysIt) {
  TempDir dir("deadline_stop_channel");
  const json summary = run_with_a_stop(dir, 204, [](const ProcInfo& p) {
    return !p.argv.empty() && p.argv[0].size() >= 15 &&
           p.argv[0].compare(p.argv[0].size() - 15, 15, "otaform-channel") == 0;
  });
  ASSERT_FALSE(summary.is_null());
  const json& r = summary.at("runs").at(0);
  ASSERT_TRUE(r.contains("agents")) << r.dump();
  // While the channel is stopped the ticks go on and no aggregate comes: every agent holds.
  const json scenario = read_json(dir.path() / "run" / "scenario.json");
  for (int i = 0; i < 4; ++i) {
    const int held = r.at("agents").at(i).at("references_held").get<int>();
    EXPECT_GE(held, 10) << "agent " << i << ": " << r.dump();
    EXPECT_EQ(events_naming(scenario, "default", "held", i), held) << "agent " << i;
  }
  EXPECT_GE(r.at("held_references").get<int>(), 40);
  expect_replayed(dir.path() / "run", dir.path() / "sim", {"default"});
}

/// agents.csv of `dir` with only the rows of the agents `kept` says yes to (and the header).
std::string agent_rows(const fs::path& dir, const std::function<bool(int)>& kept) {
  std::string rows;
  bool header = true;
  for (const std::string& line : text_lines(read_text(dir / "default" / "agents.csv"))) {
    const auto cells = csv_cells(line);
    if (header || (cells.size() > 2 && kept(std::stoi(cells[2])))) rows += line + "\n";
    header = false;
  }
  return rows;
}

/// A deadline run of runtime_inject.json into `out` on `domain` (--agent-lease 1, and `extra`)
/// whose process `victim` picks out is SIGKILLed once 20 rounds are on disk; under --on-fault
/// continue, the deadline clock's default, the run goes on and must succeed. Returns its
/// output, naming the pid killed.
std::string run_and_kill(const fs::path& out, int domain, const std::vector<std::string>& extra,
                         const std::function<bool(const ProcInfo&)>& victim, pid_t& killed) {
  std::vector<std::string> args = {kBin + "/otaform",
                                   "run",
                                   kScenarios + "/runtime_inject.json",
                                   "--out",
                                   out.string(),
                                   "--domain",
                                   std::to_string(domain),
                                   "--no-plots",
                                   "--clock",
                                   "deadline",
                                   "--real-time-factor",
                                   "4",
                                   "--agent-lease",
                                   "1",
                                   "--discovery-timeout",
                                   "30"};
  args.insert(args.end(), extra.begin(), extra.end());
  Child run(args, out.string() + ".log");
  killed = -1;
  EXPECT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 20, run)) << run.output();
  for (const ProcInfo& p : list_processes()) {
    if (has_domain(p, domain) && victim(p)) killed = p.pid;
  }
  EXPECT_GT(killed, 0) << run.output();
  if (killed <= 0) return run.output();
  EXPECT_EQ(::kill(killed, SIGKILL), 0);
  EXPECT_EQ(run.wait(milliseconds(60000)), 0) << run.output();
  EXPECT_NE(run.output().find("the run goes on without"), std::string::npos) << run.output();
  return run.output();
}

/// The departures of the run in `out`: each with a lease that ran out, within the run.
std::vector<int> departed_agents(const json& r) {
  std::vector<int> gone;
  for (const json& d : r.value("departures", json::array())) {
    gone.push_back(d.at("agent").get<int>());
    EXPECT_NE(d.at("cause").get<std::string>().find("no broadcast for"), std::string::npos);
    EXPECT_GT(d.at("round").get<int>(), 20);
    EXPECT_LT(d.at("round").get<int>(), 200);
  }
  std::sort(gone.begin(), gone.end());
  return gone;
}

TEST(RuntimeDeadline, AKilledAgentLeavesTheRunWhichGoesOnAndTheSurvivorsMatchTheSimulator) {
  TempDir dir("deadline_kill");
  const fs::path out = dir.path() / "run";
  pid_t killed = -1;
  run_and_kill(
      out, 205, {}, [](const ProcInfo& p) { return is_agent(p, 1); }, killed);
  ASSERT_GT(killed, 0);

  const json summary = read_json(out / "summary.json");
  const json& r = summary.at("runs").at(0);
  EXPECT_EQ(r.at("rounds"), 200);
  ASSERT_EQ(departed_agents(r), std::vector<int>{1}) << r.dump();
  const int left = r.at("departures").at(0).at("round").get<int>();
  // Until it left it missed its slots; from then on it is out of the channel.
  EXPECT_GE(r.at("agents").at(1).at("slots_missed").get<int>(), 1);
  const json scenario = read_json(out / "scenario.json");
  const json timeline = scenario.at("base").at("channel").at("timeline");
  bool recorded = false;
  for (const json& event : timeline) {
    recorded = recorded || (event.value("round", -1) == left && event.contains("leave") &&
                            event.at("leave") == json::array({1}));
  }
  EXPECT_TRUE(recorded) << timeline.dump();
  // Out of the run it misses no slot: its late broadcasts are those before it left.
  for (const json& event : timeline) {
    if (event.contains("late") && event.value("round", -1) >= left) {
      EXPECT_EQ(std::find(event.at("late").begin(), event.at("late").end(), 1),
                event.at("late").end())
          << event.dump();
    }
  }
  EXPECT_EQ(events_naming(scenario, "default", "late", 1),
            r.at("agents").at(1).at("slots_missed").get<int>());
  // The survivors are exactly what the simulator makes of DIR/scenario.json (the lost agent's
  // rows keep its last report; the simulator's go on flowing).
  const fs::path sim = dir.path() / "sim";
  ASSERT_NO_FATAL_FAILURE(simulate_record(out, sim));
  const auto survivor = [](int i) { return i != 1; };
  EXPECT_EQ(agent_rows(sim, survivor), agent_rows(out, survivor));
  EXPECT_GT(agent_rows(out, survivor).size(), 1000u);
}

TEST(RuntimeDeadline, AKilledProcessOfTwoAgentsTakesBothOutAndTheRunGoesOn) {
  // A domain of its own. It shared 220 with runtime_rejoin's process-of-two test, which kills a
  // process too: about 10 s after a kill -9, Fast DDS 2.9 finds the killed process's listener on
  // the domain's shared-memory discovery port frozen, marks the port unhealthy, and every process
  // makes it anew; this deployment, starting then, was split in two (its channel never heard
  // its orchestrator: 2 of 3 suite runs beside a CPU hog, seen with OTAFORM_DDS_LOG=warning as
  // "Existing Port 62400 ... NOT Healthy" in three of its processes; docs/deployment.md).
  constexpr int kDomain = 222;
  TempDir dir("deadline_kill_two");
  const fs::path out = dir.path() / "run";
  pid_t killed = -1;
  const std::string output = run_and_kill(
      out, kDomain, {"--deployment-id", "222d", "--agents-per-process", "2"},
      [](const ProcInfo& p) {
        return argument_of(p, "--ids") == "0-1" &&
               argument_of(p, "--deployment-id") == "000000000000222d";
      },
      killed);
  ASSERT_GT(killed, 0);
  EXPECT_NE(output.find("agents-0-1 (pid " + std::to_string(killed) +
                        ") was killed by signal 9 (Killed); the run goes on without its agents "
                        "(--on-fault continue: `otaform host --roles agents=0-1 "
                        "--agents-per-process 2 --rejoin` brings them back)"),
            std::string::npos)
      << output;
  const json r = read_json(out / "summary.json").at("runs").at(0);
  EXPECT_EQ(r.at("rounds"), 200);
  EXPECT_EQ(departed_agents(r), (std::vector<int>{0, 1})) << r.dump();
  // The survivors, in the other process, are what the simulator makes of DIR/scenario.json.
  const fs::path sim = dir.path() / "sim";
  ASSERT_NO_FATAL_FAILURE(simulate_record(out, sim));
  const auto survivor = [](int i) { return i >= 2; };
  EXPECT_EQ(agent_rows(sim, survivor), agent_rows(out, survivor));
  EXPECT_GT(agent_rows(out, survivor).size(), 1000u);
}

TEST(RuntimeDeadline, ARunThatFailsPartWayKeepsWhatItMissedForTheSimulator) {
  constexpr int kDomain = 206;
  TempDir dir("deadline_fail");
  const fs::path out = dir.path() / "run";
  Child run({kBin + "/otaform", "run", kScenarios + "/runtime_inject.json", "--out", out.string(),
             "--domain", std::to_string(kDomain), "--no-plots", "--clock", "deadline",
             "--real-time-factor", "4", "--on-fault", "abort", "--discovery-timeout", "30"},
            dir.path() / "run.log", {}, ProcessGroup::kOwn);
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 20, run)) << run.output();
  pid_t agent = -1, channel = -1;
  for (const ProcInfo& p : list_processes()) {
    if (!has_domain(p, kDomain)) continue;
    if (is_agent(p, 2)) agent = p.pid;
    if (!p.argv.empty() && p.argv[0].find("otaform-channel") != std::string::npos) channel = p.pid;
  }
  ASSERT_GT(agent, 0) << run.output();
  ASSERT_GT(channel, 0) << run.output();
  ASSERT_EQ(::kill(agent, SIGSTOP), 0);
  std::this_thread::sleep_for(milliseconds(750));
  ASSERT_EQ(::kill(agent, SIGCONT), 0);
  // Once the missed slots are on disk, the channel service is lost: the run fails.
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 90, run)) << run.output();
  ASSERT_EQ(::kill(channel, SIGKILL), 0);
  EXPECT_NE(run.wait(milliseconds(60000)), 0) << run.output();
  const json summary = read_json(out / "summary.json");
  EXPECT_NE(summary.at("status"), "complete") << summary.dump();
  // DIR/scenario.json has the slots agent 2 missed; the simulator replays the rows on disk.
  const json scenario = read_json(out / "scenario.json");
  EXPECT_GE(events_naming(scenario, "default", "late", 2), 10) << scenario.dump();
  const fs::path sim = dir.path() / "sim";
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "sim", (out / "scenario.json").string(), "--out",
                               sim.string(), "--no-plots"},
                              sim.string() + ".log", milliseconds(60000)),
            0)
      << read_text(sim.string() + ".log");
  const auto ran = text_lines(read_text(out / "default" / "agents.csv"));
  const auto replayed = text_lines(read_text(sim / "default" / "agents.csv"));
  ASSERT_GT(ran.size(), 90u * 4);
  ASSERT_LT(ran.size(), replayed.size());
  for (std::size_t line = 0; line < ran.size(); ++line) {
    ASSERT_EQ(ran[line], replayed[line]) << "agents.csv line " << line + 1;
  }
}

/// A clock so fast (a slot of 1 ms on the wall clock) that most slots close before every
/// broadcast is in: whatever happened, the simulator replays it from DIR/scenario.json.
void expect_fast_clock_replayed(const std::string& scenario, int domain) {
  SCOPED_TRACE(scenario);
  TempDir dir("deadline_fast");
  const fs::path out = dir.path() / "run";
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "run", kScenarios + "/" + scenario, "--out",
                               out.string(), "--domain", std::to_string(domain), "--no-plots",
                               "--clock", "deadline", "--real-time-factor", "100",
                               "--slot-deadline", "0.0005", "--discovery-timeout", "30"},
                              dir.path() / "run.log", milliseconds(90000)),
            0)
      << read_text(dir.path() / "run.log");
  const json summary = read_json(out / "summary.json");
  int missed = 0;
  for (const json& r : summary.at("runs")) {
    EXPECT_EQ(r.at("clock"), "deadline");
    EXPECT_EQ(r.at("slot_deadline_s"), 0.0005);
    missed += r.at("late_broadcasts").get<int>() + r.at("held_references").get<int>();
  }
  // Not asserted > 0: a fast machine may make every slot; the replay must hold either way.
  std::printf("[ deadline ] %s at 100x: %d slots missed or references held\n", scenario.c_str(),
              missed);
  expect_replayed(out, dir.path() / "sim", {"fixed", "random"});
}

TEST(RuntimeDeadline, AClockTooFastForTheMachineIsReplayedOverTheAir) {
  expect_fast_clock_replayed("runtime_short.json", 201);
}

TEST(RuntimeDeadline, AClockTooFastForTheMachineIsReplayedNodeToNode) {
  expect_fast_clock_replayed("runtime_short_n2n.json", 202);
}

TEST(RuntimeDeadline, ClockOptionsThatDoNotGoTogetherAreRefusedBeforeAnythingStarts) {
  TempDir dir("deadline_options");
  const fs::path log = dir.path() / "refused.log";
  EXPECT_EQ(run_to_completion(
                {kBin + "/otaform", "run", kScenarios + "/runtime_short.json", "--out",
                 (dir.path() / "out").string(), "--domain", "203", "--slot-deadline", "0.01"},
                log, milliseconds(20000)),
            64);
  EXPECT_NE(read_text(log).find("--slot-deadline = 0.01 needs --clock deadline"), std::string::npos)
      << read_text(log);
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

}  // namespace
