// scale_bench: the distributed runtime against the swarm size. For each n it writes a scenario
// (n single integrators, Erdos-Renyi with mean in-degree 4, T = 0.1), runs it with `otaform run`
// (n + 2 processes over Fast DDS on this machine) and prints, from the run's summary.json, the
// round latency percentiles, the DDS traffic per round and the start-up time, side by side.
//
//   build/bin/scale_bench                       n = 6, 12, 25, 50
//   build/bin/scale_bench --n 6,25,100 --rounds 100 --transport udp_loopback
//   build/bin/scale_bench --n 25,50 --transport udp_loopback --discovery multicast,server
//   build/bin/scale_bench --n 25,50 --agents-per-process 1,5,25
//
// --agents-per-process K1,K2,...: each n is run once per K (`otaform run --agents-per-process
// K`: n / K agent processes hosting K agents each, rounded up); the floor, whose layout is one
// process per agent, is run once per n and printed beside every K.
//
// agt_MB, ch_MB, orc_MB: the peak resident set of the largest agent process, of the channel
// and of the orchestrator (the launcher's DIR/processes.json, wait4's ru_maxrss).
//
// --discovery server: the orchestrator is the discovery server (--discovery-server
// 0.0.0.0:PORT) and every other process its client; discovery_s is the orchestrator's
// summary.json discovery_ms (joining the domain to every process ready and matched).
//
// Beside each otaform run, the raw DDS floor of the same n, transport and discovery
// (bench/dds_floor.cc: the same processes, messages, QoS and dataflow, no otaform logic) and the
// ratio otaform / floor of the p50 and p99 round latency; --no-floor leaves it out.
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench/scale_scenario.h"
#include "runtime/dds_options.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string self_dir() { return fs::canonical("/proc/self/exe").parent_path().string(); }

/// `command`'s exit code (-1 when it did not exit normally).
int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The floor's result (dds_floor prints one JSON line), or null when it failed.
json run_floor(int n, int rounds, int domain, const std::string& transport,
               const std::string& server, const fs::path& out) {
  const std::string cmd = "'" + self_dir() + "/dds_floor' --n " + std::to_string(n) + " --rounds " +
                          std::to_string(rounds) + " --domain " + std::to_string(domain) +
                          " --transport " + transport + server + " > '" + out.string() + "' 2> '" +
                          out.string() + ".log'";
  if (shell(cmd) != 0) return nullptr;
  // Its result is its one JSON line; the participants' log lines (discovery) come before it.
  std::ifstream in(out);
  json result;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.front() == '{') result = json::parse(line, nullptr, false);
  }
  return result;
}

}  // namespace

/// Peak resident sets from the launcher's DIR/processes.json, in MiB: the largest agent
/// process's, the channel's and the orchestrator's (-1 where missing).
struct PeakRss {
  double agent_mb = -1.0;
  double channel_mb = -1.0;
  double orchestrator_mb = -1.0;
};

PeakRss peak_rss(const fs::path& record) {
  PeakRss rss;
  std::ifstream in(record);
  const json processes = json::parse(in, nullptr, false);
  if (!processes.is_object()) return rss;
  for (const json& p : processes.value("processes", json::array())) {
    const double mb = p.value("max_rss_kb", 0.0) / 1024.0;
    const std::string name = p.value("name", "");
    if (name == "channel") {
      rss.channel_mb = mb;
    } else if (name == "orchestrator") {
      rss.orchestrator_mb = mb;
    } else {
      rss.agent_mb = std::max(rss.agent_mb, mb);
    }
  }
  return rss;
}

int main(int argc, char** argv) {
  CLI::App app{"scale_bench: otaform run against the swarm size n"};
  std::vector<int> sizes = {6, 12, 25, 50};
  int rounds = 50;
  int domain = 185;
  std::string transport = "shm";
  std::vector<std::string> discoveries = {"multicast"};
  bool no_floor = false;
  std::vector<int> per_process = {1};
  // Up to the dense limit (config/limits.h): the scale scenario's erdos_renyi kind. n > 500
  // wants --agents-per-process (the floor, one process per agent, goes to 1000: --no-floor).
  app.add_option("--n", sizes, "Swarm sizes")->delimiter(',')->check(CLI::Range(2, 2048));
  app.add_option("--rounds", rounds, "Rounds per run")->check(CLI::Range(1, 100000));
  otaform::runtime::add_domain_option(app, domain, "default: " + std::to_string(domain));
  app.add_option("--transport", transport, "shm or udp_loopback")
      ->check(CLI::IsMember({"shm", "udp_loopback"}));
  app.add_option("--discovery", discoveries,
                 "multicast (simple discovery) and/or server (the orchestrator serves), each run "
                 "at every n; server needs --transport udp_loopback")
      ->delimiter(',')
      ->check(CLI::IsMember({"multicast", "server"}));
  app.add_option("--agents-per-process", per_process,
                 "Agents per agent process, each run at every n (default 1)")
      ->delimiter(',')
      ->check(CLI::Range(1, 2048));
  std::optional<int> start_gap;
  app.add_option("--start-gap", start_gap,
                 "otaform run --start-gap MS (default: the launcher's, 40 ms from 64 agent "
                 "processes on)")
      ->check(CLI::Range(0, 10000));
  app.add_flag("--no-floor", no_floor, "do not run the raw DDS floor (bench/dds_floor.cc) beside");
  CLI11_PARSE(app, argc, argv);
  for (const auto& d : discoveries) {
    if (d == "server" && transport == "shm") {
      std::fprintf(stderr, "--discovery server needs --transport udp_loopback\n");
      return 2;
    }
  }

  const fs::path work =
      fs::temp_directory_path() / ("otaform_scale_bench_" + std::to_string(getpid()));
  fs::create_directories(work);
  std::printf("%5s %3s %9s | %8s %8s %8s %8s %8s %8s %8s %6s %6s %6s | %8s %8s %8s | %6s %6s\n",
              "n", "K", "discovery", "disc_s", "start_s", "p50_ms", "p90_ms", "p99_ms", "kB/rnd",
              "smp/rnd", "agt_MB", "ch_MB", "orc_MB", "disc_s", "p50_ms", "p99_ms", "p50_x",
              "p99_x");
  std::printf("%5s %3s %9s | %-83s | %-26s | %s\n", "", "", "", "otaform run", "raw DDS floor",
              "otaform / floor");
  int failures = 0;
  for (int n : sizes) {
    for (const std::string& discovery : discoveries) {
      const fs::path file = work / ("scale" + std::to_string(n) + ".json");
      const std::string server =
          discovery == "server" ? " --discovery-server 0.0.0.0:" + std::to_string(12000 + domain)
                                : std::string();
      std::ofstream(file) << otaform::bench::scale_scenario(n, rounds).dump(2);
      json floor;  // run once per n and discovery, beside the first K
      for (const int k : per_process) {
        const std::string tag = std::to_string(n) + "_" + discovery + "_k" + std::to_string(k);
        const fs::path out = work / ("out" + tag);
        const std::string cmd =
            "'" + self_dir() + "/otaform' --log-level warn run '" + file.string() + "' --out '" +
            out.string() + "' --no-plots --domain " + std::to_string(domain) + " --transport " +
            transport + server + " --agents-per-process " + std::to_string(k) +
            (start_gap ? " --start-gap " + std::to_string(*start_gap) : std::string()) +
            " --discovery-timeout 300 > '" + out.string() + ".log' 2>&1";
        const auto start = std::chrono::steady_clock::now();
        const int code = shell(cmd);
        const double total_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (code != 0) {
          std::printf("%5d %3d %9s failed (exit %d), log %s.log\n", n, k, discovery.c_str(), code,
                      out.string().c_str());
          ++failures;
          continue;
        }
        std::ifstream in(out / "summary.json");
        const json summary = json::parse(in);
        const json run = summary["runs"][0];
        const double discovery_s = summary.value("discovery_ms", -1000.0) / 1000.0;
        const json& lat = run["round_latency_ms"];
        const double run_s = run["wall_ms"].get<double>() / 1000.0;
        const double kb = run["dds_traffic"]["bytes"].get<double>() / 1024.0 / rounds;
        const double samples = run["dds_traffic"]["samples"].get<double>() / rounds;
        const double p50 = lat["p50"].get<double>();
        const double p99 = lat["p99"].get<double>();
        const PeakRss rss = peak_rss(out / "processes.json");
        std::printf("%5d %3d %9s | %8.2f %8.2f %8.3f %8.3f %8.3f %8.1f %8.1f %6.1f %6.1f %6.1f |",
                    n, k, discovery.c_str(), discovery_s, total_s - run_s, p50,
                    lat["p90"].get<double>(), p99, kb, samples, rss.agent_mb, rss.channel_mb,
                    rss.orchestrator_mb);
        if (no_floor) {
          std::printf("\n");
          std::fflush(stdout);
          continue;
        }
        const fs::path floor_out = work / ("floor" + std::to_string(n) + "_" + discovery);
        if (floor.is_null()) {
          floor = run_floor(n, rounds, domain, transport, server, floor_out);
          if (floor.is_null() || floor.is_discarded()) {
            std::printf(" failed (%s.log)\n", floor_out.c_str());
            ++failures;
            floor = json::object();  // not run again at the next K
            continue;
          }
        }
        if (!floor.contains("round_latency_ms")) {
          std::printf(" (floor failed)\n");
          continue;
        }
        const json& fl = floor["round_latency_ms"];
        const double f50 = fl["p50"].get<double>();
        const double f99 = fl["p99"].get<double>();
        std::printf(" %8.2f %8.3f %8.3f | %6.2f %6.2f\n",
                    floor["discovery_ms"].get<double>() / 1000.0, f50, f99, p50 / f50, p99 / f99);
        std::fflush(stdout);
      }
    }
  }
  std::printf(
      "(startup_s: whole `otaform run` wall time minus the run's own, i.e. process start,\n"
      " discovery, handshake, analysis; outputs in %s)\n",
      work.string().c_str());
  return failures == 0 ? 0 : 1;
}
