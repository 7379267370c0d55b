/// swarm_bench: `otaform sim`'s work at swarm sizes 10^3..10^5, one child process per size: the
/// round (the channel's share of it apart), the post-run analysis (what summary.json's theory
/// costs), the child's peak RSS and the transmissions of both protocols, side by side.
///
///   swarm_bench [--agents 1000,10000,100000] [--rounds 5] [--model single_integrator|unicycle]
///               [--dt 0.01]
///
/// Each size runs in its own process (its peak RSS is its own): the same code path as
/// `otaform sim` (sim::simulate_run into an output::RunRecorder writing the CSVs, then the
/// analysis from those files), for bench/scale_scenario.h's swarm_scenario. bench/README.md.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>
#include <vector>

#include "analysis/run_data.h"
#include "analysis/run_theory.h"
#include "bench/scale_scenario.h"
#include "bench/spawn_self.h"
#include "config/scenario_loader.h"
#include "core/metrics.h"
#include "output/run_recorder.h"
#include "sim/simulator.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

namespace {

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // KiB on Linux
}

/// The recorder, timed: what writing an instant's rows costs.
class TimedSink final : public otaform::output::InstantSink {
 public:
  explicit TimedSink(otaform::output::InstantSink& inner) : inner_(inner) {}
  void record(const otaform::output::InstantRecord& instant) override {
    const auto start = Clock::now();
    inner_.record(instant);
    ms.push_back(ms_since(start));
  }
  std::vector<double> ms;

 private:
  otaform::output::InstantSink& inner_;
};

/// One size, in this process: the measurements as JSON in `result`.
int child(int n, int rounds, const std::string& model, double dt, const fs::path& result) {
  const fs::path dir = fs::temp_directory_path() / ("otaform_swarm_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const otaform::core::Scenario scenario =
      otaform::config::parse_scenario(otaform::bench::swarm_scenario(n, rounds, model, dt), ".");
  const otaform::core::RunSpec& run = scenario.runs.front();
  std::vector<double> round_ms, channel_ms;
  long long links = 0;
  long long entries = 0;
  json out;
  {
    otaform::output::RunRecorder recorder(dir, run);
    TimedSink timed(recorder);
    auto start = Clock::now();
    const auto observe = [&](int, const otaform::core::RoundOutcome& r) {
      channel_ms.push_back(ms_since(start));
      links += r.active_links;
      entries += r.weights.nonZeros();
    };
    const auto progress = [&](int, int) {
      round_ms.push_back(ms_since(start));
      start = Clock::now();
    };
    const auto sim_start = Clock::now();
    otaform::sim::simulate_run(run, timed, progress, observe);
    out["sim_ms"] = ms_since(sim_start);
    out["record_ms_p50"] = median(timed.ms);
    out["ota"] = recorder.transmissions().ota;
    out["node_to_node"] = recorder.transmissions().node_to_node;
  }
  out["sim_rss_mib"] = peak_rss_mib();
  const fs::path run_dir = dir / run.slug;
  const auto analysis_start = Clock::now();
  const otaform::analysis::RunData data = otaform::analysis::load_run_data(run_dir);
  const double load_ms = ms_since(analysis_start);
  const otaform::analysis::RunTheory theory = otaform::analysis::compute_run_theory(run, data);
  out["n"] = n;
  out["rounds"] = rounds;
  out["model"] = model;
  out["dt"] = dt;
  out["round_ms_p50"] = median(round_ms);
  out["channel_ms_p50"] = median(channel_ms);
  out["links_per_round"] = static_cast<double>(links) / rounds;
  out["h_entries_per_round"] = static_cast<double>(entries) / rounds;
  out["load_ms"] = load_ms;
  out["analysis_ms"] = ms_since(analysis_start);
  out["curve_windows"] = theory.curve.size();
  out["peak_rss_mib"] = peak_rss_mib();
  std::error_code ec;
  fs::remove_all(dir, ec);
  std::ofstream(result) << out.dump() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"otaform sim at swarm sizes 10^3..10^5: round, analysis, peak RSS, transmissions"};
  std::vector<int> sizes{1000, 10000, 100000};
  int rounds = 5;
  std::string model = "single_integrator";
  double dt = 0.01;
  int child_n = 0;
  std::string child_result;
  app.add_option("--agents", sizes, "Swarm sizes, comma separated")
      ->delimiter(',')
      ->check(CLI::Range(2, 1000000));
  app.add_option("--rounds", rounds, "Rounds per size")->check(CLI::Range(2, 1000));
  app.add_option("--model", model, "Agent dynamics")
      ->check(CLI::IsMember({"single_integrator", "unicycle"}));
  app.add_option("--dt", dt, "Integration step (s); the paper's 1e-3 makes 100 RK4 steps a round")
      ->check(CLI::Range(1e-5, 0.1));
  app.add_option("--child", child_n, "(internal) measure one size in this process");
  app.add_option("--result", child_result, "(internal) where the child writes its measurements");
  CLI11_PARSE(app, argc, argv);
  if (child_n > 0) return child(child_n, rounds, model, dt, child_result);

  std::printf("%-8s %-18s %6s %12s %12s %12s %12s %10s %12s %14s\n", "n", "model", "rounds",
              "round p50", "channel p50", "analysis", "windows", "peak RSS", "OTA/round",
              "n2n/round");
  for (int n : sizes) {
    const fs::path result = fs::temp_directory_path() /
                            ("otaform_swarm_result_" + std::to_string(::getpid()) + ".json");
    const pid_t pid = otaform::bench::spawn_self({"--child", std::to_string(n), "--rounds",
                                                  std::to_string(rounds), "--model", model, "--dt",
                                                  std::to_string(dt), "--result", result.string()});
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) ||
        WEXITSTATUS(status) != 0) {
      std::fprintf(stderr, "swarm_bench: the child for n = %d failed\n", n);
      return 1;
    }
    std::ifstream in(result);
    const json r = json::parse(in);
    fs::remove(result);
    std::printf("%-8d %-18s %6d %9.1f ms %9.1f ms %9.0f ms %12d %6.0f MiB %12.0f %14.0f\n", n,
                model.c_str(), rounds, r["round_ms_p50"].get<double>(),
                r["channel_ms_p50"].get<double>(), r["analysis_ms"].get<double>(),
                r["curve_windows"].get<int>(), r["peak_rss_mib"].get<double>(),
                r["ota"].get<double>() / rounds, r["node_to_node"].get<double>() / rounds);
    std::cout << "  " << r.dump() << "\n" << std::flush;
  }
  return 0;
}
