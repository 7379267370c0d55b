/// Lost agents that come back (--on-fault continue, `otaform host --roles agents=I --rejoin`):
/// real processes over Fast DDS. A paced (lockstep) run waits for an agent killed with SIGKILL
/// and, once a new process takes its place from the state it last reported, is exactly the run
/// that was never interrupted (`otaform sim`); a deadline run goes on without the killed agent,
/// takes the new process back at a later round with the state it came back with (a join and a
/// restore in DIR/scenario.json), and the simulator replays every agent from that round on and
/// the survivors throughout. A paced run waits for a killed channel service too, and its
/// successor takes over at the first round not reported, the injected command the lost one had
/// accepted included: the run is exactly the simulation of DIR/scenario.json. A rejoin that
/// nothing needs is refused. A deadline run goes on without its channel service (every agent
/// holds) and the simulator replays it with the successor's rounds. A paced run whose process of
/// two agents is killed waits for both, and one process rejoining as both makes it the
/// uninterrupted run. A channel service or an agent restarted at once (as a supervisor does)
/// waits for the lease and the run is uninterrupted; an agent killed while the channel service
/// is down comes back through the channel's successor; a replacement that dies (waiting for the
/// lease, or back in the run) is replaced by the next. Domains 210..214, 220, 221, 225..227, 230.

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)
using nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kScenario = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_rejoin.json";
/// Over shm, the transport on which a process started in place of a killed one must not take its
/// participant id (idl/qos.h: unused_shm_participant_id).
const std::string kTransport = "shm";

/// Waits until `text` is in the output of `child`, for at most `timeout`.
bool wait_until_text(const Child& child, const std::string& text, milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (child.output().find(text) == std::string::npos) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(milliseconds(50));
  }
  return true;
}

/// SIGKILL of the agent process on `domain` whose `option` (--id, --ids) is `ids`, of deployment
/// `deployment` when given.
void kill_agents(int domain, const std::string& option, const std::string& ids,
                 const std::string& deployment = "") {
  pid_t victim = -1;
  for (const ProcInfo& p : list_processes()) {
    if (has_domain(p, domain) && argument_of(p, option) == ids &&
        (deployment.empty() || argument_of(p, "--deployment-id") == deployment)) {
      victim = p.pid;
    }
  }
  ASSERT_GT(victim, 0);
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
}

/// SIGKILL of agent `id`'s process of the deployment on `domain`.
void kill_agent(int domain, int id) { kill_agents(domain, "--id", std::to_string(id)); }

/// `otaform run` of kScenario into `out` on `domain` with the clock options `clock`; its
/// output in OUT/../run.log.
std::unique_ptr<Child> start_run(const fs::path& out, int domain, std::vector<std::string> clock) {
  std::vector<std::string> args = {kBin + "/otaform",
                                   "run",
                                   kScenario,
                                   "--out",
                                   out.string(),
                                   "--domain",
                                   std::to_string(domain),
                                   "--no-plots",
                                   "--discovery-timeout",
                                   "30",
                                   "--transport",
                                   kTransport};
  args.insert(args.end(), clock.begin(), clock.end());
  return std::make_unique<Child>(args, out.parent_path() / "run.log");
}

/// A run that waits for a lost process: 1.5 s after the loss, no instant comes for 0.5 s more, and
/// it is still running.
void expect_waiting(const fs::path& out, Child& run) {
  std::this_thread::sleep_for(milliseconds(1500));
  const auto rows = read_csv(out / "default" / "rounds.csv").size();
  std::this_thread::sleep_for(milliseconds(500));
  EXPECT_EQ(read_csv(out / "default" / "rounds.csv").size(), rows) << run.output();
  EXPECT_TRUE(run.running()) << run.output();
}

/// SIGKILL of the channel service of the deployment on `domain`.
void kill_channel(int domain) {
  pid_t victim = -1;
  for (const ProcInfo& p : list_processes()) {
    if (has_domain(p, domain) && !p.argv.empty() &&
        p.argv[0].find("otaform-channel") != std::string::npos) {
      victim = p.pid;
    }
  }
  ASSERT_GT(victim, 0);
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
}

/// `otaform host --roles ROLES --rejoin` into the deployment `run_out` (its deployment.json
/// names the deployment id) on `domain`.
/// `extra`: more options of `otaform host`.
std::unique_ptr<Child> rejoin_as(const fs::path& run_out, const fs::path& out, int domain,
                                 const std::string& roles,
                                 const std::vector<std::string>& extra = {}) {
  const std::string deployment = read_json(run_out / "deployment.json").at("deployment_id");
  std::vector<std::string> args = {kBin + "/otaform",
                                   "host",
                                   kScenario,
                                   "--roles",
                                   roles,
                                   "--rejoin",
                                   "--domain",
                                   std::to_string(domain),
                                   "--transport",
                                   kTransport,
                                   "--deployment-id",
                                   deployment,
                                   "--out",
                                   out.string(),
                                   "--no-plots"};
  args.insert(args.end(), extra.begin(), extra.end());
  return std::make_unique<Child>(args, out.string() + ".log");
}

std::unique_ptr<Child> rejoin(const fs::path& run_out, const fs::path& out, int domain, int id) {
  return rejoin_as(run_out, out, domain, "agents=" + std::to_string(id));
}

/// agents.csv rows of `dir` (header first), only agent `id`'s from round `from` on, else all
/// but agent `id`'s.
std::string agent_rows(const fs::path& dir, int id, bool only, int from = 0) {
  return agent_rows_where(
      dir, [&](int k, int agent) { return only ? agent == id && k >= from : agent != id; });
}

/// A return's cause ("... N s after it was last heard ..."): away at least the lease of 1 s.
void expect_away_at_least_the_lease(const std::string& cause) {
  const auto after = cause.find(" s after it was last heard");
  ASSERT_NE(after, std::string::npos) << cause;
  EXPECT_GE(std::stod(cause.substr(cause.rfind(", ", after) + 2)), 1.0) << cause;
}

std::string simulate(const fs::path& scenario, const fs::path& out) {
  EXPECT_EQ(run_to_completion(
                {kBin + "/otaform", "sim", scenario.string(), "--out", out.string(), "--no-plots"},
                out.string() + ".log", milliseconds(60000)),
            0)
      << read_text(out.string() + ".log");
  return out.string();
}

TEST(RuntimeRejoin, APacedRunWaitsForAKilledAgentAndWithItsRejoinIsTheUninterruptedRun) {
  constexpr int kDomain = 210;
  TempDir dir("rejoin_paced");
  const fs::path out = dir.path() / "run";
  auto run = start_run(out, kDomain,
                       {"--real-time-factor", "2", "--on-fault", "continue", "--agent-lease", "1"});
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 20, *run)) << run->output();
  kill_agent(kDomain, 1);
  // The run stops at the lost agent's round: no instant comes for a while.
  expect_waiting(out, *run);
  auto back = rejoin(out, dir.path() / "rejoin", kDomain, 1);
  ASSERT_EQ(run->wait(milliseconds(90000)), 0) << run->output();
  EXPECT_EQ(back->wait(milliseconds(30000)), 0) << back->output();

  const json r = read_json(out / "summary.json").at("runs").at(0);
  EXPECT_EQ(r.at("rounds"), 200);
  ASSERT_TRUE(r.contains("restarts")) << r.dump();
  ASSERT_EQ(r.at("restarts").size(), 1u);
  EXPECT_EQ(r.at("restarts").at(0).at("agent"), 1);
  EXPECT_GE(r.at("restarts").at(0).at("round").get<int>(), 20);
  EXPECT_FALSE(r.contains("departures")) << r.dump();
  // Lockstep: nothing was missed, and nothing but the scenario's own timeline is recorded.
  EXPECT_EQ(r.at("late_broadcasts"), 0);
  EXPECT_EQ(r.at("held_references"), 0);
  // Exactly the run that was never interrupted: every agent, every round.
  const fs::path sim = simulate(kScenario, dir.path() / "sim");
  expect_same_run(sim, out, {"default"});
}

TEST(RuntimeRejoin, APacedRunWaitsForAKilledProcessOfTwoAgentsAndWithItsRejoinIsUninterrupted) {
  constexpr int kDomain = 220;
  TempDir dir("rejoin_paced_two");
  const fs::path out = dir.path() / "run";
  auto run = start_run(out, kDomain,
                       {"--real-time-factor", "2", "--on-fault", "continue", "--agent-lease", "1",
                        "--agents-per-process", "2", "--deployment-id", "220e"});
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 20, *run)) << run->output();
  kill_agents(kDomain, "--ids", "0-1", "000000000000220e");
  expect_waiting(out, *run);
  // Both agents of the lost process come back in one process again.
  auto back =
      rejoin_as(out, dir.path() / "rejoin", kDomain, "agents=0-1", {"--agents-per-process", "2"});
  ASSERT_EQ(run->wait(milliseconds(90000)), 0) << run->output();
  EXPECT_EQ(back->wait(milliseconds(30000)), 0) << back->output();
  EXPECT_TRUE(fs::exists(dir.path() / "rejoin" / "logs" / "agents-0-1.rejoin.log"));

  const json r = read_json(out / "summary.json").at("runs").at(0);
  EXPECT_EQ(r.at("rounds"), 200);
  ASSERT_TRUE(r.contains("restarts")) << r.dump();
  ASSERT_EQ(r.at("restarts").size(), 2u) << r.dump();
  std::set<int> restarted;
  for (const json& restart : r.at("restarts")) {
    restarted.insert(restart.at("agent").get<int>());
    EXPECT_GE(restart.at("round").get<int>(), 20);
  }
  EXPECT_EQ(restarted, (std::set<int>{0, 1}));
  EXPECT_FALSE(r.contains("departures")) << r.dump();
  const fs::path sim = simulate(kScenario, dir.path() / "sim");
  expect_same_run(sim, out, {"default"});
}

TEST(RuntimeRejoin, ADeadlineRunTakesAKilledAgentBackWithTheStateItRejoinedWith) {
  constexpr int kDomain = 211;
  TempDir dir("rejoin_deadline");
  const fs::path out = dir.path() / "run";
  auto run = start_run(out, kDomain,
                       {"--clock", "deadline", "--real-time-factor", "1", "--agent-lease", "1"});
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 20, *run)) << run->output();
  kill_agent(kDomain, 2);
  // The run goes on without it; once the channel has taken it out, a new process takes its place.
  ASSERT_TRUE(wait_until_text(*run, "agent 2 left the run", milliseconds(15000))) << run->output();
  auto back = rejoin(out, dir.path() / "rejoin", kDomain, 2);
  ASSERT_EQ(run->wait(milliseconds(90000)), 0) << run->output();
  EXPECT_EQ(back->wait(milliseconds(30000)), 0) << back->output();

  const json r = read_json(out / "summary.json").at("runs").at(0);
  EXPECT_EQ(r.at("rounds"), 200);
  ASSERT_EQ(r.at("departures").size(), 1u) << r.dump();
  ASSERT_TRUE(r.contains("returns")) << r.dump();
  ASSERT_EQ(r.at("returns").size(), 1u) << r.dump();
  const int left = r.at("departures").at(0).at("round");
  const int returned = r.at("returns").at(0).at("round");
  EXPECT_EQ(r.at("returns").at(0).at("agent"), 2);
  EXPECT_GT(returned, left);
  EXPECT_LT(returned, 200);
  // Away since it was last heard before it left, at least the lease (its new process's late
  // broadcasts do not count).
  expect_away_at_least_the_lease(r.at("returns").at(0).at("cause"));
  // DIR/scenario.json: the return is a join with the state the agent came back with.
  const json timeline = read_json(out / "scenario.json").at("base").at("channel").at("timeline");
  int restores = 0;
  for (const json& event : timeline) {
    if (!event.contains("restore")) continue;
    ++restores;
    EXPECT_EQ(event.at("round"), returned);
    EXPECT_EQ(event.at("join"), json::array({2}));
    EXPECT_EQ(event.at("restore").at(0).at("agent"), 2);
    EXPECT_EQ(event.at("restore").at(0).at("state").size(), 4u);  // position and velocity
  }
  EXPECT_EQ(restores, 1) << timeline.dump();
  // The simulator replays it: the others throughout, the agent that came back from its return.
  const fs::path sim = simulate(out / "scenario.json", dir.path() / "sim");
  EXPECT_EQ(agent_rows(sim, 2, false), agent_rows(out, 2, false));
  EXPECT_EQ(agent_rows(sim, 2, true, returned), agent_rows(out, 2, true, returned));
  EXPECT_GT(agent_rows(out, 2, true, returned).size(), 200u);
  // So does a lockstep deployment of it: agent 2's process applies the restore, as the
  // simulator does, at the start of its round.
  const fs::path again = dir.path() / "again";
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "run", (out / "scenario.json").string(), "--out",
                               again.string(), "--domain", std::to_string(kDomain), "--no-plots"},
                              again.string() + ".log", milliseconds(60000)),
            0)
      << read_text(again.string() + ".log");
  expect_same_agents(sim, again, {"default"});
}

TEST(RuntimeRejoin, APacedRunWaitsForAKilledChannelServiceAndWithItsSuccessorIsUninterrupted) {
  constexpr int kDomain = 213;
  TempDir dir("rejoin_channel");
  const fs::path out = dir.path() / "run";
  auto run = start_run(out, kDomain,
                       {"--real-time-factor", "2", "--on-fault", "continue", "--agent-lease", "1"});
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 20, *run)) << run->output();
  // An injected command the lost channel service accepted goes on in its successor.
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "inject", "--deployment", out.string(),
                               "--timeout", "20", R"({"coefficients": {"kind": "rayleigh"}})"},
                              dir.path() / "inject.log", milliseconds(30000)),
            0)
      << read_text(dir.path() / "inject.log");
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 60, *run)) << run->output();
  ASSERT_NO_FATAL_FAILURE(kill_channel(kDomain)) << run->output();
  expect_waiting(out, *run);  // no channel, no round
  auto back = rejoin_as(out, dir.path() / "rejoin", kDomain, "channel");
  ASSERT_EQ(run->wait(milliseconds(90000)), 0) << run->output();
  EXPECT_EQ(back->wait(milliseconds(30000)), 0) << back->output();

  const json r = read_json(out / "summary.json").at("runs").at(0);
  EXPECT_EQ(r.at("rounds"), 200);
  ASSERT_TRUE(r.contains("restarts")) << r.dump();
  ASSERT_EQ(r.at("restarts").size(), 1u);
  EXPECT_EQ(r.at("restarts").at(0).at("process"), "channel");
  EXPECT_GE(r.at("restarts").at(0).at("round").get<int>(), 60);
  ASSERT_EQ(r.at("injections").size(), 1u) << r.dump();
  // DIR/scenario.json is the scenario with the injection, nothing else; the run is exactly its
  // simulation, the rounds after the restart included.
  const json timeline = read_json(out / "scenario.json").at("base").at("channel").at("timeline");
  ASSERT_EQ(timeline.size(), 1u) << timeline.dump();
  EXPECT_EQ(timeline.at(0).at("coefficients").at("kind"), "rayleigh");
  const fs::path sim = simulate(out / "scenario.json", dir.path() / "sim");
  expect_same_run(sim, out, {"default"});
}

TEST(RuntimeRejoin, ADeadlineRunGoesOnWithoutItsChannelServiceAndItsSuccessorIsReplayed) {
  constexpr int kDomain = 214;
  TempDir dir("rejoin_channel_deadline");
  const fs::path out = dir.path() / "run";
  auto run = start_run(out, kDomain,
                       {"--clock", "deadline", "--real-time-factor", "2", "--agent-lease", "1"});
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 40, *run)) << run->output();
  ASSERT_NO_FATAL_FAILURE(kill_channel(kDomain)) << run->output();
  std::this_thread::sleep_for(milliseconds(1500));  // the ticks go on, the agents hold
  auto back = rejoin_as(out, dir.path() / "rejoin", kDomain, "channel");
  ASSERT_EQ(run->wait(milliseconds(90000)), 0)
      << run->output() << read_text(dir.path() / "rejoin" / "logs" / "channel.rejoin.log");
  EXPECT_EQ(back->wait(milliseconds(30000)), 0) << back->output();

  const json r = read_json(out / "summary.json").at("runs").at(0);
  EXPECT_EQ(r.at("rounds"), 200);
  ASSERT_EQ(r.at("restarts").size(), 1u) << r.dump();
  EXPECT_EQ(r.at("restarts").at(0).at("process"), "channel");
  // While no channel ran, every agent held: at least the ~15 rounds of the 1.5 s.
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(r.at("agents").at(i).at("references_held").get<int>(), 10) << r.dump();
  }
  EXPECT_FALSE(r.contains("departures")) << r.dump();  // the agents were not lost
  const fs::path sim = simulate(out / "scenario.json", dir.path() / "sim");
  expect_same_agents(out, sim, {"default"});
}

/// A supervisor (systemd's Restart=always, Kubernetes) restarts a killed process at once, well
/// within the lease: the replacement waits for the lease to run out and takes over; it used to
/// be refused ("it is not lost") and the run failed after its rejoin timeout. `kill` kills the
/// process, `replace` starts its replacement 0.3 s later, whose waiting the orchestrator says
/// with `asks` in its log; the summary's one restart has `restart_key` = `restart_value`. The
/// run, lockstep throughout, is the simulation of its DIR/scenario.json.
template <class Kill, class Replace>
void expect_restarted_at_once(int domain, const std::string& tag, const Kill& kill,
                              const Replace& replace, const std::string& asks,
                              const char* restart_key, const json& restart_value) {
  TempDir dir(tag);
  const fs::path out = dir.path() / "run";
  // A lease long enough that the replacement asks within it even on a loaded machine (beside a
  // CPU hog one took 2 s to start and ask: past a lease of 2 s, it was accepted at once).
  auto run = start_run(out, domain,
                       {"--real-time-factor", "2", "--on-fault", "continue", "--agent-lease", "5"});
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 30, *run)) << run->output();
  ASSERT_NO_FATAL_FAILURE(kill()) << run->output();
  std::this_thread::sleep_for(milliseconds(300));
  auto back = replace(out, dir.path() / "rejoin");
  ASSERT_EQ(run->wait(milliseconds(90000)), 0) << run->output();
  EXPECT_EQ(back->wait(milliseconds(30000)), 0) << back->output();
  EXPECT_NE(run->output().find(asks), std::string::npos) << run->output();
  EXPECT_EQ(run->output().find("refused the rejoin"), std::string::npos) << run->output();
  const json r = read_json(out / "summary.json").at("runs").at(0);
  EXPECT_EQ(r.at("rounds"), 200);
  ASSERT_EQ(r.at("restarts").size(), 1u) << r.dump();
  EXPECT_EQ(r.at("restarts").at(0).at(restart_key), restart_value);
  const fs::path sim = simulate(out / "scenario.json", dir.path() / "sim");
  expect_same_run(sim, out, {"default"});
}

TEST(RuntimeRejoin, AChannelServiceRestartedAtOnceWaitsForTheLeaseAndTheRunIsUninterrupted) {
  constexpr int kDomain = 225;
  expect_restarted_at_once(
      kDomain, "rejoin_channel_at_once", [] { kill_channel(kDomain); },
      [](const fs::path& run_out, const fs::path& out) {
        return rejoin_as(run_out, out, kDomain, "channel");
      },
      "channel asks to rejoin: the channel service reported", "process", "channel");
}

TEST(RuntimeRejoin, AnAgentRestartedAtOnceWaitsForTheLeaseAndTheRunIsUninterrupted) {
  constexpr int kDomain = 226;
  expect_restarted_at_once(
      kDomain, "rejoin_agent_at_once", [] { kill_agent(kDomain, 2); },
      [](const fs::path& run_out, const fs::path& out) { return rejoin(run_out, out, kDomain, 2); },
      "agent-2 asks to rejoin: agent 2 reported", "agent", 2);
}

/// Overlapping faults: an agent killed while the channel service is down. The channel's
/// successor used to wait for every agent's process (the killed one never came), every agent
/// held, and the agent's replacement was refused ("agent 3 is in the run"). Now the successor
/// goes on without it, takes it out after the lease, and its replacement, which waited, comes
/// back; the simulator replays the survivors throughout and agent 3 from its return.
TEST(RuntimeRejoin, AnAgentKilledWhileTheChannelIsDownComesBackThroughTheChannelsSuccessor) {
  constexpr int kDomain = 227;
  TempDir dir("rejoin_overlapping");
  const fs::path out = dir.path() / "run";
  auto run = start_run(out, kDomain,
                       {"--clock", "deadline", "--real-time-factor", "1", "--agent-lease", "1"});
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 20, *run)) << run->output();
  ASSERT_NO_FATAL_FAILURE(kill_channel(kDomain)) << run->output();
  std::this_thread::sleep_for(milliseconds(500));
  kill_agent(kDomain, 3);
  std::this_thread::sleep_for(milliseconds(1000));
  auto channel = rejoin_as(out, dir.path() / "channel", kDomain, "channel");
  auto agent = rejoin(out, dir.path() / "agent", kDomain, 3);
  ASSERT_EQ(run->wait(milliseconds(90000)), 0) << run->output();
  EXPECT_EQ(channel->wait(milliseconds(30000)), 0) << channel->output();
  EXPECT_EQ(agent->wait(milliseconds(30000)), 0) << agent->output();
  EXPECT_EQ(run->output().find("refused the rejoin"), std::string::npos) << run->output();

  const json r = read_json(out / "summary.json").at("runs").at(0);
  EXPECT_EQ(r.at("rounds"), 200);
  ASSERT_EQ(r.at("restarts").size(), 1u) << r.dump();
  EXPECT_EQ(r.at("restarts").at(0).at("process"), "channel");
  ASSERT_EQ(r.at("departures").size(), 1u) << r.dump();
  EXPECT_EQ(r.at("departures").at(0).at("agent"), 3);
  ASSERT_EQ(r.at("returns").size(), 1u) << r.dump();
  EXPECT_EQ(r.at("returns").at(0).at("agent"), 3);
  const int returned = r.at("returns").at(0).at("round");
  EXPECT_LT(returned, 200);
  expect_away_at_least_the_lease(r.at("returns").at(0).at("cause"));
  const fs::path sim = simulate(out / "scenario.json", dir.path() / "sim");
  EXPECT_EQ(agent_rows(sim, 3, false), agent_rows(out, 3, false));
  EXPECT_EQ(agent_rows(sim, 3, true, returned), agent_rows(out, 3, true, returned));
}

/// A replacement that itself dies: the next one takes its place. `while_waiting`: the first
/// replacement is killed while it waits for the lost process's lease (started at once, as a
/// supervisor does), else once it is back in the run (20 rounds later). Either way the run,
/// lockstep throughout, is the uninterrupted one, with one restart per replacement that came back.
void expect_second_replacement_takes_over(int domain, const std::string& tag, bool while_waiting) {
  TempDir dir(tag);
  const fs::path out = dir.path() / "run";
  // The lease as in expect_restarted_at_once: the first replacement asks within it.
  auto run = start_run(out, domain,
                       {"--real-time-factor", "2", "--on-fault", "continue", "--agent-lease", "5"});
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 30, *run)) << run->output();
  kill_agent(domain, 1);
  if (!while_waiting) expect_waiting(out, *run);
  auto first = rejoin(out, dir.path() / "first", domain, 1);
  if (while_waiting) {
    ASSERT_TRUE(
        wait_until_text(*run, "agent-1 asks to rejoin: agent 1 reported", milliseconds(20000)))
        << run->output();
  } else {
    ASSERT_TRUE(wait_until_text(*run, "agent 1 rejoins run", milliseconds(30000))) << run->output();
    const auto rows = read_csv(out / "default" / "rounds.csv").size();
    ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", rows + 20, *run)) << run->output();
  }
  kill_agent(domain, 1);  // the first replacement's agent process
  EXPECT_NE(first->wait(milliseconds(30000)), 0) << first->output();
  auto second = rejoin(out, dir.path() / "second", domain, 1);
  ASSERT_EQ(run->wait(milliseconds(120000)), 0) << run->output();
  EXPECT_EQ(second->wait(milliseconds(30000)), 0) << second->output();
  EXPECT_EQ(run->output().find("refused the rejoin"), std::string::npos) << run->output();

  const json r = read_json(out / "summary.json").at("runs").at(0);
  EXPECT_EQ(r.at("rounds"), 200);
  ASSERT_EQ(r.at("restarts").size(), while_waiting ? 1u : 2u) << r.dump();
  for (const json& restart : r.at("restarts")) EXPECT_EQ(restart.at("agent"), 1) << r.dump();
  EXPECT_EQ(r.at("late_broadcasts"), 0);
  const fs::path sim = simulate(out / "scenario.json", dir.path() / "sim");
  expect_same_run(sim, out, {"default"});
}

TEST(RuntimeRejoin, AReplacementKilledWhileItWaitsForTheLeaseIsReplacedAndTheRunIsUninterrupted) {
  expect_second_replacement_takes_over(221, "rejoin_dies_waiting", true);
}

TEST(RuntimeRejoin, AReplacementKilledAfterItCameBackIsReplacedAgainAndTheRunIsUninterrupted) {
  expect_second_replacement_takes_over(230, "rejoin_dies_back", false);
}

TEST(RuntimeRejoin, ARejoinThatNothingNeedsIsRefused) {
  constexpr int kDomain = 212;
  TempDir dir("rejoin_refused");
  const fs::path out = dir.path() / "run";
  auto run = start_run(out, kDomain, {"--clock", "deadline", "--real-time-factor", "1"});
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 20, *run)) << run->output();
  // Agent 0 is in the run: a second process for it is refused and the run is untouched.
  auto stray = rejoin(out, dir.path() / "stray", kDomain, 0);
  EXPECT_NE(stray->wait(milliseconds(40000)), 0) << stray->output();
  EXPECT_TRUE(wait_until_text(*run, "refused the rejoin of agent-0", milliseconds(5000)))
      << run->output();
  EXPECT_NE(read_text(dir.path() / "stray" / "logs" / "agent-0.rejoin.log")
                .find("the orchestrator refused the rejoin: agent 0 reported"),
            std::string::npos)
      << stray->output();
  // So is a second channel service while the first reports every round.
  auto channel = rejoin_as(out, dir.path() / "stray_channel", kDomain, "channel");
  EXPECT_NE(channel->wait(milliseconds(40000)), 0) << channel->output();
  EXPECT_NE(read_text(dir.path() / "stray_channel" / "logs" / "channel.rejoin.log")
                .find("the orchestrator refused the rejoin: the channel service reported"),
            std::string::npos)
      << channel->output();
  ASSERT_EQ(run->wait(milliseconds(60000)), 0) << run->output();
  const json r = read_json(out / "summary.json").at("runs").at(0);
  EXPECT_FALSE(r.contains("departures")) << r.dump();
  EXPECT_FALSE(r.contains("returns")) << r.dump();
}

}  // namespace
