/// System tests of the distributed runtime: real otaform / otaform-* processes over real Fast DDS.
/// Every test uses its own DDS domain (140..169 are reserved for runtime_* tests; 190 and 191 are
/// this file's too) so that ctest -j can run them side by side. Scenarios live in
/// tests/system/scenarios/runtime_*.json.
///
/// Covers: sim/run equivalence on a short horizon (mixed models, fixed and random T), node-to-node
/// equivalence, the orchestrator refusing a scenario-hash mismatch and a missing agent inside its
/// discovery timeout, the launcher leaving no process behind after success, a killed child and
/// SIGINT, a bad scenario, a bad $OTAFORM_DOMAIN, a profiles file that is a FIFO, a device or
/// broken XML (domains 228, 229) and bad options refused before any process starts (exit 64), a
/// stalled round naming the agent it waits for, and `otaform sim` interrupted by SIGINT or
/// SIGTERM recording it as `otaform run` does.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "deploy/shm_cleanup.h"
#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kScenarios = RUNTIME_SCENARIO_DIR;

std::string scenario(const std::string& name) { return kScenarios + "/" + name; }

// --- /proc scanning (ProcInfo, list_processes, has_domain: process_harness.h) -----------------

/// Live (non-zombie) processes that are children of `parent` or carry `--domain D`, except `self`.
std::vector<ProcInfo> leftovers(pid_t parent, int domain, pid_t self = -1) {
  std::vector<ProcInfo> left;
  for (auto& p : list_processes()) {
    if (p.pid == self || p.state == 'Z') continue;
    if (p.ppid == parent || has_domain(p, domain)) left.push_back(p);
  }
  return left;
}

std::vector<ProcInfo> children_of(pid_t parent) {
  std::vector<ProcInfo> kids;
  for (auto& p : list_processes()) {
    if (p.ppid == parent && p.state != 'Z') kids.push_back(p);
  }
  return kids;
}

std::string describe(const std::vector<ProcInfo>& procs) {
  std::string text;
  for (const auto& p : procs) {
    text += std::to_string(p.pid) + " (ppid " + std::to_string(p.ppid) + "):";
    for (const auto& a : p.argv) text += " " + a;
    text += "\n";
  }
  return text;
}

/// Waits up to `grace` for leftovers to go; returns what is left (and SIGKILLs it, so that one
/// failing test does not poison the next).
std::vector<ProcInfo> wait_no_leftovers(pid_t parent, int domain, milliseconds grace) {
  const auto deadline = Clock::now() + grace;
  auto left = leftovers(parent, domain);
  while (!left.empty() && Clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(50));
    left = leftovers(parent, domain);
  }
  for (const auto& p : left) ::kill(p.pid, SIGKILL);
  return left;
}

/// Also checks the launched children recorded while it ran (they may have been reparented).
std::vector<pid_t> still_alive(const std::set<pid_t>& pids) {
  std::vector<pid_t> alive;
  const auto procs = list_processes();
  for (const auto& p : procs) {
    if (pids.count(p.pid) != 0 && p.state != 'Z') alive.push_back(p.pid);
  }
  return alive;
}

/// Children of `parent` that have exec'ed an otaform-* binary (a forked child shows the
/// launcher's own command line until its exec).
std::vector<ProcInfo> launched_children(pid_t parent) {
  std::vector<ProcInfo> kids;
  for (auto& p : children_of(parent)) {
    if (!p.argv.empty() && p.argv[0].find("otaform-") != std::string::npos) kids.push_back(p);
  }
  return kids;
}

/// Polls until `parent` has at least `count` exec'ed children; returns them.
std::vector<ProcInfo> wait_children(pid_t parent, std::size_t count, milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  auto kids = launched_children(parent);
  while (kids.size() < count && Clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(50));
    kids = launched_children(parent);
  }
  return kids;
}

// --- output files ---------------------------------------------------------------------------

std::vector<std::string> common_run_args(const std::string& file, const fs::path& out, int domain,
                                         const std::string& transport = "shm") {
  return {kBin + "/otaform", "run",        scenario(file),         "--out",
          out.string(),      "--domain",   std::to_string(domain), "--transport",
          transport,         "--no-plots", "--discovery-timeout",  "10",
          "--round-timeout", "5"};
}

int run_launcher(const std::string& file, const fs::path& out, int domain, std::string* output) {
  Child launcher(common_run_args(file, out, domain), out.string() + ".log");
  const int rc = launcher.wait(milliseconds(20000));
  *output = launcher.output();
  return rc;
}

int run_sim(const std::string& file, const fs::path& out, std::string* output) {
  Child sim({kBin + "/otaform", "sim", scenario(file), "--out", out.string(), "--no-plots"},
            out.string() + ".log");
  const int rc = sim.wait(milliseconds(10000));
  *output = sim.output();
  return rc;
}

const std::vector<std::string> kSlugs = {"fixed", "random"};

/// Every run of the deployment in `out` counted its whole traffic, and its agent processes
/// wrote `processes` Broadcast and `processes` AgentReport samples per instant (0..rounds).
void expect_samples_per_instant(const fs::path& out, int processes) {
  const auto summary = read_json(out / "summary.json");
  ASSERT_EQ(summary["runs"].size(), kSlugs.size());
  for (const auto& r : summary["runs"]) {
    const auto& traffic = r["dds_traffic"];
    EXPECT_TRUE(traffic.value("complete", false)) << traffic.dump();
    const int instants = r["rounds"].get<int>() + 1;
    for (const char* topic : {"otaform/broadcast", "otaform/agent_report"}) {
      EXPECT_EQ(traffic["by_topic"][topic]["samples"].get<int>(), processes * instants)
          << topic << ": " << r.dump();
    }
  }
}

// --- 1. sim / run equivalence ---------------------------------------------------------------

TEST(RuntimeEquivalence, RunMatchesSimOnShortHorizon) {
  constexpr int kDomain = 140;
  TempDir dir("equiv");
  std::string sim_out, run_out;
  ASSERT_EQ(run_sim("runtime_short.json", dir.path() / "sim", &sim_out), 0) << sim_out;
  ASSERT_EQ(run_launcher("runtime_short.json", dir.path() / "run", kDomain, &run_out), 0)
      << run_out;

  for (const auto& slug : kSlugs) {
    SCOPED_TRACE(slug);
    const auto sim_agents = read_text(dir.path() / "sim" / slug / "agents.csv");
    const auto run_agents = read_text(dir.path() / "run" / slug / "agents.csv");
    ASSERT_FALSE(sim_agents.empty());
    EXPECT_TRUE(sim_agents == run_agents) << "agents.csv differs between sim and run";

    const auto sim_rounds = read_csv(dir.path() / "sim" / slug / "rounds.csv");
    const auto run_rounds = read_csv(dir.path() / "run" / slug / "rounds.csv");
    ASSERT_GE(sim_rounds.size(), 3u);
    ASSERT_EQ(sim_rounds.size(), run_rounds.size());
    ASSERT_EQ(sim_rounds[0], run_rounds[0]) << "header";
    std::size_t latency = sim_rounds[0].size();
    for (std::size_t c = 0; c < sim_rounds[0].size(); ++c) {
      if (sim_rounds[0][c] == "latency_ms") latency = c;
    }
    ASSERT_LT(latency, sim_rounds[0].size()) << "no latency_ms column";
    std::size_t latencies = 0;
    for (std::size_t r = 1; r < sim_rounds.size(); ++r) {
      ASSERT_EQ(sim_rounds[r].size(), sim_rounds[0].size()) << "row " << r;
      ASSERT_EQ(run_rounds[r].size(), sim_rounds[0].size()) << "row " << r;
      for (std::size_t c = 0; c < sim_rounds[0].size(); ++c) {
        if (c == latency) continue;
        EXPECT_EQ(sim_rounds[r][c], run_rounds[r][c])
            << "row " << r << " column " << sim_rounds[0][c];
      }
      EXPECT_TRUE(sim_rounds[r][latency].empty()) << "sim row " << r << " has a latency";
      if (!run_rounds[r][latency].empty()) {
        ++latencies;
        EXPECT_GE(std::stod(run_rounds[r][latency]), 0.0);
      }
    }
    // Every round (all rows but the last, the end of the horizon) has its latency.
    EXPECT_GE(latencies, sim_rounds.size() - 2);
  }

  const auto sim = read_json(dir.path() / "sim" / "summary.json");
  const auto run = read_json(dir.path() / "run" / "summary.json");
  EXPECT_EQ(sim.value("scenario_hash", ""), run.value("scenario_hash", "x"));
  EXPECT_EQ(run.value("mode", ""), "run");
  ASSERT_EQ(sim["runs"].size(), kSlugs.size());
  ASSERT_EQ(run["runs"].size(), kSlugs.size());
  for (std::size_t i = 0; i < kSlugs.size(); ++i) {
    SCOPED_TRACE(kSlugs[i]);
    const auto& s = sim["runs"][i];
    const auto& r = run["runs"][i];
    EXPECT_EQ(s["slug"], r["slug"]);
    EXPECT_EQ(s["outcome"], r["outcome"]);
    EXPECT_EQ(s["transmissions"], r["transmissions"]);
    EXPECT_EQ(s["rounds"], r["rounds"]);
    EXPECT_EQ(s["active_links"], r["active_links"]);
    EXPECT_EQ(s["mse_final"], r["mse_final"]);
    EXPECT_FALSE(s.contains("round_latency_ms"));
    ASSERT_TRUE(r.contains("round_latency_ms")) << r.dump();
    const auto& lat = r["round_latency_ms"];
    ASSERT_TRUE(lat.contains("p50") && lat.contains("p99")) << lat.dump();
    EXPECT_GT(lat["p50"].get<double>(), 0.0);
    EXPECT_GE(lat["p99"].get<double>(), lat["p50"].get<double>());
    EXPECT_EQ(lat["samples"], r["rounds"]);
    ASSERT_TRUE(r.contains("dds_traffic")) << r.dump();
    EXPECT_GT(r["dds_traffic"].value("samples", 0), 0);
    EXPECT_GT(r["dds_traffic"].value("bytes", 0), 0);
  }
}

// --- 1b. several agents per process ---------------------------------------------------------

TEST(RuntimeEquivalence, SeveralAgentsPerProcessMatchSimForKOfTwoAndOfN) {
  constexpr int kDomain = 219;  // the deployments run one after the other
  TempDir dir("per_process");
  std::string sim_out;
  ASSERT_EQ(run_sim("runtime_short.json", dir.path() / "sim", &sim_out), 0) << sim_out;

  // K = 2 (otaform run): two agent processes of two agents each.
  const fs::path k2 = dir.path() / "k2";
  auto args = common_run_args("runtime_short.json", k2, kDomain);
  args.insert(args.end(), {"--agents-per-process", "2"});
  Child run(args, k2.string() + ".log");
  const auto kids = wait_children(run.pid(), 4, milliseconds(10000));
  std::multiset<std::string> ids;
  for (const ProcInfo& p : kids) {
    if (p.argv[0].find("otaform-agent") == std::string::npos) continue;
    EXPECT_EQ(argument_of(p, "--id"), "") << describe({p});
    ids.insert(argument_of(p, "--ids"));
  }
  EXPECT_EQ(ids, (std::multiset<std::string>{"0-1", "2-3"})) << describe(kids);
  ASSERT_EQ(run.wait(milliseconds(20000)), 0) << run.output();
  EXPECT_NE(run.output().find("all 3 processes ready (4 agents and the channel service)"),
            std::string::npos)
      << run.output();
  expect_same_run(dir.path() / "sim", k2, kSlugs);
  EXPECT_TRUE(fs::exists(k2 / "logs" / "agents-0-1.log"));
  EXPECT_TRUE(fs::exists(k2 / "logs" / "agents-2-3.log"));
  EXPECT_FALSE(fs::exists(k2 / "logs" / "agent-0.log"));
  // The launcher's record of its processes: each exited 0, with its agents and a peak resident
  // set (a Fast DDS participant alone holds several MiB).
  std::map<std::string, nlohmann::json> processes;
  const auto record = read_json(k2 / "processes.json");
  for (const auto& p : record["processes"]) processes[p["name"]] = p;
  ASSERT_EQ(processes.size(), 4U);
  for (const char* name : {"orchestrator", "channel", "agents-0-1", "agents-2-3"}) {
    ASSERT_EQ(processes.count(name), 1U) << name;
    EXPECT_EQ(processes[name]["exit_code"], 0) << processes[name].dump();
    EXPECT_GT(processes[name]["max_rss_kb"].get<long>(), 2048) << processes[name].dump();
    EXPECT_GT(processes[name]["cpu_s"].get<double>(), 0.0) << processes[name].dump();
  }
  EXPECT_EQ(processes["agents-2-3"]["agents"], nlohmann::json::array({2, 3}));
  // Every agent's traffic, each process counted once, run by run: one Broadcast and one
  // AgentReport sample per process and instant (0..rounds), each of both its agents' (Outbox).
  // An agent's run-done Status waits for its last samples of the run, which its final Tick can
  // overtake (before it did: 174 of 176, 1 run in 3 under -j2).
  expect_samples_per_instant(k2, 2);

  // K = n (otaform host): the orchestrator and the channel on one host, all four agents in one
  // process on another.
  const fs::path kn = dir.path() / "kn";
  const auto host = [&](const std::vector<std::string>& roles, const fs::path& out) {
    std::vector<std::string> line = {kBin + "/otaform",
                                     "host",
                                     scenario("runtime_short.json"),
                                     "--domain",
                                     std::to_string(kDomain),
                                     "--transport",
                                     "shm",
                                     "--out",
                                     out.string(),
                                     "--no-plots",
                                     "--discovery-timeout",
                                     "10",
                                     "--round-timeout",
                                     "5"};
    line.insert(line.end(), roles.begin(), roles.end());
    return std::make_unique<Child>(line, out.string() + ".log");
  };
  auto main_host = host({"--roles", "orchestrator,channel"}, kn);
  auto agents_host =
      host({"--roles", "agents=0-3", "--agents-per-process", "4"}, dir.path() / "kn_agents");
  ASSERT_EQ(main_host->wait(milliseconds(20000)), 0) << main_host->output();
  ASSERT_EQ(agents_host->wait(milliseconds(10000)), 0) << agents_host->output();
  expect_same_run(dir.path() / "sim", kn, kSlugs);
  EXPECT_TRUE(fs::exists(dir.path() / "kn_agents" / "logs" / "agents-0-3.log"));
  // The orchestrator waited for the Tick readers of two processes, one per process.
  EXPECT_NE(main_host->output().find("all 2 processes ready (4 agents and the channel service)"),
            std::string::npos)
      << main_host->output();
  // All four agents' broadcasts and reports of an instant in one sample each.
  expect_samples_per_instant(kn, 1);
}

// --- 2. node-to-node equivalence ------------------------------------------------------------

TEST(RuntimeEquivalence, NodeToNodeMatchesOta) {
  constexpr int kOtaDomain = 141;
  constexpr int kN2nDomain = 142;
  TempDir dir("n2n");
  std::string ota_out, n2n_out;
  ASSERT_EQ(run_launcher("runtime_short.json", dir.path() / "ota", kOtaDomain, &ota_out), 0)
      << ota_out;
  ASSERT_EQ(run_launcher("runtime_short_n2n.json", dir.path() / "n2n", kN2nDomain, &n2n_out), 0)
      << n2n_out;
  for (const auto& slug : kSlugs) {
    SCOPED_TRACE(slug);
    const auto ota = read_text(dir.path() / "ota" / slug / "agents.csv");
    ASSERT_FALSE(ota.empty());
    EXPECT_TRUE(ota == read_text(dir.path() / "n2n" / slug / "agents.csv"))
        << "agents.csv differs between OTA and node-to-node";
  }
  const auto ota = read_json(dir.path() / "ota" / "summary.json");
  const auto n2n = read_json(dir.path() / "n2n" / "summary.json");
  ASSERT_EQ(ota["runs"].size(), kSlugs.size());
  ASSERT_EQ(n2n["runs"].size(), kSlugs.size());
  for (std::size_t i = 0; i < kSlugs.size(); ++i) {
    SCOPED_TRACE(kSlugs[i]);
    const auto& o = ota["runs"][i];
    const auto& n = n2n["runs"][i];
    EXPECT_EQ(o["protocol"], "ota");
    EXPECT_EQ(n["protocol"], "node_to_node");
    EXPECT_EQ(o["transmissions"], n["transmissions"]);
    const int rounds = n["rounds"].get<int>();
    EXPECT_EQ(n["transmissions"]["ota"].get<int>(), 3 * rounds);
    EXPECT_EQ(n["transmissions"]["node_to_node"].get<int>(), 2 * n["active_links"].get<int>());
    EXPECT_GT(n["transmissions"]["node_to_node"].get<int>(), 0);
    const auto& ob = o["dds_traffic"]["by_topic"];
    const auto& nb = n["dds_traffic"]["by_topic"];
    EXPECT_TRUE(ob.contains("otaform/aggregate")) << ob.dump();
    EXPECT_FALSE(ob.contains("otaform/link")) << ob.dump();
    ASSERT_TRUE(nb.contains("otaform/link")) << nb.dump();
    EXPECT_FALSE(nb.contains("otaform/aggregate")) << nb.dump();
    // One sample per active link plus each receiver's own (self-loop) message, per round.
    EXPECT_GE(nb["otaform/link"]["samples"].get<int>(), n["active_links"].get<int>());
  }
}

// --- 3./4. handshake refusals ---------------------------------------------------------------

struct HandPlaced {
  std::vector<std::unique_ptr<Child>> others;
  void start_agent(const std::string& file, int id, int domain, const fs::path& dir) {
    others.push_back(std::make_unique<Child>(
        std::vector<std::string>{kBin + "/otaform-agent", "--scenario", scenario(file), "--id",
                                 std::to_string(id), "--domain", std::to_string(domain),
                                 "--transport", "shm"},
        dir / ("agent-" + std::to_string(id) + ".log")));
  }
  void start_channel(const std::string& file, int domain, const fs::path& dir) {
    others.push_back(std::make_unique<Child>(
        std::vector<std::string>{kBin + "/otaform-channel", "--scenario", scenario(file),
                                 "--domain", std::to_string(domain), "--transport", "shm"},
        dir / "channel.log"));
  }
};

std::unique_ptr<Child> start_orchestrator(const std::string& file, int domain, double timeout_s,
                                          const fs::path& dir) {
  return std::make_unique<Child>(
      std::vector<std::string>{kBin + "/otaform-orchestrator", "--scenario", scenario(file),
                               "--out", (dir / "out").string(), "--domain", std::to_string(domain),
                               "--transport", "shm", "--discovery-timeout",
                               std::to_string(timeout_s), "--no-plots", "--no-progress"},
      dir / "orchestrator.log");
}

TEST(RuntimeHandshake, ScenarioHashMismatchRefused) {
  constexpr int kDomain = 143;
  constexpr double kTimeout = 5;
  TempDir dir("hash");
  HandPlaced rest;
  // runtime_short_b.json: the same 4 agents, agent 2's kp changed from 1 to 1.25.
  for (int id = 0; id < 4; ++id) rest.start_agent("runtime_short_b.json", id, kDomain, dir.path());
  rest.start_channel("runtime_short_b.json", kDomain, dir.path());
  const auto start = Clock::now();
  auto orchestrator = start_orchestrator("runtime_short.json", kDomain, kTimeout, dir.path());
  const int rc = orchestrator->wait(milliseconds(static_cast<int>(kTimeout * 1000) + 4000));
  const auto elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  const std::string out = orchestrator->output();
  EXPECT_EQ(rc, 3) << out;
  EXPECT_LT(elapsed, kTimeout + 3) << out;
  EXPECT_NE(out.find("hash"), std::string::npos) << out;
  for (const std::string name : {"agent-0", "agent-1", "agent-2", "agent-3", "channel"}) {
    EXPECT_NE(out.find(name), std::string::npos) << "names " << name << ":\n" << out;
  }
  rest.others.clear();  // SIGKILL the hand-placed processes
  EXPECT_TRUE(wait_no_leftovers(-1, kDomain, milliseconds(2000)).empty());
}

TEST(RuntimeHandshake, MissingAgentRefused) {
  constexpr int kDomain = 144;
  constexpr double kTimeout = 3;
  TempDir dir("missing");
  HandPlaced rest;
  for (int id : {0, 1, 3}) rest.start_agent("runtime_short.json", id, kDomain, dir.path());
  rest.start_channel("runtime_short.json", kDomain, dir.path());
  const auto start = Clock::now();
  auto orchestrator = start_orchestrator("runtime_short.json", kDomain, kTimeout, dir.path());
  const int rc = orchestrator->wait(milliseconds(12000));
  const auto elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  const std::string out = orchestrator->output();
  EXPECT_EQ(rc, 3) << out;
  EXPECT_GE(elapsed, kTimeout - 0.5) << out;
  EXPECT_LT(elapsed, 8.0) << out;
  EXPECT_NE(out.find("agent-2"), std::string::npos) << out;
  rest.others.clear();
  EXPECT_TRUE(wait_no_leftovers(-1, kDomain, milliseconds(2000)).empty());
}

// --- 5. the launcher leaves nothing behind --------------------------------------------------

/// The Fast DDS files in /dev/shm of the deployment whose processes `footprint` watched (and the
/// port files of its domain), written since `since`, that no live process holds: what it left
/// behind. Other tests' deployments, running or crashing beside it, are not in its footprint.
std::string abandoned_shm(const otaform::deploy::ShmFootprint& footprint,
                          fs::file_time_type since) {
  std::string text;
  for (const auto& f : otaform::deploy::abandoned_shm_files(footprint, since)) {
    text += f.string() + "\n";
  }
  return text;
}

TEST(RuntimeLauncher, NothingLeftAfterSuccess) {
  constexpr int kDomain = 145;
  const auto since = fs::file_time_type::clock::now();
  TempDir dir("success");
  Child launcher(common_run_args("runtime_short.json", dir.path() / "out", kDomain),
                 dir.path() / "launcher.log");
  std::set<pid_t> seen;
  otaform::deploy::ShmFootprint footprint(kDomain);
  const auto deadline = Clock::now() + milliseconds(20000);
  while (launcher.running() && Clock::now() < deadline) {
    for (const auto& p : children_of(launcher.pid())) {
      seen.insert(p.pid);
      footprint.observe(p.pid);
    }
    std::this_thread::sleep_for(milliseconds(20));
  }
  const pid_t pid = launcher.pid();
  EXPECT_EQ(launcher.wait(milliseconds(1000)), 0) << launcher.output();
  const auto left = wait_no_leftovers(pid, kDomain, milliseconds(1000));
  EXPECT_TRUE(left.empty()) << describe(left);
  EXPECT_TRUE(still_alive(seen).empty());
  EXPECT_FALSE(footprint.observed().empty()) << "the deployment was never seen holding a file";
  EXPECT_EQ(abandoned_shm(footprint, since), "");
}

/// The long-horizon scenario under `otaform run` with all 6 children seen and rounds flowing.
struct LongRun {
  Child launcher;
  std::vector<ProcInfo> kids;
  std::set<pid_t> seen;
  fs::path rounds;
  otaform::deploy::ShmFootprint footprint;  ///< what the kids hold in /dev/shm once rounds flow

  LongRun(const TempDir& dir, int domain, const std::string& transport = "shm")
      : launcher(common_run_args("runtime_long.json", dir.path() / "out", domain, transport),
                 dir.path() / "launcher.log", {}, ProcessGroup::kOwn),
        kids(wait_children(launcher.pid(), 6, milliseconds(5000))),
        rounds(dir.path() / "out" / "default" / "rounds.csv"),
        footprint(domain) {
    for (const auto& p : kids) seen.insert(p.pid);
    const auto started = Clock::now() + milliseconds(8000);
    while (Clock::now() < started && (!fs::exists(rounds) || fs::file_size(rounds) < 2000)) {
      std::this_thread::sleep_for(milliseconds(50));
    }
    for (const auto& p : kids) footprint.observe(p.pid);
  }
};

/// DIR/summary.json of a deployment that did not finish says so: its status, the process and
/// reason, the run that broke off with its last complete instant (a row of its rounds.csv); the
/// resolved scenario is on disk and `otaform analyze` works on what was recorded.
void expect_failure_record(const fs::path& out, const std::string& status,
                           const std::string& process, const std::string& reason) {
  const nlohmann::json summary = read_json(out / "summary.json");
  EXPECT_EQ(summary.value("status", ""), status) << summary.dump(2);
  const nlohmann::json failure = summary.value("failure", nlohmann::json::object());
  EXPECT_EQ(failure.value("process", ""), process) << summary.dump(2);
  EXPECT_NE(failure.value("reason", "").find(reason), std::string::npos) << summary.dump(2);
  ASSERT_EQ(failure.value("run", ""), "default") << summary.dump(2);
  const int last = failure.value("last_instant", -1);
  EXPECT_GE(last, 1) << summary.dump(2);
  const auto rows = read_csv(out / "default" / "rounds.csv");
  ASSERT_GE(rows.size(), 2u);
  EXPECT_GE(std::stoi(rows.back().front()), last) << "last_instant is not a recorded row";
  EXPECT_TRUE(fs::exists(out / "scenario.json"));
  Child analyze({kBin + "/otaform", "analyze", out.string(), "--no-plots"}, out.string() + ".an");
  EXPECT_EQ(analyze.wait(milliseconds(30000)), 0) << analyze.output();
}

/// After the launcher of `run` exited: no process of it is left, and no shared-memory file.
void expect_nothing_left(LongRun& run, int domain, fs::file_time_type since) {
  const auto left = wait_no_leftovers(run.launcher.pid(), domain, milliseconds(1000));
  EXPECT_TRUE(left.empty()) << describe(left);
  EXPECT_TRUE(still_alive(run.seen).empty());
  EXPECT_FALSE(run.footprint.observed().empty()) << "the deployment was never seen holding a file";
  EXPECT_EQ(abandoned_shm(run.footprint, since), "");
}

/// The pid of agent 1 of `run`.
pid_t agent_one(const LongRun& run) {
  for (const auto& p : run.kids) {
    for (std::size_t i = 0; i + 1 < p.argv.size(); ++i) {
      if (p.argv[i] == "--id" && p.argv[i + 1] == "1") return p.pid;
    }
  }
  return -1;
}

/// After agent 1 of `run` was killed with SIGKILL: the launcher failed, naming agent 1, left
/// nothing behind, and every other process ended by itself (no signal: none was killed after
/// ignoring SIGTERM, none aborted).
void expect_agent_one_killed(LongRun& run, const TempDir& dir, int domain,
                             fs::file_time_type since) {
  Child& launcher = run.launcher;
  const int rc = launcher.wait(milliseconds(15000));
  EXPECT_NE(rc, 0) << launcher.output();
  EXPECT_NE(rc, -1) << "launcher did not exit after a child was killed\n" << launcher.output();
  // The killed agent could not leave the domain: the launcher removed its segments.
  expect_nothing_left(run, domain, since);
  EXPECT_NE(launcher.output().find("shared-memory file(s) left in /dev/shm"), std::string::npos)
      << launcher.output();
  EXPECT_EQ(launcher.output().find("ignored SIGTERM"), std::string::npos) << launcher.output();
  expect_failure_record(dir.path() / "out", "failed", "agent-1", "was killed by signal 9");
  // The launcher's record of its processes says how each ended.
  const auto processes = read_json(dir.path() / "out" / "processes.json")["processes"];
  ASSERT_EQ(processes.size(), 6U) << processes.dump();
  for (const auto& p : processes) {
    if (p["name"] == "agent-1") {
      EXPECT_EQ(p.value("signal", 0), SIGKILL) << p.dump();
      EXPECT_EQ(p["exit_code"], 128 + SIGKILL) << p.dump();
    } else {
      EXPECT_FALSE(p.contains("signal")) << p.dump() << launcher.output();
    }
  }
}

/// The long run on `domain`; once rounds flow, `kill_it` kills agent 1 (given its pid and the
/// test's directory); then expect_agent_one_killed.
void kill_agent_one(int domain, const std::string& name,
                    const std::function<void(pid_t, const TempDir&)>& kill_it) {
  const auto since = fs::file_time_type::clock::now();
  TempDir dir(name);
  LongRun run(dir, domain);
  ASSERT_EQ(run.kids.size(), 6u) << describe(run.kids) << run.launcher.output();
  const pid_t victim = agent_one(run);
  ASSERT_GT(victim, 0) << describe(run.kids);
  ASSERT_NO_FATAL_FAILURE(kill_it(victim, dir));
  expect_agent_one_killed(run, dir, domain, since);
}

TEST(RuntimeLauncher, NothingLeftAfterAgentKilled) {
  kill_agent_one(146, "killed",
                 [](pid_t victim, const TempDir&) { ASSERT_EQ(::kill(victim, SIGKILL), 0); });
}

/// Over shm, an agent killed while it holds a lock of Fast DDS's shared-memory transport (a
/// process-shared mutex of a port) leaves it locked for good: every send to that port then
/// blocks a second and fails, and Fast DDS 2.9's periodic heartbeat lets the exception out of its
/// event thread. Killed at such an instant on purpose (gdb stops the agent in
/// pthread_mutex_unlock of a process-shared mutex, i.e. while it holds one): the orchestrator and
/// the channel must still end by themselves (the terminate handler, the stop deadline) and the
/// record must name the killed agent. A kill -9 at a random instant hits this 1 time in 15–50.
TEST(RuntimeLauncher, AnAgentKilledHoldingAShmLockIsStillTheNamedFailure) {
  if (std::ifstream scope("/proc/sys/kernel/yama/ptrace_scope"); scope) {
    int level = 0;
    scope >> level;
    if (level >= 3) GTEST_SKIP() << "ptrace is disabled on this machine (yama ptrace_scope 3)";
  }
  ASSERT_EQ(std::system("command -v gdb >/dev/null"), 0) << "gdb (tools/setup.sh installs it)";
  kill_agent_one(151, "killed_holding_lock", [](pid_t victim, const TempDir& dir) {
  // glibc's pthread_mutex_t: __kind is the fifth int, PTHREAD_MUTEX_PSHARED_BIT is 128; the
  // mutex is the first argument.
#if defined(__aarch64__)
    const std::string mutex = "$x0";
#else
    const std::string mutex = "$rdi";
#endif
    Child gdb({"/usr/bin/gdb", "-p", std::to_string(victim), "-batch", "-ex", "set pagination off",
               "-ex", "break pthread_mutex_unlock if ((((int*)" + mutex + ")[4]) & 128)", "-ex",
               "continue", "-ex", "bt 6", "-ex", "shell kill -9 " + std::to_string(victim)},
              dir.path() / "gdb.log");
    EXPECT_EQ(gdb.wait(milliseconds(20000)), 0) << gdb.output();
    ASSERT_NE(gdb.output().find("hit Breakpoint 1"), std::string::npos) << gdb.output();
  });
}

/// A kill -9 of the orchestrator: the launcher exits 1 and records it in summary.json, with the
/// run that broke off read back from its CSVs, so that `otaform analyze` covers what was recorded.
TEST(RuntimeLauncher, AKilledOrchestratorIsRecordedAndExitsOne) {
  constexpr int kDomain = 192;
  const auto since = fs::file_time_type::clock::now();
  TempDir dir("orchestrator_killed");
  LongRun run(dir, kDomain);
  Child& launcher = run.launcher;
  ASSERT_EQ(run.kids.size(), 6u) << describe(run.kids) << launcher.output();
  pid_t orchestrator = -1;
  for (const auto& p : run.kids) {
    if (p.argv[0].find("otaform-orchestrator") != std::string::npos) orchestrator = p.pid;
  }
  ASSERT_GT(orchestrator, 0) << describe(run.kids);
  ASSERT_EQ(::kill(orchestrator, SIGKILL), 0);
  const int rc = launcher.wait(milliseconds(15000));
  EXPECT_EQ(rc, 1) << launcher.output();
  EXPECT_NE(launcher.output().find("the orchestrator (pid " + std::to_string(orchestrator) +
                                   ") was killed by signal 9"),
            std::string::npos)
      << launcher.output();
  expect_nothing_left(run, kDomain, since);
  expect_failure_record(dir.path() / "out", "failed", "orchestrator", "was killed by signal 9");
  // The orchestrator had no word: the launcher entered the run it broke off, read back from its
  // CSVs (cut back to the last instant of rounds.csv), and the analysis above covered it.
  const fs::path out = dir.path() / "out";
  const nlohmann::json summary = read_json(out / "summary.json");
  const int last = summary["failure"].value("last_instant", -1);
  ASSERT_EQ(summary["runs"].size(), 1u) << summary.dump(2);
  const nlohmann::json& entry = summary["runs"][0];
  EXPECT_EQ(entry.value("slug", ""), "default") << entry.dump(2);
  EXPECT_EQ(entry.value("status", ""), "incomplete") << entry.dump(2);
  EXPECT_EQ(entry.value("last_instant", -2), last) << entry.dump(2);
  EXPECT_EQ(entry.value("rounds", -1), last + 1) << "every instant before t_K is a round";
  const auto rounds = read_csv(out / "default" / "rounds.csv");
  EXPECT_DOUBLE_EQ(entry.value("horizon", -1.0), std::stod(rounds.back().at(1)))
      << "an incomplete run's horizon is the time of its last instant";
  for (const char* name : {"rounds.csv", "agents.csv", "weights.csv"}) {
    const std::string text = read_text(out / "default" / name);
    ASSERT_FALSE(text.empty()) << name;
    EXPECT_EQ(text.back(), '\n') << name << " ends in the middle of a row";
    EXPECT_EQ(read_csv(out / "default" / name).back().front(), std::to_string(last)) << name;
  }
  EXPECT_TRUE(entry.contains("theory")) << "otaform analyze skipped the run: " << entry.dump(2);
  EXPECT_GE(read_csv(out / "default" / "theory.csv").size(), 2u);
}

TEST(RuntimeLauncher, NothingLeftAfterSigint) {
  constexpr int kDomain = 147;
  const auto since = fs::file_time_type::clock::now();
  TempDir dir("sigint");
  LongRun run(dir, kDomain);
  Child& launcher = run.launcher;
  ASSERT_EQ(run.kids.size(), 6u) << describe(run.kids) << launcher.output();
  EXPECT_TRUE(fs::exists(run.rounds)) << "run never started\n" << launcher.output();
  ASSERT_EQ(::kill(launcher.pid(), SIGINT), 0);
  const int rc = launcher.wait(milliseconds(10000));
  EXPECT_EQ(rc, 130) << launcher.output();
  expect_nothing_left(run, kDomain, since);
  expect_failure_record(dir.path() / "out", "interrupted", "otaform run",
                        "interrupted by signal 2");
}

TEST(RuntimeLauncher, NothingLeftAfterSigterm) {
  constexpr int kDomain = 224;
  const auto since = fs::file_time_type::clock::now();
  TempDir dir("sigterm");
  LongRun run(dir, kDomain);
  Child& launcher = run.launcher;
  ASSERT_EQ(run.kids.size(), 6u) << describe(run.kids) << launcher.output();
  EXPECT_TRUE(fs::exists(run.rounds)) << "run never started\n" << launcher.output();
  ASSERT_EQ(::kill(launcher.pid(), SIGTERM), 0);
  const int rc = launcher.wait(milliseconds(10000));
  EXPECT_EQ(rc, 130) << launcher.output();
  expect_nothing_left(run, kDomain, since);
  expect_failure_record(dir.path() / "out", "interrupted", "otaform run",
                        "interrupted by signal 15");
}

/// `command` with $FASTRTPS_DEFAULT_PROFILES_FILE = `profiles`: refused before anything starts
/// (exit 64, in well under the discovery timeout) with a message naming the variable, the file
/// and `why`, and nothing written.
void expect_profiles_refused(std::vector<std::string> command, const fs::path& profiles,
                             const std::string& why, const fs::path& out) {
  SCOPED_TRACE(profiles.string());
  const auto start = Clock::now();
  Child child(std::move(command), out.string() + ".log",
              {"FASTRTPS_DEFAULT_PROFILES_FILE=" + profiles.string()});
  EXPECT_EQ(child.wait(milliseconds(8000)), 64) << child.output();
  EXPECT_LT(Clock::now() - start, milliseconds(5000));
  EXPECT_NE(child.output().find("FASTRTPS_DEFAULT_PROFILES_FILE = '" + profiles.string() +
                                "', expected a Fast DDS XML profiles file (" + why),
            std::string::npos)
      << child.output();
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

TEST(ProfilesFile, AFifoADeviceOrBrokenXmlIsRefusedBeforeAnythingStarts) {
  // A FIFO hung every process of the run with no record; a malformed file or /dev/zero was
  // ignored in silence (the run took Fast DDS's defaults).
  TempDir dir("profiles");
  const fs::path fifo = dir.path() / "profiles.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path broken = dir.path() / "broken.xml";
  std::ofstream(broken) << "<?xml version=\"1.0\"?>\n<profiles>\n  <participant>\n</profiles>\n";
  const fs::path stranger = dir.path() / "stranger.xml";
  std::ofstream(stranger) << "<settings><participant/></settings>\n";
  const fs::path nonsense = dir.path() / "nonsense.xml";
  std::ofstream(nonsense) << "<profiles><participant profile_name=\"p\"><rtps><nonsense/></rtps>"
                             "</participant></profiles>\n";
  const fs::path out = dir.path() / "out";
  const auto run = common_run_args("runtime_short.json", out, 228);
  expect_profiles_refused(run, fifo, "expected a regular file", out);
  expect_profiles_refused(run, "/dev/zero", "expected a regular file", out);
  expect_profiles_refused(run, broken, "line 3:", out);
  expect_profiles_refused(run, stranger, "root element <settings>", out);
  expect_profiles_refused(run, nonsense, "Fast DDS refused its content", out);
  // A process started by hand, and `otaform inject`, check it the same way.
  expect_profiles_refused({kBin + "/otaform-agent", "--scenario", scenario("runtime_short.json"),
                           "--id", "0", "--domain", "228"},
                          fifo, "expected a regular file", out);
  expect_profiles_refused({kBin + "/otaform", "inject", R"({"leave": [1]})", "--domain", "228"},
                          broken, "line 3:", out);
}

TEST(ProfilesFile, AValidProfilesFileIsTakenAndTheRunEqualsTheSimulator) {
  TempDir dir("profiles_valid");
  const fs::path profiles = dir.path() / "profiles.xml";
  std::ofstream(profiles) << R"(<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/ns/fastdds/profiles">
  <participant profile_name="user" is_default_profile="true">
    <rtps><builtin><discovery_config><leaseDuration><sec>20</sec></leaseDuration>
    </discovery_config></builtin></rtps>
  </participant>
</profiles>
)";
  const fs::path out = dir.path() / "run";
  Child run(common_run_args("runtime_short.json", out, 229), out.string() + ".log",
            {"FASTRTPS_DEFAULT_PROFILES_FILE=" + profiles.string()});
  ASSERT_EQ(run.wait(milliseconds(30000)), 0) << run.output();
  std::string log;
  ASSERT_EQ(run_sim("runtime_short.json", dir.path() / "sim", &log), 0) << log;
  expect_same_agents(dir.path() / "sim", out, {"fixed", "random"});
}

/// `otaform sim` of runtime_long.json (10^6 rounds) stopped by `sig` once rows are on disk
/// records the interruption as `otaform run` does: exit 130, summary.json "interrupted" naming
/// the signal, the broken-off run entered with its last instant, and the reserve given back.
void expect_sim_interrupted_by(int sig) {
  TempDir dir("sim_signal_" + std::to_string(sig));
  const fs::path out = dir.path() / "out";
  Child sim({kBin + "/otaform", "sim", kScenarios + "/runtime_long.json", "--out", out.string(),
             "--no-plots"},
            dir.path() / "sim.log");
  ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 50, sim)) << sim.output();
  ASSERT_EQ(::kill(sim.pid(), sig), 0);
  EXPECT_EQ(sim.wait(milliseconds(10000)), 130) << sim.output();
  expect_failure_record(out, "interrupted", "otaform sim",
                        "interrupted by signal " + std::to_string(sig));
  const nlohmann::json summary = read_json(out / "summary.json");
  ASSERT_EQ(summary["runs"].size(), 1u) << summary.dump(2);
  EXPECT_EQ(summary["runs"][0].value("status", ""), "incomplete");
  EXPECT_EQ(summary["runs"][0].value("last_instant", -2), summary["failure"]["last_instant"]);
  EXPECT_FALSE(fs::exists(out / ".otaform.reserve")) << "the reserve was left behind";
}

TEST(SimInterrupted, BySigintItIsRecordedAsRunRecordsIt) { expect_sim_interrupted_by(SIGINT); }
TEST(SimInterrupted, BySigtermItIsRecordedAsRunRecordsIt) { expect_sim_interrupted_by(SIGTERM); }

/// A deployment killed whole (launcher and processes at once: kill -9 of its process group)
/// leaves its domain's shared-memory ports behind with nobody to remove them or hold them. The
/// next deployment on the domain removes them before it starts (else its processes could take
/// the dead discovery port for theirs: the third run after such a kill failed its discovery, 2 of
/// 2 times) and runs as the simulator does.
TEST(RuntimeLauncher, ADomainLeftByADeploymentKilledWholeIsCleanForTheNext) {
  constexpr int kDomain = 223;
  TempDir dir("killed_whole");
  {
    LongRun run(dir, kDomain);
    ASSERT_EQ(run.kids.size(), 6u) << describe(run.kids) << run.launcher.output();
    ASSERT_EQ(::kill(-run.launcher.pid(), SIGKILL), 0);
    run.launcher.wait(milliseconds(5000));
    const auto left = wait_no_leftovers(run.launcher.pid(), kDomain, milliseconds(3000));
    ASSERT_TRUE(left.empty()) << describe(left);
  }
  const fs::path port =
      fs::path("/dev/shm") / ("fastrtps_port" + std::to_string(7400 + 250 * kDomain));
  ASSERT_TRUE(fs::exists(port)) << "the killed deployment left no port";
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE("run " + std::to_string(k) + " after the kill");
    const fs::path out = dir.path() / ("after" + std::to_string(k));
    // The launcher removes the stale ports before it starts (its log says so). Not asserted
    // here: any other system test executable that ends meanwhile removes every Fast DDS file
    // nobody holds (shm_leftovers.cc) and may get there first under ctest -j2; the removal itself
    // is ShmCleanup.BeforeAStartEveryPortFileOfTheDomainNoProcessHoldsGoesHoweverOld.
    Child next(common_run_args("runtime_short.json", out, kDomain), out.string() + ".log");
    ASSERT_EQ(next.wait(milliseconds(60000)), 0) << next.output();
    const fs::path sim = dir.path() / ("sim" + std::to_string(k));
    std::string sim_output;
    ASSERT_EQ(run_sim("runtime_short.json", sim, &sim_output), 0) << sim_output;
    expect_same_agents(sim, out, kSlugs);
  }
}

// --- bad scenario ---------------------------------------------------------------------------

TEST(RuntimeLauncher, BadScenarioExits2WithoutStartingProcesses) {
  constexpr int kDomain = 148;
  TempDir dir("bad");
  // runtime_invalid.json: agent 3's kappa = 1.5.
  Child launcher(common_run_args("runtime_invalid.json", dir.path() / "out", kDomain),
                 dir.path() / "launcher.log");
  bool child_seen = false;
  const auto deadline = Clock::now() + milliseconds(5000);
  while (launcher.running() && Clock::now() < deadline) {
    if (!children_of(launcher.pid()).empty()) child_seen = true;
    std::this_thread::sleep_for(milliseconds(5));
  }
  const int rc = launcher.wait(milliseconds(1000));
  const std::string out = launcher.output();
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("base.agents[3].dynamics.kappa"), std::string::npos) << out;
  EXPECT_FALSE(child_seen);
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "logs"));
  EXPECT_TRUE(wait_no_leftovers(launcher.pid(), kDomain, milliseconds(200)).empty());
}

// --- bad command lines and environments -----------------------------------------------------

constexpr int kExitUsage = 64;  // runtime/exit_codes.h

/// Runs `args` with `env` to completion while watching for children: its exit code and output,
/// and whether it ever had a child process.
struct Refusal {
  int code = 0;
  std::string output;
  bool child_seen = false;
};
Refusal refused(std::vector<std::string> args, const fs::path& log,
                const std::vector<std::string>& env = {}) {
  Child child(std::move(args), log, env);
  Refusal r;
  const auto deadline = Clock::now() + milliseconds(10000);
  while (child.running() && Clock::now() < deadline) {
    if (!children_of(child.pid()).empty()) r.child_seen = true;
    std::this_thread::sleep_for(milliseconds(5));
  }
  r.code = child.wait(milliseconds(1000));
  r.output = child.output();
  return r;
}

TEST(RuntimeLauncher, BadDomainEnvironmentRefusedBeforeAnyProcessStarts) {
  TempDir dir("domain_env");
  for (const std::string value : {"abc", "500", "-1", "4294967297"}) {
    SCOPED_TRACE("OTAFORM_DOMAIN=" + value);
    const fs::path out = dir.path() / ("out_" + value);
    // No --domain: the launcher takes $OTAFORM_DOMAIN.
    const Refusal r = refused({kBin + "/otaform", "run", scenario("runtime_short.json"), "--out",
                               out.string(), "--transport", "shm", "--no-plots"},
                              out.string() + ".log", {"OTAFORM_DOMAIN=" + value});
    EXPECT_EQ(r.code, kExitUsage) << r.output;
    EXPECT_NE(
        r.output.find("OTAFORM_DOMAIN = '" + value + "', expected an integer 0 <= domain <= 232"),
        std::string::npos)
        << r.output;
    EXPECT_FALSE(r.child_seen) << r.output;
    EXPECT_FALSE(fs::exists(out / "logs")) << "the launcher started";
    EXPECT_FALSE(fs::exists(out / "deployment.json"));
  }
  // --domain wins over the environment, which is then not read: the run goes ahead.
  const fs::path out = dir.path() / "given";
  auto args = common_run_args("runtime_short.json", out, 191);
  const Refusal ok = refused(args, out.string() + ".log", {"OTAFORM_DOMAIN=abc"});
  EXPECT_EQ(ok.code, 0) << ok.output;
}

TEST(RuntimeLauncher, EveryEntryPointRefusesABadDomainEnvironment) {
  TempDir dir("domain_env_all");
  const std::string file = scenario("runtime_short.json");
  const std::string out = (dir.path() / "out").string();
  const std::vector<std::vector<std::string>> commands = {
      {kBin + "/otaform", "host", file, "--roles", "channel", "--transport", "shm", "--out", out},
      {kBin + "/otaform", "inject", R"({"coefficients": {"kind": "rayleigh"}})", "--timeout", "1"},
      {kBin + "/otaform-agent", "--scenario", file, "--id", "0", "--transport", "shm"},
      {kBin + "/otaform-channel", "--scenario", file, "--transport", "shm"},
      {kBin + "/otaform-orchestrator", "--scenario", file, "--out", out, "--transport", "shm"},
  };
  int index = 0;
  for (const auto& command : commands) {
    SCOPED_TRACE(command[0] + " " + command[1]);
    const Refusal r =
        refused(command, dir.path() / (std::to_string(index++) + ".log"), {"OTAFORM_DOMAIN=500"});
    EXPECT_EQ(r.code, kExitUsage) << r.output;
    EXPECT_NE(r.output.find("OTAFORM_DOMAIN = '500', expected an integer 0 <= domain <= 232"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(r.child_seen) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "logs"));
}

TEST(RuntimeLauncher, BadOptionsExitWithTheUsageCode) {
  TempDir dir("usage");
  const std::string file = scenario("runtime_short.json");
  const fs::path security = dir.path() / "sec";  // an existing directory is all --security needs
  fs::create_directories(security);
  const std::string many = (dir.path() / "many.json").string();  // 250 agents: 252 processes
  std::ofstream(many) << R"({"name": "many", "base": {"timing": {"T": 0.1, "horizon": 0.2},
      "agents": {"count": 250, "formation": {"polygon": {"radius": 2}},
                 "initial_position": {"uniform_box": {"x": [-4, 4], "y": [-4, 4]}},
                 "dynamics": {"model": "single_integrator"}}}})";
  struct Case {
    std::vector<std::string> args;
    int code;
    std::string message = {};  ///< in the output, when given
  };
  const std::vector<Case> cases = {
      {{kBin + "/otaform", "run", file, "--seed", "-1"}, kExitUsage},
      {{kBin + "/otaform", "run", file, "--domain", "233"}, kExitUsage},
      {{kBin + "/otaform", "no-such-command"}, kExitUsage},
      {{kBin + "/otaform", "inject"}, kExitUsage},  // no event
      {{kBin + "/otaform-channel", "--scenario", file, "--transport", "carrier-pigeon"},
       kExitUsage},
      {{kBin + "/otaform-orchestrator", "--scenario", file, "--out", (dir.path() / "o").string(),
        "--real-time-factor", "-1"},
       kExitUsage},
      // Checked once, where the option is read: not by the orchestrator after 8 processes started.
      {{kBin + "/otaform", "run", file, "--round-timeout", "1e-9"}, kExitUsage},
      {{kBin + "/otaform", "run", file, "--discovery-timeout", "1e308"}, kExitUsage},
      {{kBin + "/otaform", "run", file, "--real-time-factor", "1e-300"}, kExitUsage},
      {{kBin + "/otaform", "host", file, "--roles", "channel", "--domain", "3", "--round-timeout",
        "0"},
       kExitUsage},
      {{kBin + "/otaform", "inject", "--domain", "3", "--timeout", "1e308", "{}"}, kExitUsage},
      // Several agents in one process: not under DDS Security (one identity per agent).
      {{kBin + "/otaform", "run", file, "--agents-per-process", "2", "--security",
        security.string()},
       kExitUsage,
       "--agents-per-process = 2 with DDS Security (" + security.string() +
           "): each agent authenticates as its own identity agent-<i>"},
      {{kBin + "/otaform", "host", file, "--roles", "agents=0-3", "--domain", "3",
        "--agents-per-process", "4", "--security", security.string()},
       kExitUsage,
       "expected --agents-per-process 1 under --security"},
      {{kBin + "/otaform-agent", "--scenario", file, "--ids", "0-1", "--security",
        security.string()},
       kExitUsage,
       "--ids = 0-1 with DDS Security (" + security.string() + ")"},
      {{kBin + "/otaform-agent", "--scenario", file, "--ids", "3-1"},
       kExitUsage,
       "--ids = '3-1': range '3-1' is empty, expected FIRST-LAST with FIRST <= LAST"},
      {{kBin + "/otaform-agent", "--scenario", file, "--id", "1", "--ids", "0-1"},
       kExitUsage,
       "excludes"},
      {{kBin + "/otaform-agent", "--scenario", file}, kExitUsage, "--id or --ids is required"},
      {{kBin + "/otaform", "run", file, "--agents-per-process", "0"},
       kExitUsage,
       "--agents-per-process"},
      {{kBin + "/otaform", "run", file, "--start-gap", "-1"}, kExitUsage, "--start-gap"},
      // More processes than one launcher starts: refused with the options, before any starts.
      {{kBin + "/otaform", "run", many},
       kExitUsage,
       "otaform run: 252 processes on this host, expected at most 200"},
      {{kBin + "/otaform", "host", many, "--roles", "agents=0-249", "--domain", "3"},
       kExitUsage,
       "otaform host: 250 processes on this host, expected at most 200"},
      {{kBin + "/otaform", "host", file, "--roles", "channel", "--domain", "3", "--start-gap",
        "10001"},
       kExitUsage,
       "--start-gap"},
      {{kBin + "/otaform", "--help"}, 0},
      {{kBin + "/otaform", "run", "--help"}, 0},
      {{kBin + "/otaform-agent", "--help"}, 0},
  };
  int index = 0;
  for (const auto& c : cases) {
    std::string line;
    for (const auto& a : c.args) line += " " + a;
    SCOPED_TRACE(line);
    const Refusal r = refused(c.args, dir.path() / (std::to_string(index++) + ".log"));
    EXPECT_EQ(r.code, c.code) << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
    EXPECT_FALSE(r.child_seen) << r.output;
  }
}

TEST(RuntimeLauncher, SeveralAgentsPerProcessUnderTheSecurityOfTheEnvironmentAreRefused) {
  TempDir dir("per_process_env");
  const fs::path security = dir.path() / "sec";  // an existing directory is all the check needs
  fs::create_directories(security);
  // $OTAFORM_SECURITY_DIR: the processes would authenticate with it.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{kBin + "/otaform-agent", "--scenario",
                                 scenario("runtime_short.json"), "--ids", "0-3"},
        std::vector<std::string>{kBin + "/otaform", "run", scenario("runtime_short.json"),
                                 "--agents-per-process", "4"}}) {
    const Refusal r = refused(args, dir.path() / (args.front().substr(kBin.size() + 1) + ".log"),
                              {"OTAFORM_SECURITY_DIR=" + security.string()});
    EXPECT_EQ(r.code, kExitUsage) << r.output;
    EXPECT_NE(r.output.find("with DDS Security (" + security.string() + ")"), std::string::npos)
        << r.output;
    EXPECT_FALSE(r.child_seen) << r.output;
  }
}

TEST(RuntimeLauncher, ANameThatWouldLeaveOutIsRefusedBeforeAnythingIsWritten) {
  TempDir dir("name");
  nlohmann::json doc = nlohmann::json::parse(read_text(scenario("runtime_short.json")));
  for (const std::string name : {"../../escaped", "/tmp/otaform-absolute-name", "a b"}) {
    SCOPED_TRACE(name);
    doc["name"] = name;
    const fs::path file = dir.path() / "named.json";
    std::ofstream(file) << doc.dump();
    const fs::path cwd = dir.path() / "cwd";
    fs::create_directories(cwd);
    for (const char* command : {"sim", "run"}) {
      const std::string line = "cd '" + cwd.string() + "' && '" + kBin + "/otaform' " + command +
                               " '" + file.string() + "' --no-plots";
      Child child({"/bin/sh", "-c", line}, dir.path() / "name.log");
      EXPECT_EQ(child.wait(milliseconds(20000)), 2) << child.output();
      EXPECT_NE(child.output().find("to name the default output folder out/<name>"),
                std::string::npos)
          << child.output();
      EXPECT_TRUE(fs::is_empty(cwd)) << "something was written";
    }
  }
  EXPECT_FALSE(fs::exists("/tmp/otaform-absolute-name"));
  EXPECT_FALSE(fs::exists(dir.path() / "escaped"));
}

// --- a stalled round ------------------------------------------------------------------------

TEST(RuntimeLauncher, StalledRoundNamesTheStoppedAgent) {
  constexpr int kDomain = 190;
  TempDir dir("stopped");
  // Over UDP: a process stopped while it holds a lock of Fast DDS's shared-memory transport makes
  // the others' sends to it throw "Interprocess mutex timeout" a second later (a timeout compiled
  // into Fast DDS 2.9), and once here the orchestrator aborted on it instead of naming the stall
  // (1 of about 50 suite runs; docs/limits.md). A stopped process holds no socket of another.
  LongRun run(dir, kDomain, "udp_loopback");
  Child& launcher = run.launcher;
  ASSERT_EQ(run.kids.size(), 6u) << describe(run.kids) << launcher.output();
  ASSERT_TRUE(fs::exists(run.rounds)) << "run never started\n" << launcher.output();
  const pid_t victim = agent_one(run);
  ASSERT_GT(victim, 0) << describe(run.kids);
  // Stopped, not gone: its DDS participant stays matched, only its reports stop.
  ASSERT_EQ(::kill(victim, SIGSTOP), 0);
  const auto stopped = Clock::now();
  const int rc = launcher.wait(milliseconds(20000));
  const double elapsed = std::chrono::duration<double>(Clock::now() - stopped).count();
  ::kill(victim, SIGKILL);  // in case the launcher left it
  const std::string out = launcher.output();
  EXPECT_EQ(rc, 1) << out;
  EXPECT_GE(elapsed, 5.0 - 0.5) << out;  // --round-timeout 5
  const auto stall = out.find("stalled at instant");
  ASSERT_NE(stall, std::string::npos) << out;
  const std::string message = out.substr(stall, out.find('\n', stall) - stall);
  EXPECT_NE(message.find("from agent-1"), std::string::npos) << message;
  EXPECT_EQ(message.find("agent-0"), std::string::npos) << message;
  EXPECT_EQ(message.find("ChannelReport"), std::string::npos) << message;
  const auto left = wait_no_leftovers(launcher.pid(), kDomain, milliseconds(1000));
  EXPECT_TRUE(left.empty()) << describe(left);
  EXPECT_TRUE(still_alive(run.seen).empty());
}

}  // namespace

// --- 6. a faulty or hostile participant ------------------------------------------------------

TEST(RuntimeHostile, RoguePublisherCannotPoisonTheRun) {
  constexpr int kDomain = 149;
  TempDir dir("rogue");
  std::string sim_out;
  ASSERT_EQ(run_sim("runtime_short.json", dir.path() / "sim", &sim_out), 0) << sim_out;
  // The rogue floods every topic of the run's domain and deployment while the deployment runs
  // (a deployment id is no secret: every participant announces its own).
  const std::string deployment = "0bad0bad0bad0bad";
  Child rogue({kBin + "/rogue_publisher", "--domain", std::to_string(kDomain), "--agents", "4",
               "--seconds", "300", "--transport", "shm", "--deployment-id", deployment},
              dir.path() / "rogue.log");
  std::this_thread::sleep_for(milliseconds(300));
  auto args = common_run_args("runtime_short.json", dir.path() / "run", kDomain);
  args.insert(args.end(), {"--deployment-id", deployment});
  Child launcher(args, dir.path().string() + "/run.log");
  const int rc = launcher.wait(milliseconds(20000));
  const std::string run_out = launcher.output();
  ASSERT_EQ(rc, 0) << run_out;
  EXPECT_EQ(rogue.stop(milliseconds(15000)), 0) << rogue.output();  // it flooded the whole run
  EXPECT_NE(rogue.output().find("hostile samples"), std::string::npos) << rogue.output();

  for (const auto& slug : kSlugs) {
    SCOPED_TRACE(slug);
    const auto sim_agents = read_text(dir.path() / "sim" / slug / "agents.csv");
    ASSERT_FALSE(sim_agents.empty());
    EXPECT_TRUE(sim_agents == read_text(dir.path() / "run" / slug / "agents.csv"))
        << "the rogue changed the trajectories";
  }
  // The receivers said what they dropped, with the reason.
  const std::string channel_log = read_text(dir.path() / "run" / "logs" / "channel.log");
  const std::string agent1_log = read_text(dir.path() / "run" / "logs" / "agent-1.log");
  EXPECT_NE(channel_log.find("rejected"), std::string::npos) << channel_log.substr(0, 2000);
  EXPECT_NE(agent1_log.find("rejected aggregate"), std::string::npos) << agent1_log.substr(0, 2000);
}
