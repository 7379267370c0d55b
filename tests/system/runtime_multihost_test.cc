/// A deployment over several hosts, for real: Linux network namespaces stand in for the hosts,
/// joined by veth pairs, and `otaform host` runs each host's roles inside its namespace
/// (`ip netns exec`) over transport udp. Uses DDS domains 160..169, 175 and 125 (the radio).
/// Namespaces are named otaform-mh-<pid>-<test>-<host>, so parallel runs cannot collide, and are
/// deleted at the end of each test, also when it fails. Traffic only ever goes to loopback or to
/// these namespaces.
///
/// Covers: multicast discovery on one LAN (a bridge), where the run reproduces `otaform sim` byte
/// for byte, its traffic grows the veths' byte counters, no process maps a shared-memory segment
/// (the namespaces share /dev/shm: shared memory would be a shortcut past the network), and only
/// the orchestrator's host writes metrics; unicast discovery (--peers) across routed subnets,
/// which multicast does not cross (without --peers the orchestrator refuses); a host without the
/// orchestrator failing when the orchestrator aborts the run; bad role specs refused before
/// anything starts. Network faults (iptables inside a host's namespace): 20 % packet loss on one
/// host's link leaves a lockstep run exact (reliable QoS repairs it) and makes a deadline run
/// miss slots that the simulator replays; a partition that cuts one host's agents off for a few
/// seconds takes them out of a deadline run (--on-fault continue) and, once it heals, back in.
/// With multicast dropped in every namespace (iptables -d 224.0.0.0/4), the hosts discover
/// through the orchestrator as discovery server and the run reproduces `otaform sim`; a host
/// whose --peers name resolves only seconds after it started waits for it.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "network_hosts.h"
#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kScenario = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_short.json";
const std::vector<std::string> kSlugs = {"fixed", "random"};
// On the wire every DDS sample costs at least its serialized bytes plus a DATA submessage header.
constexpr std::uint64_t kDataSubmessageHeader = 24;

/// Three subnets joined by router "r", which forwards unicast but no multicast: hosts "o"
/// (10.77.1.2), "a" (10.77.2.2) and "b" (10.77.3.2), each with its default route via the router.
void build_routed(Hosts& net) {
  ASSERT_TRUE(net.add("r")) << net.error();
  const int forwarding = run_to_completion(
      net.exec("r", {"sysctl", "-qw", "net.ipv4.ip_forward=1"}),
      fs::path(::testing::TempDir()) / ("otaform_mh_sysctl_" + std::to_string(::getpid())),
      milliseconds(10000));
  ASSERT_EQ(forwarding, 0) << "sysctl net.ipv4.ip_forward=1 in the router namespace failed";
  int subnet = 1;
  for (const std::string host : {"o", "a", "b"}) {
    const std::string prefix = "10.77." + std::to_string(subnet++) + ".";
    const std::string port = "to-" + host;
    ASSERT_TRUE(net.add(host)) << net.error();
    ASSERT_TRUE(net.link(host, "eth0", "r", port)) << net.error();
    ASSERT_TRUE(net.in("r", {"addr", "add", prefix + "1/24", "dev", port})) << net.error();
    ASSERT_TRUE(net.in("r", {"link", "set", port, "up"})) << net.error();
    ASSERT_TRUE(net.in(host, {"addr", "add", prefix + "2/24", "dev", "eth0"})) << net.error();
    ASSERT_TRUE(net.in(host, {"link", "set", "eth0", "up"})) << net.error();
    ASSERT_TRUE(net.in(host, {"route", "add", "default", "via", prefix + "1"})) << net.error();
  }
  for (const char* host : {"o", "a", "b"}) {
    ASSERT_TRUE(net.wait_running(host, "eth0", milliseconds(5000))) << net.error();
  }
}

/// `otaform host` inside a namespace, over transport udp; its output in OUT.log.
std::unique_ptr<Child> start_host(const Hosts& net, const std::string& host, int domain,
                                  const std::string& roles, const fs::path& out,
                                  std::vector<std::string> extra = {},
                                  const std::string& scenario = kScenario) {
  std::vector<std::string> command =
      host_argv(kBin, scenario, roles, domain, out, {"--round-timeout", "5"});
  command.insert(command.end(), extra.begin(), extra.end());
  return std::make_unique<Child>(net.exec(host, command), out.string() + ".log");
}

/// While a deployment runs: its processes (otaform-* carrying --domain D) seen, and any file
/// under /dev/shm they map (Fast DDS's shared-memory transport and data-sharing segments).
struct ShmWatch {
  int domain;
  std::set<pid_t> seen;
  std::set<std::string> mapped;

  void sample() {
    for (const auto& p : list_processes()) {
      if (p.state == 'Z' || p.argv.empty() || !has_domain(p, domain)) continue;
      if (fs::path(p.argv[0]).filename().string().rfind("otaform-", 0) != 0) continue;
      std::istringstream maps(read_text("/proc/" + std::to_string(p.pid) + "/maps"));
      bool readable = false;
      for (std::string line; std::getline(maps, line);) {
        readable = true;
        if (line.find("/dev/shm/") != std::string::npos) {
          mapped.insert(fs::path(p.argv[0]).filename().string() + " (pid " + std::to_string(p.pid) +
                        "): " + line);
        }
      }
      if (readable) seen.insert(p.pid);
    }
  }
};

/// Waits for `child` up to `timeout`, sampling `watch` (if any) meanwhile: the exit code, -1 if
/// it had to be killed.
int wait_watching(Child& child, milliseconds timeout, ShmWatch* watch) {
  const auto deadline = Clock::now() + timeout;
  while (child.running() && Clock::now() < deadline) {
    if (watch != nullptr) watch->sample();
    std::this_thread::sleep_for(milliseconds(20));
  }
  return child.wait(milliseconds(0));
}

std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.insert(e.path().filename().string());
  return names;
}

void run_sim(const fs::path& out) {
  const int rc =
      run_to_completion({kBin + "/otaform", "sim", kScenario, "--out", out.string(), "--no-plots"},
                        out.string() + ".log", milliseconds(15000));
  ASSERT_EQ(rc, 0) << read_text(out.string() + ".log");
}

/// Bytes a topic's samples take on the wire at least, over all runs of a summary.
std::uint64_t wire_bytes_at_least(const nlohmann::json& summary, const std::string& topic) {
  std::uint64_t bytes = 0;
  for (const auto& run : summary["runs"]) {
    const auto& t = run["dds_traffic"]["by_topic"].value(topic, nlohmann::json::object());
    bytes += t.value("bytes", std::uint64_t{0}) +
             kDataSubmessageHeader * t.value("samples", std::uint64_t{0});
  }
  return bytes;
}

// --- one LAN, multicast discovery -----------------------------------------------------------

TEST(RuntimeMultihost, LanRunMatchesSimOverTheVeths) {
  SKIP_WITHOUT_NETNS_PRIVILEGE();
  constexpr int kDomain = 160;
  TempDir dir("multihost_lan");
  Hosts net("lan", dir.path());
  ASSERT_NO_FATAL_FAILURE(build_lan(net));
  ASSERT_NO_FATAL_FAILURE(run_sim(dir.path() / "sim"));
  const auto a_before = net.counters("a", "eth0");
  const auto b_before = net.counters("b", "eth0");
  ASSERT_TRUE(a_before && b_before) << net.error();

  const auto start = Clock::now();
  auto o = start_host(net, "o", kDomain, "orchestrator,channel", dir.path() / "o",
                      {"--discovery-timeout", "15"});
  auto a = start_host(net, "a", kDomain, "agents=0-1", dir.path() / "a");
  auto b = start_host(net, "b", kDomain, "agents=2-3", dir.path() / "b");
  ShmWatch watch{kDomain, {}, {}};
  const int o_rc = wait_watching(*o, milliseconds(40000), &watch);
  const int a_rc = wait_watching(*a, milliseconds(10000), &watch);
  const int b_rc = wait_watching(*b, milliseconds(10000), &watch);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  ASSERT_EQ(o_rc, 0) << o->output();
  // Hosts without the orchestrator exit 0 once its "shutdown" has reached all their processes.
  EXPECT_EQ(a_rc, 0) << a->output();
  EXPECT_EQ(b_rc, 0) << b->output();
  EXPECT_TRUE(leftovers(kDomain, milliseconds(2000)).empty());

  expect_same_agents(dir.path() / "sim", dir.path() / "o", kSlugs);
  // Only the orchestrator's host writes metrics; the others write their process logs and the
  // record of their processes.
  EXPECT_TRUE(fs::exists(dir.path() / "o" / "summary.json"));
  EXPECT_EQ(entries(dir.path() / "o" / "logs"), (std::set<std::string>{"channel.log"}));
  EXPECT_EQ(entries(dir.path() / "a"), (std::set<std::string>{"logs", "processes.json"}));
  const auto record = read_json(dir.path() / "a" / "processes.json");
  ASSERT_EQ(record["processes"].size(), 2U) << record.dump();
  for (const auto& p : record["processes"]) EXPECT_EQ(p["exit_code"], 0) << p.dump();
  EXPECT_EQ(entries(dir.path() / "a" / "logs"),
            (std::set<std::string>{"agent-0.log", "agent-1.log"}));
  EXPECT_EQ(entries(dir.path() / "b" / "logs"),
            (std::set<std::string>{"agent-2.log", "agent-3.log"}));
  for (const auto* host : {o.get(), a.get(), b.get()}) {
    EXPECT_NE(host->output().find("on DDS domain 160 (udp)"), std::string::npos) << host->output();
  }

  // The traffic crossed the veths: agents send broadcasts and reports out of a and b, and
  // receive their aggregates there; at least those samples' bytes grew the counters.
  const auto summary = read_json(dir.path() / "o" / "summary.json");
  const auto a_after = net.counters("a", "eth0");
  const auto b_after = net.counters("b", "eth0");
  ASSERT_TRUE(a_after && b_after) << net.error();
  const std::uint64_t tx = (a_after->tx - a_before->tx) + (b_after->tx - b_before->tx);
  const std::uint64_t rx = (a_after->rx - a_before->rx) + (b_after->rx - b_before->rx);
  const std::uint64_t sent_by_agents = wire_bytes_at_least(summary, "otaform/broadcast") +
                                       wire_bytes_at_least(summary, "otaform/agent_report");
  const std::uint64_t sent_to_agents = wire_bytes_at_least(summary, "otaform/aggregate");
  EXPECT_GT(sent_by_agents, 0u) << summary.dump();
  EXPECT_GT(sent_to_agents, 0u) << summary.dump();
  EXPECT_GE(tx, sent_by_agents);
  EXPECT_GE(rx, sent_to_agents);
  EXPECT_GT(a_after->tx, a_before->tx);
  EXPECT_GT(b_after->tx, b_before->tx);
  // ... and not through shared memory, which the namespaces share: no process mapped any.
  EXPECT_GE(watch.seen.size(), 6u) << "the watch saw too few of the 6 processes";
  EXPECT_TRUE(watch.mapped.empty()) << *watch.mapped.begin();

  ASSERT_EQ(summary["runs"].size(), kSlugs.size());
  for (const auto& run : summary["runs"]) {
    const auto& latency = run["round_latency_ms"];
    EXPECT_GT(latency.value("p50", 0.0), 0.0) << run.dump();
    std::cout << "[ multihost ] " << run["slug"].get<std::string>() << ": round latency over veth "
              << "p50 " << latency["p50"] << " ms, p99 " << latency["p99"] << " ms\n";
  }
  std::cout << "[ multihost ] 3 hosts: " << seconds << " s; agent hosts sent " << tx
            << " B and received " << rx << " B over their veths\n";
}

// --- network faults ------------------------------------------------------------------------

/// `iptables ARGS` inside the host's namespace.
bool iptables(Hosts& net, const std::string& host, std::vector<std::string> args,
              const fs::path& log) {
  args.insert(args.begin(), "iptables");
  return run_to_completion(net.exec(host, args), log, milliseconds(10000)) == 0;
}

/// Packets the DROP rules of the host's INPUT and OUTPUT chains have dropped.
std::uint64_t dropped(Hosts& net, const std::string& host, const fs::path& log) {
  std::uint64_t packets = 0;
  for (const char* chain : {"INPUT", "OUTPUT"}) {
    if (!iptables(net, host, {"-L", chain, "-v", "-x", "-n"}, log)) return 0;
    std::istringstream listing(read_text(log));
    for (std::string line; std::getline(listing, line);) {
      std::istringstream cells(line);
      std::string count, bytes, target;
      if (cells >> count >> bytes >> target && target == "DROP") packets += std::stoull(count);
    }
  }
  return packets;
}

/// 20 % of the packets in and out of host `host`'s eth0 dropped (iptables statistic).
void lose_a_fifth(Hosts& net, const std::string& host, const fs::path& log) {
  for (const char* chain : {"INPUT", "OUTPUT"}) {
    ASSERT_TRUE(iptables(net, host,
                         {"-A", chain, chain == std::string("INPUT") ? "-i" : "-o", "eth0", "-m",
                          "statistic", "--mode", "random", "--probability", "0.2", "-j", "DROP"},
                         log))
        << read_text(log);
  }
}

/// The LAN's deployment to completion: the orchestrator and channel on host o, agents 0-1 on a,
/// 2-3 on b, every host with `extra`; each host exits 0 and leaves no process behind.
void run_on_the_lan(Hosts& net, int domain, const fs::path& dir,
                    const std::vector<std::string>& extra) {
  std::vector<std::string> orchestrator = {"--discovery-timeout", "30"};
  orchestrator.insert(orchestrator.end(), extra.begin(), extra.end());
  auto o = start_host(net, "o", domain, "orchestrator,channel", dir / "o", orchestrator);
  auto a = start_host(net, "a", domain, "agents=0-1", dir / "a", extra);
  auto b = start_host(net, "b", domain, "agents=2-3", dir / "b", extra);
  ASSERT_EQ(o->wait(milliseconds(90000)), 0) << o->output();
  EXPECT_EQ(a->wait(milliseconds(20000)), 0) << a->output();
  EXPECT_EQ(b->wait(milliseconds(20000)), 0) << b->output();
  EXPECT_TRUE(leftovers(domain, milliseconds(2000)).empty());
}

TEST(RuntimeMultihost, TheRadioOverHostsMatchesSimUnderEveryOption) {
  // tests/system/runtime_channel_scenarios/runtime_channel_radio.json: clipping, noise against
  // the budget, half duplex (random, rotating, from a trace with groups and noise) as
  // `otaform host` deployments on three hosts equal `otaform sim` byte for byte.
  SKIP_WITHOUT_NETNS_PRIVILEGE();
  constexpr int kDomain = 125;
  const std::string scenario = std::string(RUNTIME_SCENARIO_DIR) +
                               "/../runtime_channel_scenarios/runtime_channel_radio.json";
  const std::vector<std::string> slugs = {"clip_noise_g2", "rotating_g3", "timeline", "trace"};
  TempDir dir("multihost_radio");
  Hosts net("radio", dir.path());
  ASSERT_NO_FATAL_FAILURE(build_lan(net));
  ASSERT_EQ(run_to_completion({kBin + "/otaform", "sim", scenario, "--out",
                               (dir.path() / "sim").string(), "--no-plots"},
                              dir.path() / "sim.log", milliseconds(15000)),
            0)
      << read_text(dir.path() / "sim.log");
  auto o = start_host(net, "o", kDomain, "orchestrator,channel", dir.path() / "o",
                      {"--discovery-timeout", "15"}, scenario);
  auto a = start_host(net, "a", kDomain, "agents=0-1", dir.path() / "a", {}, scenario);
  auto b = start_host(net, "b", kDomain, "agents=2-3", dir.path() / "b", {}, scenario);
  ASSERT_EQ(o->wait(milliseconds(40000)), 0) << o->output();
  EXPECT_EQ(a->wait(milliseconds(10000)), 0) << a->output();
  EXPECT_EQ(b->wait(milliseconds(10000)), 0) << b->output();
  expect_same_run(dir.path() / "sim", dir.path() / "o", slugs);
  const auto sim = read_json(dir.path() / "sim" / "summary.json");
  const auto hosts = read_json(dir.path() / "o" / "summary.json");
  for (std::size_t r = 0; r < slugs.size(); ++r) {
    EXPECT_EQ(sim["runs"][r].value("clipped_transmissions", -1),
              hosts["runs"][r].value("clipped_transmissions", -1))
        << slugs[r];
  }
}

TEST(RuntimeMultihost, WithMulticastDroppedTheHostsDiscoverThroughTheOrchestratorsServer) {
  SKIP_WITHOUT_NETNS_PRIVILEGE();
  constexpr int kDomain = 175;  // outside 160..169: the discovery-server tests' range
  TempDir dir("multihost_server");
  Hosts net("server", dir.path());
  ASSERT_NO_FATAL_FAILURE(build_lan(net));
  ASSERT_NO_FATAL_FAILURE(run_sim(dir.path() / "sim"));
  const fs::path log = dir.path() / "iptables.log";
  for (const char* host : {"o", "a", "b"}) {
    for (const char* chain : {"INPUT", "OUTPUT"}) {
      ASSERT_TRUE(iptables(net, host, {"-A", chain, "-d", "224.0.0.0/4", "-j", "DROP"}, log))
          << read_text(log);
    }
  }
  auto o = start_host(net, "o", kDomain, "orchestrator,channel", dir.path() / "o",
                      {"--discovery-timeout", "20", "--discovery-server", "0.0.0.0:11811"});
  auto a = start_host(net, "a", kDomain, "agents=0-1", dir.path() / "a",
                      {"--discovery-server", "10.77.0.1:11811"});
  auto b = start_host(net, "b", kDomain, "agents=2-3", dir.path() / "b",
                      {"--discovery-server", "10.77.0.1:11811"});
  ASSERT_EQ(o->wait(milliseconds(60000)), 0) << o->output();
  EXPECT_EQ(a->wait(milliseconds(20000)), 0) << a->output();
  EXPECT_EQ(b->wait(milliseconds(20000)), 0) << b->output();
  EXPECT_TRUE(leftovers(kDomain, milliseconds(2000)).empty());
  expect_same_agents(dir.path() / "sim", dir.path() / "o", kSlugs);
  EXPECT_NE(read_text(dir.path() / "a" / "logs" / "agent-0.log")
                .find("discovery: a discovery-server client of 10.77.0.1:11811"),
            std::string::npos);
  // The channel on the orchestrator's host reaches the server at the host's network address.
  EXPECT_NE(read_text(dir.path() / "o" / "logs" / "channel.log")
                .find("discovery: a discovery-server client of 10.77.0.1:11811"),
            std::string::npos);
  EXPECT_EQ(read_json(dir.path() / "o" / "deployment.json")["discovery"],
            nlohmann::json({{"mode", "server"}, {"servers", {"10.77.0.1:11811"}}}));
}

TEST(RuntimeMultihost, APeerNameThatResolvesOnlyLaterIsWaitedFor) {
  SKIP_WITHOUT_NETNS_PRIVILEGE();
  constexpr int kDomain = 169;
  TempDir dir("multihost_late_name");
  Hosts net("late", dir.path());
  ASSERT_NO_FATAL_FAILURE(build_lan(net));
  ASSERT_NO_FATAL_FAILURE(run_sim(dir.path() / "sim"));
  // `ip netns exec` binds /etc/netns/NS/hosts over /etc/hosts: host a's own hosts file, which
  // knows host o's name only once it is written into it below (the global one is untouched).
  const fs::path etc = fs::path("/etc/netns") / net.ns("a");
  fs::create_directories(etc);
  struct Remove {
    fs::path dir;
    ~Remove() { fs::remove_all(dir); }
  } remove{etc};
  std::ofstream(etc / "hosts") << "127.0.0.1 localhost\n";
  auto o = start_host(net, "o", kDomain, "orchestrator,channel", dir.path() / "o",
                      {"--discovery-timeout", "20"});
  auto a = start_host(net, "a", kDomain, "agents=0-1", dir.path() / "a",
                      {"--peers", "otaform-late-o", "--discovery-timeout", "20"});
  auto b = start_host(net, "b", kDomain, "agents=2-3", dir.path() / "b");
  std::this_thread::sleep_for(milliseconds(1500));
  EXPECT_TRUE(a->running());
  std::ofstream(etc / "hosts", std::ios::app) << "10.77.0.1 otaform-late-o\n";
  ASSERT_EQ(o->wait(milliseconds(60000)), 0) << o->output();
  EXPECT_EQ(a->wait(milliseconds(20000)), 0) << a->output();
  EXPECT_EQ(b->wait(milliseconds(20000)), 0) << b->output();
  EXPECT_NE(a->output().find("waiting for the host name(s) otaform-late-o (--peers) to resolve, "
                             "up to 20 s"),
            std::string::npos)
      << a->output();
  expect_same_agents(dir.path() / "sim", dir.path() / "o", kSlugs);
}

TEST(RuntimeMultihost, APacketLossOfAFifthLeavesALockstepRunExact) {
  SKIP_WITHOUT_NETNS_PRIVILEGE();
  constexpr int kDomain = 166;
  TempDir dir("multihost_loss");
  Hosts net("loss", dir.path());
  ASSERT_NO_FATAL_FAILURE(build_lan(net));
  ASSERT_NO_FATAL_FAILURE(run_sim(dir.path() / "sim"));
  ASSERT_NO_FATAL_FAILURE(lose_a_fifth(net, "a", dir.path() / "iptables.log"));
  ASSERT_NO_FATAL_FAILURE(run_on_the_lan(net, kDomain, dir.path(), {}));
  // Packets were lost, and the reliable topics repaired every one: exactly the simulation.
  const std::uint64_t lost = dropped(net, "a", dir.path() / "iptables.log");
  EXPECT_GT(lost, 20u);
  expect_same_agents(dir.path() / "sim", dir.path() / "o", kSlugs);
  std::cout << "[ multihost ] 20 % loss on host a: " << lost << " packets dropped, run exact\n";
}

TEST(RuntimeMultihost, APacketLossOfAFifthMakesADeadlineRunMissSlotsThatTheSimulatorReplays) {
  SKIP_WITHOUT_NETNS_PRIVILEGE();
  constexpr int kDomain = 167;
  TempDir dir("multihost_loss_deadline");
  Hosts net("lossd", dir.path());
  ASSERT_NO_FATAL_FAILURE(build_lan(net));
  ASSERT_NO_FATAL_FAILURE(lose_a_fifth(net, "a", dir.path() / "iptables.log"));
  // Every host runs the deadline clock's fault policy: a lost sample is a late one, not a fault.
  ASSERT_NO_FATAL_FAILURE(run_on_the_lan(net, kDomain, dir.path(), {"--clock", "deadline"}));
  const auto summary = read_json(dir.path() / "o" / "summary.json");
  int missed = 0, missed_by_a = 0;
  for (const auto& run : summary["runs"]) {
    missed += run["late_broadcasts"].get<int>() + run["held_references"].get<int>();
    if (!run.contains("agents")) continue;
    for (int i : {0, 1}) {
      missed_by_a +=
          run["agents"][i].value("slots_missed", 0) + run["agents"][i].value("references_held", 0);
    }
  }
  // A lost sample is repaired after a heartbeat (50 ms), when the 50 ms slot has closed: of the
  // 80 samples host a sends and receives per run, losing none has a probability of ~1e-8.
  EXPECT_GT(missed_by_a, 0) << summary.dump();
  EXPECT_GE(missed, missed_by_a);
  const fs::path sim = dir.path() / "sim";
  ASSERT_EQ(
      run_to_completion({kBin + "/otaform", "sim", (dir.path() / "o" / "scenario.json").string(),
                         "--out", sim.string(), "--no-plots"},
                        sim.string() + ".log", milliseconds(30000)),
      0)
      << read_text(sim.string() + ".log");
  expect_same_agents(sim, dir.path() / "o", kSlugs);
  std::cout << "[ multihost ] 20 % loss on host a, deadline clock: " << missed
            << " slots missed or references held, replayed exactly\n";
}

TEST(RuntimeMultihost, APartitionTakesAHostsAgentsOutOfADeadlineRunAndTheHealBringsThemBack) {
  SKIP_WITHOUT_NETNS_PRIVILEGE();
  constexpr int kDomain = 168;
  const std::string scenario = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_rejoin.json";
  TempDir dir("multihost_partition");
  Hosts net("part", dir.path());
  ASSERT_NO_FATAL_FAILURE(build_lan(net));
  const std::vector<std::string> deadline = {"--clock", "deadline",      "--real-time-factor",
                                             "2",       "--agent-lease", "1"};
  const auto host = [&](const std::string& name, const std::string& roles,
                        std::vector<std::string> extra) {
    std::vector<std::string> command =
        host_argv(kBin, scenario, roles, kDomain, dir.path() / name, deadline);
    command.insert(command.end(), extra.begin(), extra.end());
    return std::make_unique<Child>(net.exec(name, command), (dir.path() / name).string() + ".log");
  };
  auto o = host("o", "orchestrator,channel", {"--discovery-timeout", "30"});
  auto a = host("a", "agents=0-1", {});
  auto b = host("b", "agents=2-3", {});
  ASSERT_TRUE(wait_for_rows(dir.path() / "o" / "default" / "rounds.csv", 20, *o)) << o->output();
  // Host b is cut off for 3 s (three agent leases), then the network heals.
  const fs::path log = dir.path() / "iptables.log";
  for (const char* chain : {"INPUT", "OUTPUT"}) {
    ASSERT_TRUE(iptables(
        net, "b", {"-A", chain, chain == std::string("INPUT") ? "-i" : "-o", "eth0", "-j", "DROP"},
        log))
        << read_text(log);
  }
  std::this_thread::sleep_for(milliseconds(3000));
  for (const char* chain : {"INPUT", "OUTPUT"}) {
    ASSERT_TRUE(iptables(net, "b", {"-F", chain}, log)) << read_text(log);
  }
  ASSERT_EQ(o->wait(milliseconds(90000)), 0) << o->output();
  EXPECT_EQ(a->wait(milliseconds(20000)), 0) << a->output();
  EXPECT_EQ(b->wait(milliseconds(20000)), 0) << b->output();
  EXPECT_TRUE(leftovers(kDomain, milliseconds(2000)).empty());

  const auto r = read_json(dir.path() / "o" / "summary.json")["runs"][0];
  EXPECT_EQ(r["rounds"], 200);
  std::map<int, int> left, back;
  for (const auto& d : r.value("departures", nlohmann::json::array()))
    left[d["agent"]] = d["round"];
  for (const auto& d : r.value("returns", nlohmann::json::array())) back[d["agent"]] = d["round"];
  EXPECT_EQ(left.size(), 2u) << r.dump();
  EXPECT_EQ(back.size(), 2u) << r.dump();
  for (int i : {2, 3}) {
    ASSERT_TRUE(left.count(i) && back.count(i)) << "agent " << i << ": " << r.dump();
    EXPECT_GT(back[i], left[i]);
    EXPECT_LT(back[i], 200);
  }
  // The simulator replays DIR/scenario.json: the agents of host a throughout, those of host b
  // from their return on; nothing written before the partition was lost.
  const fs::path sim = dir.path() / "sim";
  ASSERT_EQ(
      run_to_completion({kBin + "/otaform", "sim", (dir.path() / "o" / "scenario.json").string(),
                         "--out", sim.string(), "--no-plots"},
                        sim.string() + ".log", milliseconds(30000)),
      0)
      << read_text(sim.string() + ".log");
  const auto host_a = [](int, int i) { return i < 2; };
  const auto returned = [&](int k, int i) { return i >= 2 && k >= back[i]; };
  EXPECT_EQ(agent_rows_where(sim, host_a), agent_rows_where(dir.path() / "o", host_a));
  EXPECT_EQ(agent_rows_where(sim, returned), agent_rows_where(dir.path() / "o", returned));
  EXPECT_EQ(text_lines(read_text(dir.path() / "o" / "default" / "agents.csv")).size(),
            201u * 4 + 1);
  std::cout << "[ multihost ] host b cut off for 3 s: agents 2, 3 left at rounds " << left[2]
            << ", " << left[3] << " and came back at " << back[2] << ", " << back[3] << "\n";
}

// --- routed subnets, unicast discovery ------------------------------------------------------

TEST(RuntimeMultihost, RoutedSubnetsDiscoverThroughPeers) {
  SKIP_WITHOUT_NETNS_PRIVILEGE();
  constexpr int kNoPeersDomain = 161;
  constexpr int kPeersDomain = 162;
  TempDir dir("multihost_routed");
  Hosts net("routed", dir.path());
  ASSERT_NO_FATAL_FAILURE(build_routed(net));
  ASSERT_NO_FATAL_FAILURE(run_sim(dir.path() / "sim"));

  {
    // Multicast announcements stay on each subnet: without peers nobody finds the agents.
    auto o = start_host(net, "o", kNoPeersDomain, "orchestrator,channel", dir.path() / "o1",
                        {"--discovery-timeout", "3"});
    auto a = start_host(net, "a", kNoPeersDomain, "agents=0-1", dir.path() / "a1");
    auto b = start_host(net, "b", kNoPeersDomain, "agents=2-3", dir.path() / "b1");
    const int o_rc = o->wait(milliseconds(15000));
    EXPECT_EQ(o_rc, 3) << o->output();
    for (const std::string name : {"agent-0", "agent-1", "agent-2", "agent-3"}) {
      EXPECT_NE(o->output().find(name), std::string::npos) << name << ":\n" << o->output();
    }
    // They never heard the orchestrator's abort either: still waiting for it.
    EXPECT_TRUE(a->running()) << a->output();
    EXPECT_TRUE(b->running()) << b->output();
  }
  EXPECT_TRUE(leftovers(kNoPeersDomain, milliseconds(5000)).empty());

  // Each host names the others; the router forwards the unicast announcements. Paced (a
  // quarter of real time: 16 s for the two runs) so that a channel command can be sent from
  // host b, through the router, by peers. At real time the runs were over 4 s after the first
  // rows, and beside a CPU hog the command's participant was not yet matched by then (1 of 2
  // suite runs).
  auto o = start_host(net, "o", kPeersDomain, "orchestrator,channel", dir.path() / "o2",
                      {"--discovery-timeout", "15", "--peers", "10.77.2.2,10.77.3.2",
                       "--real-time-factor", "0.25"});
  auto a = start_host(net, "a", kPeersDomain, "agents=0-1", dir.path() / "a2",
                      {"--peers", "10.77.1.2,10.77.3.2"});
  auto b = start_host(net, "b", kPeersDomain, "agents=2-3", dir.path() / "b2",
                      {"--peers", "10.77.1.2,10.77.2.2"});
  const fs::path rounds = dir.path() / "o2" / "fixed" / "rounds.csv";
  const auto deadline = Clock::now() + milliseconds(30000);
  while (Clock::now() < deadline && o->running() && text_lines(read_text(rounds)).size() < 4) {
    std::this_thread::sleep_for(milliseconds(20));
  }
  const fs::path inject_log = dir.path() / "inject.log";
  EXPECT_EQ(run_to_completion(
                net.exec("b", {kBin + "/otaform", "inject", "--domain",
                               std::to_string(kPeersDomain), "--transport", "udp", "--peers",
                               "10.77.1.2", "--timeout", "10", R"({"leave": [1]})"}),
                inject_log, milliseconds(30000)),
            0)
      << read_text(inject_log);
  EXPECT_NE(read_text(inject_log).find("accepted: takes effect in run"), std::string::npos)
      << read_text(inject_log);
  ASSERT_EQ(o->wait(milliseconds(40000)), 0) << o->output();
  EXPECT_EQ(a->wait(milliseconds(10000)), 0) << a->output();
  EXPECT_EQ(b->wait(milliseconds(10000)), 0) << b->output();
  EXPECT_TRUE(leftovers(kPeersDomain, milliseconds(2000)).empty());
  // The run, injection included, is the simulator's run of what the orchestrator recorded.
  const auto summary = nlohmann::json::parse(read_text(dir.path() / "o2" / "summary.json"));
  std::size_t injections = 0;
  for (const auto& run : summary["runs"]) injections += run["injections"].size();
  EXPECT_EQ(injections, 1u);
  ASSERT_EQ(
      run_to_completion({kBin + "/otaform", "sim", (dir.path() / "o2" / "scenario.json").string(),
                         "--out", (dir.path() / "replay").string(), "--no-plots"},
                        dir.path() / "replay.log", milliseconds(30000)),
      0)
      << read_text(dir.path() / "replay.log");
  expect_same_agents(dir.path() / "replay", dir.path() / "o2", kSlugs);
}

// --- exit codes of a host without the orchestrator ------------------------------------------

TEST(RuntimeMultihost, HostWithoutOrchestratorFailsWhenTheRunIsAborted) {
  SKIP_WITHOUT_NETNS_PRIVILEGE();
  constexpr int kDomain = 163;
  TempDir dir("multihost_abort");
  Hosts net("abort", dir.path());
  ASSERT_NO_FATAL_FAILURE(build_lan(net));
  // Agents 2 and 3 never come: the orchestrator refuses the deployment and aborts it.
  auto o = start_host(net, "o", kDomain, "orchestrator,channel", dir.path() / "o",
                      {"--discovery-timeout", "3"});
  auto a = start_host(net, "a", kDomain, "agents=0-1", dir.path() / "a");
  EXPECT_EQ(o->wait(milliseconds(15000)), 3) << o->output();
  EXPECT_NE(o->output().find("agent-2"), std::string::npos) << o->output();
  EXPECT_EQ(a->wait(milliseconds(5000)), 1) << a->output();
  EXPECT_NE(a->output().find("aborted by the orchestrator"), std::string::npos) << a->output();
  EXPECT_TRUE(leftovers(kDomain, milliseconds(2000)).empty());
}

TEST(RuntimeMultihost, HostWithoutOrchestratorStopsWhenTheOrchestratorVanishes) {
  // One machine (shm), two launchers: the orchestrator is SIGKILLed mid-run, sends neither
  // shutdown nor abort, and the agents' host must notice (lease expiry, 20 s) and fail.
  constexpr int kDomain = 165;
  TempDir dir("multihost_vanish");
  const std::string scenario = std::string(RUNTIME_SCENARIO_DIR) + "/runtime_inject.json";
  auto host = [&](const std::string& roles, const fs::path& out, std::vector<std::string> extra) {
    return std::make_unique<Child>(host_argv(kBin, scenario, roles, kDomain, out, extra, "shm"),
                                   out.string() + ".log");
  };
  auto agents = host("channel,agents", dir.path() / "a", {});
  auto orchestrator = host("orchestrator", dir.path() / "o", {"--real-time-factor", "1"});
  const fs::path rounds = dir.path() / "o" / "default" / "rounds.csv";
  const auto deadline = Clock::now() + milliseconds(30000);
  while (Clock::now() < deadline && orchestrator->running() &&
         text_lines(read_text(rounds)).size() < 6) {
    std::this_thread::sleep_for(milliseconds(20));
  }
  ASSERT_GE(text_lines(read_text(rounds)).size(), 6u) << orchestrator->output();
  int killed = 0;
  for (const ProcInfo& p : list_processes()) {
    if (!p.argv.empty() && p.argv[0].find("otaform-orchestrator") != std::string::npos &&
        has_domain(p, kDomain) && ::kill(p.pid, SIGKILL) == 0) {
      ++killed;
    }
  }
  ASSERT_EQ(killed, 1);
  EXPECT_NE(orchestrator->wait(milliseconds(10000)), 0) << orchestrator->output();
  EXPECT_EQ(agents->wait(milliseconds(60000)), 1) << agents->output();
  EXPECT_NE(agents->output().find("lost the orchestrator"), std::string::npos) << agents->output();
  EXPECT_NE(read_text(dir.path() / "a" / "logs" / "agent-0.log").find("the orchestrator is gone"),
            std::string::npos);
  EXPECT_TRUE(leftovers(kDomain, milliseconds(2000)).empty());
}

// --- role specs -----------------------------------------------------------------------------

TEST(RuntimeMultihost, BadHostOptionsRefusedBeforeAnythingStarts) {
  constexpr int kDomain = 164;
  TempDir dir("multihost_options");
  struct Case {
    std::vector<std::string> options;
    std::string says;
  };
  // Transports that stay on this host: should anything start by mistake, it sends nothing out.
  const std::vector<Case> cases = {
      {{"--roles", "agents=2-5", "--domain", "164", "--transport", "udp_loopback"},
       "--roles = 'agents=2-5': agent 4 is out of range, expected 0 <= id < 4"},
      {{"--roles", "orchestrater", "--domain", "164", "--transport", "udp_loopback"},
       "'orchestrater' is not a role, expected orchestrator, channel, agents or agents=IDS"},
      {{"--roles", "channel", "--domain", "164", "--transport", "shm", "--peers", "10.77.0.1"},
       "--peers: given with --transport shm, expected --transport udp"},
      {{"--roles", "channel", "--transport", "udp_loopback"}, "--domain (or $OTAFORM_DOMAIN)"},
  };
  int index = 0;
  for (const auto& c : cases) {
    const fs::path out = dir.path() / std::to_string(index++);
    SCOPED_TRACE(c.says);
    std::vector<std::string> argv = {kBin + "/otaform", "host", kScenario, "--out", out.string()};
    argv.insert(argv.end(), c.options.begin(), c.options.end());
    const int rc = run_to_completion(argv, out.string() + ".log", milliseconds(10000));
    const std::string output = read_text(out.string() + ".log");
    EXPECT_NE(rc, 0) << output;
    EXPECT_NE(rc, -1) << output;
    EXPECT_NE(output.find(c.says), std::string::npos) << output;
    EXPECT_FALSE(fs::exists(out / "logs")) << "the launcher started";
  }
  EXPECT_TRUE(leftovers(kDomain, milliseconds(200)).empty());
}

}  // namespace
