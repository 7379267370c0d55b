/// dds_roundtrip: hop latency of Broadcast -> Aggregate between two processes on this machine.
///
///   dds_roundtrip [--samples 5000] [--transport all|default|shm|udp_loopback] [--domain 180]
///
/// Starts a copy of itself as the echo (a stand-in channel service: it answers each Broadcast
/// of agent 0 with the Aggregate for receiver 0, which the ping reads through the content
/// filter "receiver = 0"). One sample is in flight at a time, as in a lockstep round. Both hops
/// are timed one-way on CLOCK_MONOTONIC, which the two processes share: the send times travel
/// in fields the echo ignores. Times are taken in the DDS callbacks, so thread hand-offs of the
/// processes are not counted. Prints p50 / p99 / max per hop and for the round trip.

#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bench/spawn_self.h"
#include "idl/participant.h"

namespace idl = otaform::idl;
using std::chrono::milliseconds;

namespace {

constexpr int kTimeoutMs = 20000;

double now_ns() {
  return static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::steady_clock::now().time_since_epoch())
                                 .count());
}

idl::ParticipantOptions options(const std::string& name, int domain, idl::Transport transport,
                                int swarm) {
  idl::ParticipantOptions opt;
  opt.name = name;
  opt.role = name == "bench-echo" ? idl::kRoleChannel : idl::kRoleAgent;
  opt.id = 0;
  opt.swarm_size = swarm;
  opt.domain = domain;
  opt.transport = transport;
  return opt;
}

/// The echo: Broadcast(round k) -> Aggregate(receiver i, round k) for i < fanout, carrying the
/// times.
int run_echo(int domain, idl::Transport transport, int fanout) {
  std::mutex mutex;
  std::condition_variable stop;
  bool stopping = false;
  idl::Participant node(options("bench-echo", domain, transport, fanout));
  auto& out = node.create_writer<idl::AggregateMsg>();
  node.create_reader<idl::BroadcastMsg>([&out, fanout](const idl::BroadcastMsg& b) {
    const double arrived = now_ns();
    idl::AggregateMsg a;
    a.run = b.run;
    a.round = b.round;
    a.t = b.heading;  // hop 1 sent
    a.t_next = arrived;
    a.nu << b.slots;
    a.valid = true;
    a.contributors = 1;
    for (int i = 0; i < fanout; ++i) {
      a.receiver = i;
      a.zeta.x() = now_ns();  // hop 2 sent
      out.write(a);
    }
  });
  node.create_reader<idl::ControlMsg>([&](const idl::ControlMsg&) {
    std::lock_guard<std::mutex> lock(mutex);
    stopping = true;
    stop.notify_all();
  });
  node.publish_status("ready");
  std::unique_lock<std::mutex> lock(mutex);
  return stop.wait_for(lock, milliseconds(10 * kTimeoutMs), [&] { return stopping; }) ? 0 : 3;
}

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
};

Percentiles percentiles(std::vector<double> us) {
  std::sort(us.begin(), us.end());
  auto at = [&us](double q) {
    return us[std::min(us.size() - 1,
                       static_cast<std::size_t>(q * static_cast<double>(us.size())))];
  };
  return {at(0.50), at(0.99), us.back()};
}

pid_t spawn_echo(int domain, idl::Transport transport, int fanout) {
  std::vector<std::string> args = {"--echo",
                                   "--domain",
                                   std::to_string(domain),
                                   "--transport",
                                   idl::transport_name(transport),
                                   "--fanout",
                                   std::to_string(fanout)};
  return otaform::bench::spawn_self(std::move(args));
}

struct Config {
  int samples = 5000;
  int warmup = 200;
  int fanout = 1;  ///< Aggregates per Broadcast, one per receiver 0..fanout-1
  bool filter = true;
};

/// Per-round times, in microseconds.
struct Timings {
  std::vector<double> hop1;  ///< Broadcast: ping -> echo
  std::vector<double> hop2;  ///< Aggregate: echo -> ping (the last of the round)
  std::vector<double> rtt;   ///< Broadcast sent -> last Aggregate of the round in
};

void print_row(const char* label, const char* what, const std::vector<double>& us) {
  const Percentiles p = percentiles(us);
  std::printf("%-13s %-28s p50 %8.1f us  p99 %8.1f us  max %9.1f us\n", label, what, p.p50, p.p99,
              p.max);
}

/// The ping: one round in flight at a time; returns false on a timeout.
bool run_ping(int domain, idl::Transport transport, const Config& cfg) {
  const pid_t echo = spawn_echo(domain, transport, cfg.fanout);
  if (echo < 0) return false;

  // Each reader sees its own receiver's Aggregate (filtered) or all of them (unfiltered).
  const int expected = cfg.filter ? cfg.fanout : cfg.fanout * cfg.fanout;
  std::mutex mutex;
  std::condition_variable answered;
  std::uint32_t round = 0;
  int arrivals = 0;
  double hop1 = 0, last_hop2 = 0, last_arrival = 0, sent = 0;
  Timings timings;

  bool ok = true;
  {
    idl::Participant node(options("bench-ping", domain, transport, cfg.fanout));
    auto& out = node.create_writer<idl::BroadcastMsg>();
    auto& control = node.create_writer<idl::ControlMsg>();
    auto on_aggregate = [&](const idl::AggregateMsg& a) {
      const double arrived = now_ns();
      std::lock_guard<std::mutex> lock(mutex);
      if (a.round != round) return;  // a transient-local replay of an earlier round
      hop1 = a.t_next - a.t;
      last_hop2 = arrived - a.zeta.x();
      last_arrival = arrived;
      if (++arrivals == expected) answered.notify_all();
    };
    std::vector<idl::Reader<idl::AggregateMsg>*> readers;
    for (int i = 0; i < cfg.fanout; ++i) {
      idl::ReaderOptions own;
      if (cfg.filter) own.receiver = i;
      readers.push_back(&node.create_reader<idl::AggregateMsg>(on_aggregate, own));
    }
    ok = node.wait_for_statuses({"bench-echo"}, milliseconds(kTimeoutMs)).empty() &&
         out.wait_for_readers(1, milliseconds(kTimeoutMs));
    for (auto* reader : readers) ok = ok && reader->wait_for_writers(1, milliseconds(kTimeoutMs));
    for (int k = 0; ok && k < cfg.warmup + cfg.samples; ++k) {
      idl::BroadcastMsg b;
      b.agent = 0;
      b.round = static_cast<std::uint32_t>(k);
      b.slots << 1.0, 2.0, 1.0;
      {
        std::lock_guard<std::mutex> lock(mutex);
        round = b.round;
        arrivals = 0;
        sent = now_ns();
      }
      b.heading = sent;
      out.write(b);
      std::unique_lock<std::mutex> lock(mutex);
      ok = answered.wait_for(lock, milliseconds(kTimeoutMs), [&] { return arrivals == expected; });
      if (ok && k >= cfg.warmup) {
        timings.hop1.push_back(hop1 / 1e3);
        timings.hop2.push_back(last_hop2 / 1e3);
        timings.rtt.push_back((last_arrival - sent) / 1e3);
      }
    }
    idl::ControlMsg stop;
    stop.command = "shutdown";
    control.write(stop);
    control.wait_for_readers(1, milliseconds(1000));
    std::this_thread::sleep_for(milliseconds(100));
  }
  int status = 0;
  ::waitpid(echo, &status, 0);
  const char* label = idl::transport_name(transport);
  if (!ok || timings.rtt.empty()) {
    std::printf("%-13s timed out\n", label);
    return false;
  }
  std::printf("%-13s %zu rounds, %d Aggregate(s) per Broadcast, %s\n", label, timings.rtt.size(),
              cfg.fanout, cfg.filter ? "content-filtered" : "unfiltered");
  print_row("", "hop Broadcast", timings.hop1);
  print_row("", "hop Aggregate (last)", timings.hop2);
  print_row("", "Broadcast -> all Aggregates", timings.rtt);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Config cfg;
  int domain = 180;
  std::string transport = "all";
  bool echo = false;
  bool no_filter = false;
  CLI::App app{"dds_roundtrip: Broadcast -> Aggregate hop latency between two processes"};
  app.add_option("--samples", cfg.samples, "timed rounds per transport");
  app.add_option("--warmup", cfg.warmup, "untimed rounds first");
  app.add_option("--fanout", cfg.fanout, "Aggregates per Broadcast (receivers 0..fanout-1)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--domain", domain, "DDS domain (each transport uses domain + its index)");
  app.add_option("--transport", transport, "all, default, shm or udp_loopback");
  app.add_flag("--no-filter", no_filter, "read the Aggregates without the content filter");
  app.add_flag("--echo", echo, "internal: run as the echo process");
  CLI11_PARSE(app, argc, argv);
  cfg.filter = !no_filter;
  try {
    if (echo) return run_echo(domain, idl::parse_transport(transport), cfg.fanout);
    std::vector<idl::Transport> transports;
    if (transport == "all") {
      transports = {idl::Transport::kDefault, idl::Transport::kSharedMemory,
                    idl::Transport::kUdpLoopback};
    } else {
      transports = {idl::parse_transport(transport)};
    }
    bool ok = true;
    for (std::size_t i = 0; i < transports.size(); ++i) {
      ok = run_ping(domain + static_cast<int>(i), transports[i], cfg) && ok;
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_roundtrip: %s\n", e.what());
    return 1;
  }
}
