/// dds_floor: the raw DDS floor under `otaform run`. The same processes (a clock, a channel and n
/// agents, each its own process), the same transport, the same messages, QoS and content filter
/// (idl::Participant), the same dataflow, and no otaform logic: no flow integration, no channel
/// model, no inbox hand-off (every sample is answered in the DDS callback), no files.
///
///   dds_floor --n 25 --rounds 50 --domain 186 --transport shm        prints one JSON line
///
/// The dataflow is otaform's lockstep round:
///   clock    Tick(0); Tick(k+1) once ChannelReport(k) is in; takes every AgentReport
///   agent    Tick(0): AgentReport(0), Broadcast(0); Aggregate(k): Broadcast(k+1), AgentReport(k+1)
///   channel  Tick(k) and the n Broadcast(k): n Aggregates (receiver i, content-filtered; other
///            deliveries with --delivery), then
///            ChannelReport(k) with an H of as many entries as the scale scenario's (its mean
///            in-degree plus the receiver itself, a row; sent as otaform sends it, sparse)
/// Round latency is Tick(k) sent -> ChannelReport(k) in, as summary.json's round_latency_ms;
/// discovery is the clock joining -> every process ready and every Tick reader matched, as
/// summary.json's discovery_ms. scale_bench runs it beside `otaform run` and prints the ratio.
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bench/scale_scenario.h"
#include "bench/spawn_self.h"
#include "idl/participant.h"
#include "runtime/dds_options.h"
#include "runtime/deployment_check.h"

namespace idl = otaform::idl;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

namespace {

struct Config {
  int n = 6;
  int rounds = 50;
  int domain = 186;
  std::string transport = "shm";
  std::string discovery_server;  ///< "ADDR:PORT": the clock serves, the others are clients
  /// How the channel's aggregates reach their receivers: "filter" (one sample per receiver,
  /// each agent's reader filtered on the writer side to its own), "keyed" (one sample per
  /// receiver, no filter: every agent takes all n and keeps its own instance), "one" (one sample
  /// carrying all n aggregates, which every agent takes: idl::aggregates_for) or "auto" (what
  /// otaform's channel does with one agent a process: "one" while n x n <=
  /// runtime::kOneAggregateSampleEntries, else "filter").
  std::string delivery = "auto";
  milliseconds timeout{300000};
};

/// An H_k shaped like the scale scenario's: receiver i hears itself and the next d agents, d its
/// mean in-degree, each with weight 1 / (d + 1).
otaform::core::Matrix floor_weights(int n) {
  const int d =
      std::min(n - 1, static_cast<int>(std::lround(n * otaform::bench::scale_edge_probability(n))));
  otaform::core::Matrix h = otaform::core::Matrix::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int s = 0; s <= d; ++s) h(i, (i + s) % n) = 1.0 / (d + 1);
  }
  return h;
}

idl::ParticipantOptions options(const Config& cfg, const std::string& name, const char* role,
                                int id) {
  idl::ParticipantOptions opt;
  opt.name = name;
  opt.role = role;
  opt.id = id;
  opt.swarm_size = cfg.n;
  opt.domain = cfg.domain;
  opt.transport = idl::parse_transport(cfg.transport);
  opt.scenario_hash = "dds-floor-" + std::to_string(cfg.n);
  if (!cfg.discovery_server.empty()) {
    if (role == std::string(idl::kRoleOrchestrator)) {
      opt.serve_discovery = cfg.discovery_server;
    } else {
      const auto port = cfg.discovery_server.substr(cfg.discovery_server.find(':'));
      opt.discovery_servers = std::vector<std::string>{"127.0.0.1" + port};
    }
  }
  return opt;
}

/// Blocks until a Control arrives (or the timeout): what the agents and the channel do once
/// their callbacks are set up.
class Stop {
 public:
  void notify() {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
    cv_.notify_all();
  }
  bool wait(milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [this] { return stopped_; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopped_ = false;
};

int run_agent(const Config& cfg, int id) {
  Stop stop;
  idl::Participant node(options(cfg, "agent-" + std::to_string(id), idl::kRoleAgent, id));
  auto& broadcast = node.create_writer<idl::BroadcastMsg>();
  auto& report = node.create_writer<idl::AgentReportMsg>();
  std::mutex mutex;
  idl::BroadcastMsg b;
  b.agent = id;
  b.state = otaform::core::State::Zero(2);
  idl::AgentReportMsg r;
  r.agent = id;
  r.state = otaform::core::State::Zero(2);
  auto answer = [&](std::uint32_t round, double t) {
    std::lock_guard<std::mutex> lock(mutex);
    r.round = round;
    r.t = t;
    report.write(r);
    if (static_cast<int>(round) < cfg.rounds) {
      b.round = round;
      b.slots << 1.0 + id, 2.0, 1.0;
      broadcast.write(b);
    }
  };
  // As otaform's agents: only the Ticks an agent acts on reach it (ReaderOptions::agent_ticks).
  idl::ReaderOptions ticks;
  ticks.agent_ticks = true;
  node.create_reader<idl::TickMsg>(
      [&](const idl::TickMsg& tick) {
        if (tick.round == 0 && !tick.final) answer(0, tick.t);
      },
      ticks);
  idl::ReaderOptions own;
  if (cfg.delivery == "filter") own.receiver = id;
  node.create_reader<idl::AggregateMsg>(
      [&](const idl::AggregateMsg& a) {
        if (a.receiver <= id && id <= a.last()) answer(a.round + 1, a.t_next);
      },
      own);
  node.create_reader<idl::ControlMsg>([&](const idl::ControlMsg&) { stop.notify(); });
  node.publish_status("ready");
  return stop.wait(cfg.timeout) ? 0 : 3;
}

int run_channel(const Config& cfg) {
  Stop stop;
  idl::Participant node(options(cfg, "channel", idl::kRoleChannel, -1));
  auto& aggregate = node.create_writer<idl::AggregateMsg>();
  auto& report = node.create_writer<idl::ChannelReportMsg>();
  std::mutex mutex;
  std::map<std::uint32_t, int> broadcasts;  // round -> broadcasts in
  std::map<std::uint32_t, double> ticks;    // round -> t
  idl::ChannelReportMsg cr;
  cr.h = idl::sparse_weights(floor_weights(cfg.n));
  auto try_close = [&](std::uint32_t round) {  // with the mutex held
    const auto tick = ticks.find(round);
    if (tick == ticks.end() || broadcasts[round] < cfg.n) return;
    idl::AggregateMsg a;
    a.round = round;
    a.t = tick->second;
    a.t_next = tick->second + 0.1;
    a.valid = true;
    a.contributors = 4;
    a.nu << 1.0, 2.0, 1.0;
    if (cfg.delivery == "one") {
      const idl::AggregateValue value{a.nu, a.zeta, a.contributors, a.valid};
      aggregate.write(idl::aggregates_for(0, std::vector<idl::AggregateValue>(cfg.n, value), a));
    } else {
      for (int i = 0; i < cfg.n; ++i) {
        a.receiver = i;
        aggregate.write(a);
      }
    }
    cr.round = round;
    cr.transmitters = static_cast<std::uint32_t>(cfg.n);
    report.write(cr);
    ticks.erase(tick);
    broadcasts.erase(round);
  };
  node.create_reader<idl::TickMsg>([&](const idl::TickMsg& tick) {
    if (tick.final) return;
    std::lock_guard<std::mutex> lock(mutex);
    ticks[tick.round] = tick.t;
    try_close(tick.round);
  });
  node.create_reader<idl::BroadcastMsg>([&](const idl::BroadcastMsg& b) {
    std::lock_guard<std::mutex> lock(mutex);
    ++broadcasts[b.round];
    try_close(b.round);
  });
  node.create_reader<idl::ControlMsg>([&](const idl::ControlMsg&) { stop.notify(); });
  node.publish_status("ready");
  return stop.wait(cfg.timeout) ? 0 : 3;
}

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

/// Linear-interpolated percentile q of sorted `v`.
double percentile(const std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const double at = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(at);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

/// The clock: discovery, then the rounds; prints the result as one JSON line.
int run_clock(const Config& cfg) {
  const auto joined = Clock::now();
  idl::Participant node(options(cfg, "orchestrator", idl::kRoleOrchestrator, -1));
  auto& tick_writer = node.create_writer<idl::TickMsg>();
  auto& control = node.create_writer<idl::ControlMsg>();
  std::mutex mutex;
  std::condition_variable cv;
  int closed = -1;                       // the last round whose ChannelReport is in
  std::map<std::uint32_t, int> reports;  // instant -> AgentReports in
  node.create_reader<idl::ChannelReportMsg>([&](const idl::ChannelReportMsg& cr) {
    std::lock_guard<std::mutex> lock(mutex);
    closed = std::max(closed, static_cast<int>(cr.round));
    cv.notify_all();
  });
  node.create_reader<idl::AgentReportMsg>([&](const idl::AgentReportMsg& r) {
    std::lock_guard<std::mutex> lock(mutex);
    ++reports[r.round];
    cv.notify_all();
  });
  std::vector<std::string> names = {"channel"};
  for (int i = 0; i < cfg.n; ++i) names.push_back("agent-" + std::to_string(i));
  const bool ready = node.wait_for_statuses(names, cfg.timeout).empty() &&
                     tick_writer.wait_for_readers(cfg.n + 1, cfg.timeout);
  const auto start = Clock::now();
  nlohmann::json result = {{"n", cfg.n}, {"discovery_ms", ms_between(joined, start)}};
  std::vector<double> latencies;
  bool ok = ready;
  for (int k = 0; ok && k < cfg.rounds; ++k) {
    idl::TickMsg tick;
    tick.round = static_cast<std::uint32_t>(k);
    tick.t = 0.1 * k;
    tick.t_next = 0.1 * (k + 1);
    const auto sent = Clock::now();
    tick_writer.write(tick);
    std::unique_lock<std::mutex> lock(mutex);
    ok = cv.wait_for(lock, cfg.timeout, [&] { return closed >= k; });
    if (ok) latencies.push_back(ms_between(sent, Clock::now()));
  }
  if (ok) {  // the final instant: every agent's last report
    std::unique_lock<std::mutex> lock(mutex);
    ok = cv.wait_for(lock, cfg.timeout,
                     [&] { return reports[static_cast<std::uint32_t>(cfg.rounds)] >= cfg.n; });
  }
  const auto end = Clock::now();
  idl::ControlMsg stop;
  stop.command = "shutdown";
  control.write(stop);
  std::this_thread::sleep_for(milliseconds(300));
  if (!ok) {
    std::fprintf(stderr, "dds_floor: %s at n = %d\n",
                 ready ? "a round timed out" : "discovery timed out", cfg.n);
    return 1;
  }
  std::sort(latencies.begin(), latencies.end());
  result["wall_ms"] = ms_between(start, end);
  result["round_latency_ms"] = {{"p50", percentile(latencies, 0.5)},
                                {"p90", percentile(latencies, 0.9)},
                                {"p99", percentile(latencies, 0.99)},
                                {"max", latencies.back()}};
  std::printf("%s\n", result.dump().c_str());
  return 0;
}

pid_t spawn(const Config& cfg, const std::string& role, int id) {
  std::vector<std::string> args = {"--role",      role,
                                   "--id",        std::to_string(id),
                                   "--n",         std::to_string(cfg.n),
                                   "--rounds",    std::to_string(cfg.rounds),
                                   "--domain",    std::to_string(cfg.domain),
                                   "--transport", cfg.transport,
                                   "--delivery",  cfg.delivery};
  if (!cfg.discovery_server.empty()) {
    args.push_back("--discovery-server");
    args.push_back(cfg.discovery_server);
  }
  return otaform::bench::spawn_self(std::move(args));
}

/// Starts the channel and the agents, runs the clock here, waits for them all.
int launch(const Config& cfg) {
  std::vector<pid_t> children;
  children.push_back(spawn(cfg, "channel", -1));
  for (int i = 0; i < cfg.n; ++i) children.push_back(spawn(cfg, "agent", i));
  int code = run_clock(cfg);
  for (pid_t pid : children) {
    int status = 0;
    if (pid > 0 &&
        (::waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)) {
      code = code == 0 ? 1 : code;
    }
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  Config cfg;
  std::string role = "launch";
  int id = -1;
  CLI::App app{"dds_floor: otaform's lockstep dataflow over bare Fast DDS, no otaform logic"};
  app.add_option("--n", cfg.n, "agents (processes)")->check(CLI::Range(1, 1000));
  app.add_option("--rounds", cfg.rounds, "rounds")->check(CLI::Range(1, 1000000));
  otaform::runtime::add_domain_option(app, cfg.domain, "default: " + std::to_string(cfg.domain));
  app.add_option("--transport", cfg.transport, "default, shm, udp_loopback or udp");
  app.add_option("--discovery-server", cfg.discovery_server,
                 "ADDR:PORT: the clock serves discovery, the others are its clients");
  app.add_option("--delivery", cfg.delivery,
                 "aggregates to their receivers: filter (a sample per receiver, filtered on the "
                 "writer side), keyed (a sample per receiver, no filter), one (one sample of all "
                 "n) or auto (otaform's choice: one up to n = 128, else filter)")
      ->check(CLI::IsMember({"auto", "filter", "keyed", "one"}));
  app.add_option("--role", role, "internal: launch, clock, channel or agent")
      ->check(CLI::IsMember({"launch", "clock", "channel", "agent"}));
  app.add_option("--id", id, "internal: the agent's id");
  CLI11_PARSE(app, argc, argv);
  if (cfg.delivery == "auto") {
    cfg.delivery = static_cast<long>(cfg.n) * cfg.n <= otaform::runtime::kOneAggregateSampleEntries
                       ? "one"
                       : "filter";
  }
  try {
    if (role == "agent") return run_agent(cfg, id);
    if (role == "channel") return run_channel(cfg);
    if (role == "clock") return run_clock(cfg);
    return launch(cfg);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_floor (%s): %s\n", role.c_str(), e.what());
    return 1;
  }
}
