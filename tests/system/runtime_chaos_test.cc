/// Chaos (label `long`): a 12-agent deployment over three network-namespace hosts (the
/// orchestrator and the channel service on "o", agents 0-5 on "a", 6-11 on "b", transport udp)
/// runs 100 s at real time while a seeded schedule of overlapping faults hits it: agents killed
/// and restarted at once (as systemd's Restart=always or Kubernetes do) or later, a replacement
/// killed while it waits for the lease, the channel service killed and restarted at once, an
/// agent killed while the channel service is down, an agent stopped (SIGSTOP) for 3 s, and host b
/// cut off the network for 3 s. Deadline clock: the run completes, every departure and return is
/// recorded with a cause, every agent that never left replays byte for byte from DIR/scenario.json
/// and every other one from its last return on, and nothing is left running. Lockstep (paced): the
/// same faults leave the run equal to the uninterrupted `otaform sim` byte for byte.
///
/// OTAFORM_CHAOS_SEED (default 1) chooses the order of the faults and their victims; the schedule
/// is printed. Needs root for the namespaces (else it skips). Domains 87 (crowds of injects),
/// 88, 89. Run: ctest -R chaos --output-on-failure (or OTAFORM_TEST_ARGS="-L long" tools/test.sh).

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "network_hosts.h"
#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)
using nlohmann::json;

const std::string kBin = OTAFORM_BIN_DIR;
constexpr int kAgents = 12;
constexpr int kRounds = 1000;  // T = 0.1 s: 100 s at real time

/// 12 agents, a mix of platforms; 1000 rounds of 0.1 s.
void write_scenario(const fs::path& path) {
  json agents = json::array();
  for (int i = 0; i < kAgents; ++i) {
    const double angle = 2 * 3.141592653589793 * i / kAgents;
    json dynamics = i % 3 == 0
                        ? json{{"model", "unicycle"}, {"gamma", 2}, {"mu", 0.3}, {"kappa", 0.8}}
                    : i % 3 == 1 ? json{{"model", "single_integrator"}, {"k", 1.5}}
                                 : json{{"model", "double_integrator"}, {"kp", 1}, {"kd", 2}};
    agents.push_back({{"id", i},
                      {"displacement", {3 * std::cos(angle), 3 * std::sin(angle)}},
                      {"position", {(i % 4) * 2.0 - 3.0, (i / 4) * 2.0 - 2.0}},
                      {"heading", 0.1 * i},
                      {"dynamics", dynamics}});
  }
  const json scenario = {{"name", "chaos"},
                         {"seed", 17},
                         {"base",
                          {{"agents", agents},
                           {"timing", {{"T", 0.1}, {"horizon", 0.1 * kRounds}}},
                           {"integrator", {{"method", "rk4"}, {"dt", 0.01}}},
                           {"channel",
                            {{"topology", {{"kind", "erdos_renyi"}, {"p", 0.4}}},
                             {"coefficients", {{"kind", "uniform"}, {"xi_min", 0.1}}}}}}}};
  std::ofstream(path) << scenario.dump(2);
}

/// The host of agent i.
std::string host_of(int agent) { return agent < kAgents / 2 ? "a" : "b"; }

/// The newest live process on `domain` whose argv[0] ends in `binary` and, when given, whose
/// --id is `id`; 0 when none.
pid_t newest(int domain, const std::string& binary, int id = -1) {
  pid_t found = 0;
  for (const ProcInfo& p : list_processes()) {
    if (p.state == 'Z' || p.argv.empty() || !has_domain(p, domain)) continue;
    if (fs::path(p.argv[0]).filename() != binary) continue;
    if (id >= 0 && argument_of(p, "--id") != std::to_string(id)) continue;
    found = std::max(found, p.pid);
  }
  return found;
}

class Chaos {
 public:
  Chaos(const std::string& tag, int domain, std::vector<std::string> clock)
      : dir_(tag),
        net_(tag == "chaos_deadline" ? "chd" : "chl", dir_.path()),
        domain_(domain),
        clock_(std::move(clock)) {
    scenario_ = dir_.path() / "chaos.json";
    write_scenario(scenario_);
  }

  bool build() {
    build_lan(net_);
    return !::testing::Test::HasFatalFailure();
  }

  /// `otaform host ROLES` in `host`'s namespace; its output in DIR/<name>.log.
  Child& host(const std::string& host, const std::string& roles, const std::string& name,
              std::vector<std::string> extra = {}) {
    const auto command =
        host_argv(kBin, scenario_.string(), roles, domain_, dir_.path() / name, extra);
    children_.push_back(
        std::make_unique<Child>(net_.exec(host, command), (dir_.path() / name).string() + ".log"));
    return *children_.back();
  }

  void start() {
    std::vector<std::string> o = clock_;
    o.insert(o.end(), {"--discovery-timeout", "60", "--round-timeout", "30"});
    orchestrator_ = &host("o", "orchestrator", "o", o);
    host("o", "channel", "channel", clock_);
    host("a", "agents=0-5", "a", clock_);
    host("b", "agents=6-11", "b", clock_);
  }

  Child& orchestrator() { return *orchestrator_; }
  fs::path out() const { return dir_.path() / "o"; }
  const fs::path& dir() const { return dir_.path(); }

  /// A replacement (`otaform host --rejoin`) for `roles` on `host`.
  Child& rejoin(const std::string& host, const std::string& roles) {
    const std::string deployment = read_json(out() / "deployment.json").at("deployment_id");
    return this->host(host, roles, "rejoin-" + std::to_string(++rejoins_),
                      {"--rejoin", "--deployment-id", deployment});
  }

  void kill_agent(int id) {
    const pid_t pid = newest(domain_, "otaform-agent", id);
    ASSERT_GT(pid, 0) << "no process of agent " << id;
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
  }
  void kill_channel() {
    const pid_t pid = newest(domain_, "otaform-channel");
    ASSERT_GT(pid, 0) << "no channel process";
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
  }
  void signal_agent(int id, int sig) {
    const pid_t pid = newest(domain_, "otaform-agent", id);
    ASSERT_GT(pid, 0) << "no process of agent " << id;
    ASSERT_EQ(::kill(pid, sig), 0);
  }
  void cut(const std::string& host, bool off) {
    const fs::path log = dir_.path() / "iptables.log";
    for (const char* chain : {"INPUT", "OUTPUT"}) {
      std::vector<std::string> args = {"iptables"};
      if (off) {
        args.insert(args.end(), {"-A", chain, chain == std::string("INPUT") ? "-i" : "-o", "eth0",
                                 "-j", "DROP"});
      } else {
        args.insert(args.end(), {"-F", chain});
      }
      ASSERT_EQ(run_to_completion(net_.exec(host, args), log, milliseconds(10000)), 0)
          << read_text(log);
    }
  }

  int domain() const { return domain_; }

 private:
  TempDir dir_;
  Hosts net_;
  int domain_;
  std::vector<std::string> clock_;
  fs::path scenario_;
  std::vector<std::unique_ptr<Child>> children_;
  Child* orchestrator_ = nullptr;
  int rejoins_ = 0;
};

/// One fault of the schedule: a name for the log, the agents it takes away (for the checks), and
/// what it does (it returns when the fault is over: the victims restarted or resumed).
struct Fault {
  std::string name;
  std::vector<int> victims;
  std::function<void(Chaos&)> act;
};

std::uint64_t chaos_seed() {
  const char* text = std::getenv("OTAFORM_CHAOS_SEED");
  return text != nullptr ? std::strtoull(text, nullptr, 10) : 1;
}

/// The seeded schedule: every kind of fault once, in a seeded order, each on seeded victims
/// (distinct agents, so that a fault's checks are its own).
std::vector<Fault> schedule(std::uint64_t seed, bool network_cut) {
  std::mt19937_64 rng(seed);
  std::vector<int> pool(kAgents);
  for (int i = 0; i < kAgents; ++i) pool[static_cast<std::size_t>(i)] = i;
  std::shuffle(pool.begin(), pool.end(), rng);
  std::size_t next = 0;
  const auto victim = [&] { return pool.at(next++); };
  const auto pause = [](int ms) { std::this_thread::sleep_for(milliseconds(ms)); };
  std::vector<Fault> faults;
  {
    const int v = victim();
    faults.push_back(
        {"agent " + std::to_string(v) + " killed, restarted at once", {v}, [v, pause](Chaos& c) {
           c.kill_agent(v);
           pause(300);
           c.rejoin(host_of(v), "agents=" + std::to_string(v));
         }});
  }
  {
    const int v = victim();
    faults.push_back(
        {"agent " + std::to_string(v) + " killed, restarted after 3 s", {v}, [v, pause](Chaos& c) {
           c.kill_agent(v);
           pause(3000);
           c.rejoin(host_of(v), "agents=" + std::to_string(v));
         }});
  }
  {
    const int v = victim();
    faults.push_back({"agent " + std::to_string(v) +
                          " killed, its replacement killed while waiting, replaced again",
                      {v},
                      [v, pause](Chaos& c) {
                        c.kill_agent(v);
                        pause(300);
                        c.rejoin(host_of(v), "agents=" + std::to_string(v));
                        pause(700);
                        c.kill_agent(v);
                        pause(300);
                        c.rejoin(host_of(v), "agents=" + std::to_string(v));
                      }});
  }
  faults.push_back({"channel service killed, restarted at once", {}, [pause](Chaos& c) {
                      c.kill_channel();
                      pause(300);
                      c.rejoin("o", "channel");
                    }});
  {
    const int v = victim();
    faults.push_back({"channel service killed, agent " + std::to_string(v) +
                          " killed while it is down, both restarted",
                      {v},
                      [v, pause](Chaos& c) {
                        c.kill_channel();
                        pause(500);
                        c.kill_agent(v);
                        pause(1000);
                        c.rejoin("o", "channel");
                        c.rejoin(host_of(v), "agents=" + std::to_string(v));
                      }});
  }
  {
    const int v = victim();
    faults.push_back(
        {"agent " + std::to_string(v) + " stopped (SIGSTOP) for 3 s", {v}, [v, pause](Chaos& c) {
           c.signal_agent(v, SIGSTOP);
           pause(3000);
           c.signal_agent(v, SIGCONT);
         }});
  }
  if (network_cut) {
    std::vector<int> b;
    for (int i = kAgents / 2; i < kAgents; ++i) b.push_back(i);
    faults.push_back({"host b cut off the network for 3 s", b, [pause](Chaos& c) {
                        c.cut("b", true);
                        pause(3000);
                        c.cut("b", false);
                      }});
  }
  std::shuffle(faults.begin(), faults.end(), rng);
  return faults;
}

/// Runs the schedule, a fault every 11 s from round 100 on; the run must be at round 100 first.
void run_schedule(Chaos& chaos, const std::vector<Fault>& faults) {
  ASSERT_TRUE(wait_for_rows(chaos.out() / "default" / "rounds.csv", 100, chaos.orchestrator()))
      << chaos.orchestrator().output();
  for (const Fault& fault : faults) {
    std::cout << "[ chaos ] " << fault.name << "\n" << std::flush;
    ASSERT_NO_FATAL_FAILURE(fault.act(chaos)) << fault.name;
    std::this_thread::sleep_for(milliseconds(8000));
    ASSERT_TRUE(chaos.orchestrator().running()) << "the run ended after: " << fault.name << "\n"
                                                << chaos.orchestrator().output();
  }
}

fs::path simulate(const fs::path& scenario, const fs::path& out) {
  EXPECT_EQ(run_to_completion(
                {kBin + "/otaform", "sim", scenario.string(), "--out", out.string(), "--no-plots"},
                out.string() + ".log", milliseconds(120000)),
            0)
      << read_text(out.string() + ".log");
  return out;
}

TEST(Chaos, ADeadlineRunUnderOverlappingFaultsCompletesRecordsThemAndReplays) {
  SKIP_WITHOUT_NETNS_PRIVILEGE();
  const std::uint64_t seed = chaos_seed();
  std::cout << "[ chaos ] OTAFORM_CHAOS_SEED=" << seed << "\n";
  Chaos chaos("chaos_deadline", 88,
              {"--clock", "deadline", "--real-time-factor", "1", "--on-fault", "continue",
               "--agent-lease", "1"});
  ASSERT_TRUE(chaos.build());
  chaos.start();
  const auto faults = schedule(seed, true);
  ASSERT_NO_FATAL_FAILURE(run_schedule(chaos, faults));
  ASSERT_EQ(chaos.orchestrator().wait(milliseconds(180000)), 0) << chaos.orchestrator().output();
  EXPECT_TRUE(leftovers(chaos.domain(), milliseconds(5000)).empty());

  const json r = read_json(chaos.out() / "summary.json").at("runs").at(0);
  EXPECT_EQ(r.at("rounds"), kRounds);
  std::map<int, int> last_return;
  std::set<int> left;
  for (const json& d : r.value("departures", json::array())) {
    left.insert(d.at("agent").get<int>());
    EXPECT_FALSE(d.value("cause", "").empty()) << d.dump();
  }
  for (const json& d : r.value("returns", json::array())) {
    const int agent = d.at("agent");
    last_return[agent] = std::max(last_return[agent], d.at("round").get<int>());
    const std::string cause = d.value("cause", "");
    EXPECT_FALSE(cause.empty()) << d.dump();
    EXPECT_EQ(cause.find("-"), std::string::npos) << "a negative time: " << d.dump();
  }
  // Every agent a fault took away (killed, stopped past its lease, cut off) left and came back.
  for (const Fault& fault : faults) {
    for (int v : fault.victims) {
      EXPECT_TRUE(left.count(v)) << fault.name << ": agent " << v << " never left: " << r.dump();
      EXPECT_TRUE(last_return.count(v))
          << fault.name << ": agent " << v << " never came back: " << r.dump();
    }
  }
  bool channel_restarted = false;
  for (const json& restart : r.value("restarts", json::array())) {
    channel_restarted = channel_restarted || restart.value("process", "") == "channel";
  }
  EXPECT_TRUE(channel_restarted) << r.dump();
  // The simulator replays what was recorded: the agents that never left throughout, the others
  // from their last return on.
  const fs::path sim = simulate(chaos.out() / "scenario.json", chaos.dir() / "sim");
  const auto stayed = [&](int, int i) { return left.count(i) == 0; };
  const auto returned = [&](int k, int i) {
    return last_return.count(i) != 0 && k >= last_return.at(i);
  };
  EXPECT_EQ(agent_rows_where(sim, stayed), agent_rows_where(chaos.out(), stayed));
  EXPECT_EQ(agent_rows_where(sim, returned), agent_rows_where(chaos.out(), returned));
  EXPECT_EQ(text_lines(read_text(chaos.out() / "default" / "agents.csv")).size(),
            static_cast<std::size_t>(kRounds + 1) * kAgents + 1);
}

TEST(Chaos, ALockstepRunUnderOverlappingFaultsIsTheUninterruptedRun) {
  SKIP_WITHOUT_NETNS_PRIVILEGE();
  const std::uint64_t seed = chaos_seed();
  std::cout << "[ chaos ] OTAFORM_CHAOS_SEED=" << seed << "\n";
  Chaos chaos("chaos_lockstep", 89,
              {"--real-time-factor", "1", "--on-fault", "continue", "--agent-lease", "2"});
  ASSERT_TRUE(chaos.build());
  chaos.start();
  ASSERT_NO_FATAL_FAILURE(run_schedule(chaos, schedule(seed, true)));
  ASSERT_EQ(chaos.orchestrator().wait(milliseconds(180000)), 0) << chaos.orchestrator().output();
  EXPECT_TRUE(leftovers(chaos.domain(), milliseconds(5000)).empty());
  const json r = read_json(chaos.out() / "summary.json").at("runs").at(0);
  EXPECT_EQ(r.at("rounds"), kRounds);
  EXPECT_EQ(r.at("late_broadcasts"), 0);
  EXPECT_EQ(r.at("held_references"), 0);
  const fs::path sim = simulate(chaos.dir() / "chaos.json", chaos.dir() / "sim");
  expect_same_run(sim, chaos.out(), {"default"});
}

/// Late joiners that always join: 7 crowds of 16 `otaform inject` started at once into a paced
/// shm deployment beside a CPU hog (112 injects: within the domain's ~114 shared-memory
/// participant ids, docs/limits.md), then the same over udp_loopback: every one is answered.
/// Without the rejoin of an inject not matched in 3 s, 6 of 128 failed on an idle machine and
/// 64 of 512 beside a hog.
/// The shared-memory port files of DDS domain `domain` in /dev/shm (Fast DDS names them
/// fastrtps_port<P>, P = 7400 + 250 domain + ...; their lock files end in _el or _sl).
int shm_port_files(int domain) {
  const int first = 7400 + 250 * domain;
  int count = 0;
  for (const auto& entry : fs::directory_iterator("/dev/shm")) {
    const std::string name = entry.path().filename().string();
    const std::string prefix = "fastrtps_port";
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const int port = std::stoi(digits);
    if (port >= first && port < first + 250) ++count;
  }
  return count;
}

/// 512 injects in crowds of 16 into a paced run beside a CPU hog (the issue's "500"), over shm
/// and over udp_loopback: every one is answered, and over shm none takes a shared-memory
/// participant id (they join at the channel's late joiners' door, UDP loopback), so the domain's
/// port files are as many after the crowds as before (before the door, each inject left two
/// behind and past ~114 of them the domain had no participant id left).
TEST(Chaos, CrowdsOfSixteenInjectsBesideACpuHogAllFindTheChannel) {
  constexpr int kCrowds = 32;
  for (const std::string transport : {"shm", "udp_loopback"}) {
    TempDir dir("chaos_crowds_" + transport);
    const fs::path scenario = dir.path() / "crowds.json";
    json s = read_json(std::string(RUNTIME_SCENARIO_DIR) + "/runtime_inject.json");
    s["base"]["timing"]["horizon"] = 1200;  // outlasts the crowds; stopped after them
    std::ofstream(scenario) << s.dump();
    const fs::path out = dir.path() / "run";
    Child run({kBin + "/otaform", "run", scenario.string(), "--out", out.string(), "--domain", "87",
               "--transport", transport, "--real-time-factor", "1", "--no-plots"},
              dir.path() / "run.log");
    ASSERT_TRUE(wait_for_rows(out / "default" / "rounds.csv", 10, run)) << run.output();
    const int port_files_before = shm_port_files(87);
    Child hog({"/bin/sh", "-c", "exec yes > /dev/null"}, dir.path() / "hog.log");
    int failed = 0, rejoined = 0, accepted = 0;
    for (int crowd = 0; crowd < kCrowds; ++crowd) {
      std::vector<std::unique_ptr<Child>> injects;
      for (int i = 0; i < 16; ++i) {
        injects.push_back(std::make_unique<Child>(
            std::vector<std::string>{kBin + "/otaform", "inject", "--deployment", out.string(),
                                     "--timeout", "10", R"({"impairments": {"dropout": 0}})"},
            dir.path() / ("inject-" + std::to_string(crowd) + "-" + std::to_string(i) + ".log")));
      }
      for (auto& inject : injects) {
        const int code = inject->wait(milliseconds(60000));
        const std::string said = inject->output();
        // Answered: accepted (exit 0), or past the channel's 256 commands a run refused as such
        // (exit 1): either way it found the channel. Not found: exit 3.
        const bool refused_as_full =
            code == 1 &&
            said.find("has accepted 256 commands, the most one run takes") != std::string::npos;
        if (code == 0) ++accepted;
        if (code != 0 && !refused_as_full) {
          ++failed;
          ADD_FAILURE() << transport << ": an inject of crowd " << crowd << " exited " << code
                        << ":\n"
                        << said;
        }
        if (said.find("joining again") != std::string::npos) ++rejoined;
      }
    }
    EXPECT_EQ(accepted, 256) << transport << ": the channel takes 256 commands a run";
    hog.stop(milliseconds(5000));
    const int port_files_after = shm_port_files(87);
    EXPECT_EQ(port_files_after, port_files_before) << transport;
    EXPECT_EQ(run.stop(milliseconds(30000)), 130) << run.output();
    std::cout << "[ crowds ] " << transport << ": " << kCrowds * 16 << " injects, " << accepted
              << " accepted, " << failed << " not answered, " << rejoined
              << " joined again; shm port files of the domain " << port_files_before << " before, "
              << port_files_after << " after\n";
  }
}

}  // namespace
