// deadline_bench: the deadline clock against the real-time factor. For each scenario (the
// paper's, and the scale scenario of bench/scale_scenario.h at each --n) and each factor it runs
// `otaform run --clock deadline --real-time-factor F` (n + 2 processes over Fast DDS on this
// machine) and prints, from the run's summary.json, the deadline-miss rate (late broadcasts over
// n x rounds), the references held and the tick jitter against the wall clock, run by run; then
// the fastest factor of the list at which nothing was missed.
//
//   build/bin/deadline_bench                                  paper at 1, 10, 100; n = 6, 25
//   build/bin/deadline_bench --factors 1,10,100,200,500 --n 6,25 --rounds 200
//   build/bin/deadline_bench --no-paper --n 25 --factors 20,50
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/scale_scenario.h"
#include "runtime/dds_options.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string self_dir() { return fs::canonical("/proc/self/exe").parent_path().string(); }

/// Runs `scenario` at `factor`; prints one line per run. Returns the slots missed plus the
/// references held over every run, or -1 when the run failed.
long long measure(const std::string& name, const fs::path& scenario, double factor,
                  const fs::path& work, int domain) {
  const fs::path out = work / (name + "_x" + std::to_string(static_cast<long long>(factor)));
  const std::string cmd = "'" + self_dir() + "/otaform' --log-level warn run '" +
                          scenario.string() + "' --out '" + out.string() +
                          "' --no-plots --domain " + std::to_string(domain) +
                          " --clock deadline --real-time-factor " + std::to_string(factor) +
                          " --discovery-timeout 300 > '" + out.string() + ".log' 2>&1";
  const int code = std::system(cmd.c_str());
  if (code != 0) {
    std::printf("%-10s %8g failed (exit %d), log %s.log\n", name.c_str(), factor, WEXITSTATUS(code),
                out.string().c_str());
    return -1;
  }
  std::ifstream in(out / "summary.json");
  const json summary = json::parse(in);
  long long missed = 0;
  for (const json& run : summary["runs"]) {
    const json& jitter = run["tick_jitter_ms"];
    const long long late = run["late_broadcasts"].get<long long>();
    const long long held = run["held_references"].get<long long>();
    missed += late + held;
    std::printf("%-10s %8g %-8s %6d %8lld %10.4f %8lld %9.3f %9.3f %9.3f\n", name.c_str(), factor,
                run["slug"].get<std::string>().c_str(), run["rounds"].get<int>(), late,
                run["deadline_miss_rate"].get<double>(), held, jitter["p50"].get<double>(),
                jitter["p99"].get<double>(), jitter["max"].get<double>());
  }
  std::fflush(stdout);
  return missed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"deadline_bench: otaform run --clock deadline against the real-time factor"};
  std::vector<double> factors = {1, 10, 100};
  std::vector<int> sizes = {6, 25};
  std::vector<double> search = {20, 50, 100, 200, 500, 1000};
  int rounds = 200;
  int domain = 184;
  bool no_paper = false;
  app.add_option("--factors", factors, "Real-time factors for the paper's scenario")
      ->delimiter(',')
      ->check(CLI::Range(1e-3, 1e6));
  app.add_option("--n", sizes, "Swarm sizes of the scale scenario")
      ->delimiter(',')
      ->check(CLI::Range(2, 500));
  app.add_option("--search", search,
                 "Factors tried in order at each --n, up to the first with a miss")
      ->delimiter(',')
      ->check(CLI::Range(1e-3, 1e6));
  app.add_option("--rounds", rounds, "Rounds of the scale scenario")->check(CLI::Range(1, 100000));
  otaform::runtime::add_domain_option(app, domain, "default: " + std::to_string(domain));
  app.add_flag("--no-paper", no_paper, "Skip the paper's scenario");
  CLI11_PARSE(app, argc, argv);

  const fs::path work =
      fs::temp_directory_path() / ("otaform_deadline_bench_" + std::to_string(getpid()));
  fs::create_directories(work);
  std::printf("%-10s %8s %-8s %6s %8s %10s %8s %9s %9s %9s\n", "scenario", "factor", "run",
              "rounds", "late", "miss_rate", "held", "jit_p50", "jit_p99", "jit_max");
  int failures = 0;
  if (!no_paper) {
    for (double f : factors) {
      if (measure("paper", OTAFORM_BENCH_PAPER_SCENARIO, f, work, domain) < 0) ++failures;
    }
  }
  for (int n : sizes) {
    const fs::path file = work / ("scale" + std::to_string(n) + ".json");
    std::ofstream(file) << otaform::bench::scale_scenario(n, rounds).dump(2);
    double fastest_clean = 0.0;
    for (double f : search) {
      const long long missed = measure("n=" + std::to_string(n), file, f, work, domain);
      if (missed < 0) ++failures;
      if (missed != 0) break;
      fastest_clean = f;
    }
    if (fastest_clean > 0.0) {
      std::printf("n = %d: nothing missed up to %g x real time (of %s)\n", n, fastest_clean,
                  "the --search factors");
    } else {
      std::printf("n = %d: slots missed already at %g x real time\n", n, search.front());
    }
  }
  std::printf(
      "(late: broadcasts that missed their slot; held: references held; jitter in ms of a tick\n"
      " sent against when it was due; outputs in %s)\n",
      work.string().c_str());
  return failures == 0 ? 0 : 1;
}
