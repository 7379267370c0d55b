/// System tests of several deployments on one DDS domain (real processes over Fast DDS): each
/// deployment has an id, its endpoints match only its own, and the start-up checks turn the user
/// errors into refusals that name who came first, without disturbing it:
///  - two identical `otaform run` on one domain: the second is refused naming the first's
///    orchestrator, the first equals the simulator;
///  - a second deployment (and a hand-started orchestrator of another scenario, whose refusal
///    aborts its own deployment) started while a paced one runs: refused, the first unharmed;
///  - a stray `otaform-agent --id 1` in a deployment: before it starts, the deployment is refused
///    naming both agent-1; while it runs, the stray steps back naming the first one;
///  - two deployments sharing a domain on purpose (--deployment-id): both equal the simulator,
///    `otaform inject` reaches only the one it names and asks which one when it is not told.
///  - two runs into one output directory (two `otaform run` of one scenario share out/<name>):
///    the second, and an `otaform sim` into it, are refused before they write anything.
/// Domains 193..199.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)
using nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kPaper = std::string(OTAFORM_SCENARIOS_DIR) + "/paper.json";
const std::string kInject = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_inject.json";
const std::string kShort = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_short.json";

/// `otaform sim` of `scenario` into `out`; its exit code.
int simulate(const std::string& scenario, const fs::path& out) {
  return run_to_completion(
      {kBin + "/otaform", "sim", scenario, "--out", out.string(), "--no-plots"},
      out.string() + ".log", milliseconds(60000));
}

std::vector<std::string> slugs_of(const fs::path& sim) {
  std::vector<std::string> slugs;
  for (const auto& run : read_json(sim / "summary.json").value("runs", json::array())) {
    slugs.push_back(run.value("slug", ""));
  }
  return slugs;
}

std::unique_ptr<Child> launch(const std::string& command, const std::string& scenario,
                              const fs::path& out, int domain,
                              const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {kBin + "/otaform",
                                   command,
                                   scenario,
                                   "--out",
                                   out.string(),
                                   "--domain",
                                   std::to_string(domain),
                                   "--transport",
                                   "shm",
                                   "--no-plots",
                                   "--discovery-timeout",
                                   "20"};
  if (command == "host") args.insert(args.end(), {"--roles", "orchestrator,channel,agents"});
  args.insert(args.end(), extra.begin(), extra.end());
  return std::make_unique<Child>(args, out.string() + ".log");
}

/// Polls `pred` every 10 ms until it holds or `timeout` passes.
template <class Pred>
bool wait_until(Pred pred, milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!pred()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(milliseconds(10));
  }
  return true;
}

/// The pid of the process started as `exe` (e.g. "otaform-orchestrator") by `parent`, with
/// `arg` among its arguments if given; 0 if none.
pid_t child_running(pid_t parent, const std::string& exe, const std::string& arg = "") {
  for (const ProcInfo& p : list_processes()) {
    if (p.ppid != parent || p.state == 'Z' || p.argv.empty() ||
        p.argv[0].find(exe) == std::string::npos) {
      continue;
    }
    std::string args;
    for (const auto& a : p.argv) args += " " + a;
    if (arg.empty() || args.find(" " + arg) != std::string::npos) return p.pid;
  }
  return 0;
}

/// Waits until the deployment behind `launcher` has recorded `rows` instants of its run `slug`.
bool wait_for_rows(Child& launcher, const fs::path& out, const std::string& slug,
                   std::size_t rows) {
  return wait_until(
             [&] {
               return !launcher.running() ||
                      text_lines(read_text(out / slug / "rounds.csv")).size() >= rows + 1;
             },
             milliseconds(40000)) &&
         launcher.running();
}

std::string deployment_id_of(const fs::path& out) {
  return read_json(out / "deployment.json").value("deployment_id", "");
}

/// No sample of another deployment reached the processes of `out`: nothing was rejected (today's
/// cross-talk floods the logs with stale rounds), and the other deployment was noticed.
void expect_no_cross_talk(const fs::path& out, const std::string& other_id) {
  for (const auto& entry : fs::directory_iterator(out / "logs")) {
    for (const std::string& line : text_lines(read_text(entry.path()))) {
      if (line.find("messages rejected)") != std::string::npos) {  // "... exits (0 messages ...)"
        EXPECT_NE(line.find("(0 messages rejected)"), std::string::npos) << entry.path() << line;
      } else {
        EXPECT_EQ(line.find("rejected"), std::string::npos) << entry.path() << ": " << line;
      }
    }
  }
  const json record = read_json(out / "summary.json").value("deployment", json::object());
  EXPECT_EQ(record.value("id", ""), deployment_id_of(out)) << record.dump();
  bool listed = false;
  for (const auto& other : record.value("other_deployments", json::array())) {
    listed = listed || other.value("deployment", "") == other_id;
  }
  EXPECT_TRUE(listed) << "summary.json deployment: " << record.dump();
  EXPECT_GE(record.value("foreign_participants", 0), 1) << record.dump();
}

TEST(Deployments, TwoIdenticalRunsOnOneDomainTheSecondIsRefusedNamingTheFirstsOrchestrator) {
  constexpr int kDomain = 193;
  TempDir dir("deploy_twice");
  ASSERT_EQ(simulate(kPaper, dir.path() / "sim"), 0);
  const fs::path a_out = dir.path() / "a", b_out = dir.path() / "b";
  auto a = launch("run", kPaper, a_out, kDomain);
  // The same command, a moment later: once A's orchestrator is on the domain.
  ASSERT_TRUE(
      wait_until([&] { return a->output().find("waiting for 7 processes") != std::string::npos; },
                 milliseconds(20000)))
      << a->output();
  const pid_t a_orchestrator = child_running(a->pid(), "otaform-orchestrator");
  auto b = launch("run", kPaper, b_out, kDomain);
  const int b_code = b->wait(milliseconds(60000));
  const int a_code = a->wait(milliseconds(60000));
  ASSERT_EQ(a_code, 0) << a->output();
  EXPECT_EQ(b_code, 3) << b->output();
  EXPECT_NE(b->output().find("refusing to start: DDS domain 193 is in use by another deployment: "
                             "its orchestrator (pid " +
                             std::to_string(a_orchestrator) + " on host"),
            std::string::npos)
      << b->output();
  EXPECT_NE(b->output().find("deployment " + deployment_id_of(a_out)), std::string::npos)
      << b->output();
  EXPECT_NE(b->output().find("Pick another --domain"), std::string::npos) << b->output();
  expect_same_agents(dir.path() / "sim", a_out, slugs_of(dir.path() / "sim"));
  expect_no_cross_talk(a_out, deployment_id_of(b_out));
}

TEST(Deployments, ADeploymentStartedWhileAPacedOneRunsIsRefusedAndItsAbortLeavesTheFirstAlone) {
  constexpr int kDomain = 194;
  TempDir dir("deploy_paced");
  ASSERT_EQ(simulate(kInject, dir.path() / "sim"), 0);
  const fs::path a_out = dir.path() / "a";
  auto a = launch("run", kInject, a_out, kDomain, {"--real-time-factor", "2"});
  ASSERT_TRUE(wait_for_rows(*a, a_out, "default", 20)) << a->output();
  const pid_t a_orchestrator = child_running(a->pid(), "otaform-orchestrator");
  ASSERT_NE(a_orchestrator, 0);
  // A lockstep deployment of the same scenario on the same domain.
  auto b = launch("run", kInject, dir.path() / "b", kDomain);
  EXPECT_EQ(b->wait(milliseconds(30000)), 3) << b->output();
  EXPECT_NE(b->output().find("its orchestrator (pid " + std::to_string(a_orchestrator)),
            std::string::npos)
      << b->output();
  // A hand-started orchestrator of another scenario (a deployment of its own): it is refused too
  // and sends its "abort", which must reach only its own deployment's processes. It refuses as
  // soon as it has discovered A's orchestrator; the timeout only has to outlast that discovery
  // on a loaded machine (with 1 s it sometimes gave up first, naming its missing processes).
  Child c({kBin + "/otaform-orchestrator", "--scenario", kShort, "--out",
           (dir.path() / "c").string(), "--domain", std::to_string(kDomain), "--transport", "shm",
           "--discovery-timeout", "15", "--no-plots", "--no-progress"},
          dir.path() / "c.log");
  EXPECT_EQ(c.wait(milliseconds(20000)), 3) << c.output();
  EXPECT_NE(c.output().find("its orchestrator (pid " + std::to_string(a_orchestrator)),
            std::string::npos)
      << c.output();
  ASSERT_EQ(a->wait(milliseconds(60000)), 0) << a->output();
  expect_same_agents(dir.path() / "sim", a_out, {"default"});
  expect_no_cross_talk(a_out, deployment_id_of(dir.path() / "b"));
}

TEST(Deployments, ASecondRunIntoARunningDeploymentsOutputDirectoryIsRefusedBeforeItWrites) {
  constexpr int kDomain = 198;
  TempDir dir("deploy_same_out");
  ASSERT_EQ(simulate(kInject, dir.path() / "sim"), 0);
  const fs::path out = dir.path() / "out";
  auto a = launch("run", kInject, out, kDomain, {"--real-time-factor", "2"});
  ASSERT_TRUE(wait_for_rows(*a, out, "default", 10)) << a->output();
  const std::string a_record = read_text(out / "deployment.json");
  const std::string in_use = "output directory " + out.string() +
                             " is in use by otaform run (pid " + std::to_string(a->pid()) +
                             "), started ";
  // Another domain, so only the directory is shared; and the simulator.
  auto b = launch("run", kInject, out, kDomain + 1);
  EXPECT_EQ(b->wait(milliseconds(20000)), 3) << b->output();
  EXPECT_NE(b->output().find(in_use), std::string::npos) << b->output();
  Child sim({kBin + "/otaform", "sim", kInject, "--out", out.string(), "--no-plots"},
            dir.path() / "sim-into-out.log");
  EXPECT_EQ(sim.wait(milliseconds(20000)), 3) << sim.output();
  EXPECT_NE(sim.output().find(in_use), std::string::npos) << sim.output();
  // Neither touched A's files: its record still names it, and it ends as the simulator does.
  EXPECT_EQ(read_text(out / "deployment.json"), a_record);
  ASSERT_EQ(a->wait(milliseconds(60000)), 0) << a->output();
  EXPECT_EQ(read_json(out / "summary.json").value("status", ""), "complete");
  expect_same_agents(dir.path() / "sim", out, {"default"});
}

TEST(Deployments, AStrayAgentBeforeTheDeploymentStartsGetsTheDeploymentRefusedNamingBoth) {
  constexpr int kDomain = 195;
  TempDir dir("deploy_stray_first");
  // Hand-started processes and `otaform host` of one scenario on one domain are one deployment
  // (the id is derived from both): the stray is agent-1 of the host's deployment.
  Child stray({kBin + "/otaform-agent", "--scenario", kInject, "--id", "1", "--domain",
               std::to_string(kDomain), "--transport", "shm"},
              dir.path() / "stray.log");
  std::this_thread::sleep_for(milliseconds(500));
  ASSERT_TRUE(stray.running()) << stray.output();
  auto host = launch("host", kInject, dir.path() / "host", kDomain);
  EXPECT_EQ(host->wait(milliseconds(40000)), 3) << host->output();
  // The orchestrator refuses naming both, or the host's agent-1 steps back naming the stray,
  // whichever notices first.
  const std::string out = host->output();
  const std::string stray_pid = "pid " + std::to_string(stray.pid()) + " on host";
  EXPECT_TRUE(out.find("processes claim agent-1: " + stray_pid) != std::string::npos ||
              out.find("as agent-1: agent-1 (" + stray_pid) != std::string::npos)
      << out;
}

TEST(Deployments, AStrayAgentIntoARunningDeploymentStepsBackAndTheRunEqualsTheSimulator) {
  constexpr int kDomain = 196;
  TempDir dir("deploy_stray_late");
  ASSERT_EQ(simulate(kInject, dir.path() / "sim"), 0);
  const fs::path out = dir.path() / "host";
  auto host = launch("host", kInject, out, kDomain, {"--real-time-factor", "2"});
  ASSERT_TRUE(wait_for_rows(*host, out, "default", 20)) << host->output();
  const pid_t agent1 = child_running(host->pid(), "otaform-agent", "--id 1");
  ASSERT_NE(agent1, 0);
  Child stray({kBin + "/otaform-agent", "--scenario", kInject, "--id", "1", "--domain",
               std::to_string(kDomain), "--transport", "shm"},
              dir.path() / "stray.log");
  EXPECT_EQ(stray.wait(milliseconds(20000)), 3) << stray.output();
  EXPECT_NE(stray.output().find("refusing to join deployment " + deployment_id_of(out) +
                                " on DDS domain 196 as agent-1: agent-1 (pid " +
                                std::to_string(agent1) + " on host"),
            std::string::npos)
      << stray.output();
  EXPECT_NE(read_text(out / "logs" / "agent-1.log").find("joined deployment"), std::string::npos)
      << "agent-1 noticed the stray";
  ASSERT_EQ(host->wait(milliseconds(60000)), 0) << host->output();
  expect_same_agents(dir.path() / "sim", out, {"default"});
  const json summary = read_json(out / "summary.json");
  for (const auto& run : summary["runs"]) {
    EXPECT_TRUE(run["dds_traffic"].value("complete", false)) << run["dds_traffic"].dump();
  }
}

TEST(Deployments, TwoDeploymentsSharingADomainOnPurposeRunAndInjectReachesOnlyTheOneNamed) {
  constexpr int kDomain = 197;
  TempDir dir("deploy_shared");
  ASSERT_EQ(simulate(kInject, dir.path() / "sim"), 0);
  const fs::path a_out = dir.path() / "a", b_out = dir.path() / "b";
  auto a = launch("run", kInject, a_out, kDomain,
                  {"--real-time-factor", "2", "--deployment-id", "a11ce"});
  ASSERT_TRUE(wait_for_rows(*a, a_out, "default", 5)) << a->output();
  auto b =
      launch("run", kInject, b_out, kDomain, {"--real-time-factor", "2", "--deployment-id", "b0b"});
  ASSERT_TRUE(wait_for_rows(*b, b_out, "default", 5)) << b->output();
  EXPECT_EQ(deployment_id_of(a_out), "00000000000a11ce");
  // Told only the domain, inject does not guess.
  const fs::path which = dir.path() / "which.log";
  EXPECT_EQ(run_to_completion({kBin + "/otaform", "inject", "--domain", std::to_string(kDomain),
                               "--timeout", "10", R"({"leave": [1]})"},
                              which, milliseconds(30000)),
            3)
      << read_text(which);
  EXPECT_NE(read_text(which).find("several deployments have a channel service on DDS domain 197"),
            std::string::npos)
      << read_text(which);
  EXPECT_NE(read_text(which).find("00000000000a11ce"), std::string::npos) << read_text(which);
  EXPECT_NE(read_text(which).find("0000000000000b0b"), std::string::npos) << read_text(which);
  // Told the deployment, it changes that one only.
  const fs::path to_a = dir.path() / "to_a.log";
  EXPECT_EQ(run_to_completion({kBin + "/otaform", "inject", "--deployment", a_out.string(),
                               "--timeout", "10", R"({"leave": [1]})"},
                              to_a, milliseconds(30000)),
            0)
      << read_text(to_a);
  ASSERT_EQ(a->wait(milliseconds(60000)), 0) << a->output();
  ASSERT_EQ(b->wait(milliseconds(60000)), 0) << b->output();
  const json a_run = read_json(a_out / "summary.json")["runs"][0];
  const json b_run = read_json(b_out / "summary.json")["runs"][0];
  EXPECT_EQ(a_run["injections"].size(), 1u) << a_run["injections"].dump();
  EXPECT_EQ(b_run["injections"].size(), 0u) << b_run["injections"].dump();
  // B ran undisturbed: the simulator's run; A is the simulator's run of what it recorded.
  expect_same_agents(dir.path() / "sim", b_out, {"default"});
  ASSERT_EQ(simulate((a_out / "scenario.json").string(), dir.path() / "sim_a"), 0);
  expect_same_agents(dir.path() / "sim_a", a_out, {"default"});
  // The later one started beside the first, and said so.
  EXPECT_NE(b->output().find("sharing DDS domain 197 with deployment 00000000000a11ce"),
            std::string::npos)
      << b->output();
  expect_no_cross_talk(a_out, deployment_id_of(b_out));
  expect_no_cross_talk(b_out, deployment_id_of(a_out));
}

}  // namespace
