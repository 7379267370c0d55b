/// Scale tests (ctest label `long`, not in the CI suite: `OTAFORM_TEST_ARGS="-L long"
/// tools/test.sh`): deployments of n = 25 and 50 agent processes over shared memory, of 100 over
/// UDP on loopback, one process per agent or 25 agents to a process, reproduce `otaform sim` bit
/// for bit and converge. (At n = 100 on 2 cores Fast DDS 2.9's shared-memory transport aborted an
/// agent with "Interprocess mutex timeout when locking" during the minutes of discovery; UDP has
/// no such lock.) And 1000 agents in 40 processes of 25 on four network-namespace hosts, with the
/// orchestrator and the channel service on a fifth, over transport udp through the orchestrator's
/// discovery server (needs root, else it skips; namespaces as in runtime_multihost_test.cc); and
/// 10 000 agents in 40 processes of 250 the same way (issue 31).
/// Each case prints its discovery time, round latency and the peak RSS (VmHWM) of every process
/// of the deployment; it asserts only correctness, never timing, and that no process needed the
/// teardown guard (an abort inside Fast DDS while leaving the domain, after its work: issue 13
/// asks for none in 10 consecutive runs at n = 100). One case per domain in 90..99, run serially
/// (a 100-process deployment needs the whole machine).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/scale_scenario.h"
#include "network_hosts.h"
#include "process_harness.h"
#include "runtime/exit_codes.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)
using nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;
constexpr int kRounds = 20;

/// The peak resident set (VmHWM, KiB) of every process of a deployment: otaform-orchestrator,
/// otaform-channel and otaform-agent started with `--domain D`, sampled while it runs. VmHWM
/// only grows, so a process's last sample is its peak up to then (sampled every 200 ms, and
/// processes live for seconds after their last allocation: the shutdown comes after the analysis).
class PeakRss {
 public:
  explicit PeakRss(int domain) : domain_(domain) {}

  void sample() {
    for (const auto& p : list_processes()) {
      if (p.state == 'Z' || p.argv.empty() || !has_domain(p, domain_)) continue;
      const std::string name = process_name(p);
      if (name.empty()) continue;
      std::istringstream status(read_text("/proc/" + std::to_string(p.pid) + "/status"));
      for (std::string line; std::getline(status, line);) {
        if (line.rfind("VmHWM:", 0) != 0) continue;
        long& peak = kib_[name];
        peak = std::max(peak, std::stol(line.substr(6)));
      }
    }
  }

  /// Process name -> VmHWM in KiB.
  const std::map<std::string, long>& kib() const { return kib_; }

  /// Waits for `child` up to `timeout`, sampling meanwhile: its exit code, -1 if it was killed.
  int wait(Child& child, milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (child.running() && Clock::now() < deadline) {
      sample();
      std::this_thread::sleep_for(milliseconds(200));
    }
    return child.wait(milliseconds(0));
  }

  /// One line per process, then the agent processes' least, median and largest.
  void print(const std::string& tag) const {
    std::vector<long> agents;
    for (const auto& [name, kib] : kib_) {
      std::printf("[ %s ] peak RSS %-20s %8.1f MiB\n", tag.c_str(), name.c_str(), kib / 1024.0);
      if (name.rfind("agent", 0) == 0) agents.push_back(kib);
    }
    if (agents.empty()) return;
    std::sort(agents.begin(), agents.end());
    std::printf("[ %s ] peak RSS of %zu agent processes: min %.1f, median %.1f, max %.1f MiB\n",
                tag.c_str(), agents.size(), agents.front() / 1024.0,
                agents[agents.size() / 2] / 1024.0, agents.back() / 1024.0);
  }

 private:
  /// orchestrator, channel, agent-I or agents-IDS; "" for anything else on the domain (the
  /// launchers).
  static std::string process_name(const ProcInfo& p) {
    const std::string binary = fs::path(p.argv[0]).filename().string();
    if (binary == "otaform-orchestrator") return "orchestrator";
    if (binary == "otaform-channel") return "channel";
    if (binary != "otaform-agent") return "";
    const std::string ids = argument_of(p, "--ids");
    return ids.empty() ? "agent-" + argument_of(p, "--id") : "agents-" + ids;
  }

  int domain_;
  std::map<std::string, long> kib_;
};

/// The scale scenario of n agents in `dir`, and `otaform sim` of it into dir/sim.
fs::path simulate(const TempDir& dir, int n) {
  const fs::path file = dir.path() / "scale.json";
  std::ofstream(file) << otaform::bench::scale_scenario(n, kRounds).dump(2);
  const fs::path sim = dir.path() / "sim";
  EXPECT_EQ(run_to_completion(
                {kBin + "/otaform", "sim", file.string(), "--out", sim.string(), "--no-plots"},
                dir.path() / "sim.log", milliseconds(600000)),
            0)
      << read_text(dir.path() / "sim.log");
  return file;
}

/// The run in `run` equals the simulation in `sim` byte for byte (agents.csv), has all its
/// rounds and converged; prints what summary.json measured. Its summary.
json expect_converged_as_simulated(const fs::path& sim, const fs::path& run, int n,
                                   const std::string& tag) {
  expect_same_agents(sim, run, {"default"});
  const json summary = json::parse(read_text(run / "summary.json"), nullptr, false);
  EXPECT_FALSE(summary.is_discarded()) << run / "summary.json";
  if (summary.is_discarded()) return summary;
  const json& r = summary["runs"][0];
  EXPECT_EQ(r["n_agents"], n);
  EXPECT_EQ(r["rounds"], kRounds);
  EXPECT_LT(r["mse_final"].get<double>(), r["mse_initial"].get<double>());
  EXPECT_EQ(r["round_latency_ms"].value("samples", 0), kRounds) << r["round_latency_ms"];
  EXPECT_GT(summary.value("discovery_ms", 0.0), 0.0) << summary.dump();
  const json& report = r["dds_traffic"]["by_topic"]["otaform/channel_report"];
  std::printf("[ %s ] discovery %.2f s; round latency %s ms; ChannelReport %.1f kB a round\n",
              tag.c_str(), summary.value("discovery_ms", 0.0) / 1000.0,
              r["round_latency_ms"].dump().c_str(),
              report.value("bytes", 0.0) / report.value("samples", 1.0) / 1000.0);
  return summary;
}

/// The processes of OUT/processes.json that the teardown guard caught: each aborted inside Fast
/// DDS while leaving the domain after its work, and exited kExitTeardownAbort so that the run
/// stands (runtime/exit_codes.h). Printed, and expected to be none: the guard is a last resort,
/// not how a deployment at n = 100 ends.
void expect_no_teardown_aborts(const fs::path& out, const std::string& tag) {
  const json record = json::parse(read_text(out / "processes.json"), nullptr, false);
  ASSERT_FALSE(record.is_discarded()) << out / "processes.json";
  std::vector<std::string> caught;
  for (const json& p : record.at("processes")) {
    if (p.value("exit_code", 0) == otaform::runtime::kExitTeardownAbort) {
      caught.push_back(p.value("name", std::string("?")));
    }
  }
  std::printf("[ %s ] teardown guard: %zu of %zu processes in %s aborted while leaving\n",
              tag.c_str(), caught.size(), record.at("processes").size(),
              out.filename().string().c_str());
  EXPECT_TRUE(caught.empty()) << ::testing::PrintToString(caught);
}

// --- one host ----------------------------------------------------------------------------------

struct ScaleCase {
  int n;
  const char* transport;
  int agents_per_process;
  int domain;
};

class Scale : public ::testing::TestWithParam<ScaleCase> {};

TEST_P(Scale, ADeploymentOfNAgentProcessesMatchesTheSimulator) {
  const ScaleCase c = GetParam();
  TempDir dir("scale_" + std::to_string(c.n) + "_" + std::to_string(c.agents_per_process));
  const fs::path file = simulate(dir, c.n);
  ASSERT_FALSE(::testing::Test::HasFailure());
  const fs::path run = dir.path() / "run";
  PeakRss rss(c.domain);
  Child launcher(
      {kBin + "/otaform", "run", file.string(), "--out", run.string(), "--no-plots", "--domain",
       std::to_string(c.domain), "--transport", c.transport, "--agents-per-process",
       std::to_string(c.agents_per_process), "--discovery-timeout", "480", "--round-timeout", "60"},
      dir.path() / "run.log");
  ASSERT_EQ(rss.wait(launcher, milliseconds(900000)), 0) << launcher.output();
  const std::string tag = "n = " + std::to_string(c.n) +
                          ", K = " + std::to_string(c.agents_per_process) + ", " + c.transport;
  expect_converged_as_simulated(dir.path() / "sim", run, c.n, tag);
  const int processes = (c.n + c.agents_per_process - 1) / c.agents_per_process + 2;
  EXPECT_EQ(rss.kib().size(), static_cast<std::size_t>(processes))
      << "the sampler saw too few of the deployment's processes";
  rss.print(tag);
  expect_no_teardown_aborts(run, tag);
}

INSTANTIATE_TEST_SUITE_P(Agents, Scale,
                         ::testing::Values(ScaleCase{25, "shm", 1, 90}, ScaleCase{50, "shm", 1, 91},
                                           ScaleCase{100, "udp_loopback", 1, 92},
                                           ScaleCase{100, "udp_loopback", 25, 93}),
                         [](const auto& p) {
                           const int k = p.param.agents_per_process;
                           return "n" + std::to_string(p.param.n) +
                                  (k > 1 ? "_k" + std::to_string(k) : "");
                         });

// --- several hosts -----------------------------------------------------------------------------

/// A deployment over four network-namespace hosts: n agents, `per_process` to a process, n / 4 on
/// each of hosts a, b, c, d, the orchestrator and the channel service on host o, which serves
/// discovery (multicast discovery would announce every participant to every other). `scenario`
/// is the swarm's file, simulated into dir/sim.
void expect_multihost_deployment(int n, int per_process, int domain, const std::string& net_tag,
                                 const nlohmann::json& scenario, const std::string& tag) {
  const std::vector<std::string> agent_hosts = {"a", "b", "c", "d"};
  TempDir dir("scale_multihost_" + std::to_string(n));
  Hosts net(net_tag, dir.path());
  ASSERT_NO_FATAL_FAILURE(build_lan(net, agent_hosts));
  const fs::path file = dir.path() / "scale.json";
  std::ofstream(file) << scenario.dump(2);
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "sim", file.string(), "--out",
                               (dir.path() / "sim").string(), "--no-plots"},
                              dir.path() / "sim.log", milliseconds(600000)),
            0)
      << read_text(dir.path() / "sim.log");

  const auto host = [&](const std::string& name, const std::string& roles,
                        const std::string& discovery) {
    std::vector<std::string> command = {kBin + "/otaform",
                                        "host",
                                        file.string(),
                                        "--roles",
                                        roles,
                                        "--agents-per-process",
                                        std::to_string(per_process),
                                        "--domain",
                                        std::to_string(domain),
                                        "--transport",
                                        "udp",
                                        "--discovery-server",
                                        discovery,
                                        "--out",
                                        (dir.path() / name).string(),
                                        "--no-plots",
                                        "--discovery-timeout",
                                        "600",
                                        "--round-timeout",
                                        "120"};
    return std::make_unique<Child>(net.exec(name, command), dir.path() / (name + ".log"));
  };
  PeakRss rss(domain);
  const auto start = Clock::now();
  auto o = host("o", "orchestrator,channel", "0.0.0.0:11811");
  std::vector<std::unique_ptr<Child>> agents;
  const int per_host = n / static_cast<int>(agent_hosts.size());
  for (std::size_t h = 0; h < agent_hosts.size(); ++h) {
    const int first = static_cast<int>(h) * per_host;
    agents.push_back(
        host(agent_hosts[h],
             "agents=" + std::to_string(first) + "-" + std::to_string(first + per_host - 1),
             "10.77.0.1:11811"));
  }
  ASSERT_EQ(rss.wait(*o, milliseconds(1200000)), 0) << o->output();
  const auto run_done = Clock::now();
  for (std::size_t h = 0; h < agents.size(); ++h) {
    // Hosts without the orchestrator exit 0 once its "shutdown" has reached all their processes
    // and they have left the domain: at n = 10 000 (250 agents' readers and writers a process)
    // that took up to 100 s after the orchestrator's exit.
    EXPECT_EQ(rss.wait(*agents[h], milliseconds(60000 + 30 * n)), 0) << agents[h]->output();
  }
  std::printf("[ %s ] the agent hosts exited %.1f s after the orchestrator's host\n", tag.c_str(),
              std::chrono::duration<double>(Clock::now() - run_done).count());
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_TRUE(leftovers(domain, milliseconds(5000)).empty());

  expect_converged_as_simulated(dir.path() / "sim", dir.path() / "o", n, tag);
  // n / per_process agent processes, a quarter on each agent host, the orchestrator, the channel.
  EXPECT_EQ(rss.kib().size(), static_cast<std::size_t>(n / per_process + 2))
      << "the sampler saw too few of the deployment's processes";
  for (const auto& name : agent_hosts) {
    std::size_t logs = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir.path() / name / "logs", ec)) {
      logs += e.path().filename().string().rfind("agents-", 0) == 0 ? 1 : 0;
    }
    EXPECT_EQ(logs, static_cast<std::size_t>(per_host / per_process)) << "host " << name;
  }
  rss.print(tag);
  for (const std::string& name :
       {std::string("o"), std::string("a"), std::string("b"), std::string("c"), std::string("d")}) {
    expect_no_teardown_aborts(dir.path() / name, tag);
  }
  std::printf("[ %s ] the deployment took %.1f s, from the first host's start to the last's exit\n",
              tag.c_str(), seconds);
}

/// Issue 13's deployment: n = 1000 agents in 40 processes of 25 (42 participants).
TEST(ScaleMultihost, AThousandAgentsInFortyProcessesOnFourHostsMatchTheSimulator) {
  SKIP_WITHOUT_NETNS_PRIVILEGE();
  expect_multihost_deployment(1000, 25, 94, "k1000", otaform::bench::scale_scenario(1000, kRounds),
                              "n = 1000, K = 25, 5 hosts");
}

/// Issue 31's: n = 10 000 agents in 40 processes of 250, erdos_renyi_sparse with mean in-degree
/// 2 ln n (bench/scale_scenario.h's swarm_scenario).
TEST(ScaleMultihost, TenThousandAgentsInFortyProcessesOnFourHostsMatchTheSimulator) {
  SKIP_WITHOUT_NETNS_PRIVILEGE();
  expect_multihost_deployment(
      10000, 250, 95, "k10000",
      otaform::bench::swarm_scenario(10000, kRounds, "single_integrator", 0.01),
      "n = 10000, K = 250, 5 hosts");
}

}  // namespace
