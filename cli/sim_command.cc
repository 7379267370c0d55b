#include "cli/sim_command.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>
#include <optional>
#include <thread>

#include "analysis/finish_output.h"
#include "analysis/scenario_record.h"
#include "cli/common_options.h"
#include "config/scenario_loader.h"
#include "core/schedule.h"
#include "output/directory_lock.h"
#include "output/live_server.h"
#include "output/output_directory.h"
#include "output/progress.h"
#include "runtime/exit_codes.h"
#include "runtime/interrupt.h"
#include "runtime/process_options.h"
#include "sim/simulator.h"

namespace otaform::cli {
namespace {

struct SimOptions : CommonOptions {
  /// t_k is recorded at the run's start + t_k / factor wall-clock seconds; 0: as fast as it goes.
  /// Unset: 1 (real time) with --live, else 0.
  std::optional<double> real_time_factor;
  double factor() const { return real_time_factor.value_or(live ? 1.0 : 0.0); }
};

/// Thrown out of a run by a SIGINT or SIGTERM (runtime::catch_interrupts), caught by run_sim.
struct Interrupted {
  int signal;
};

void stop_if_interrupted() {
  if (const int sig = runtime::interrupt_signal(); sig != 0) throw Interrupted{sig};
}

/// Sleeps until `when`, waking every 50 ms to stop at a SIGINT or SIGTERM.
void sleep_until(std::chrono::steady_clock::time_point when) {
  for (auto now = std::chrono::steady_clock::now(); now < when;
       now = std::chrono::steady_clock::now()) {
    std::this_thread::sleep_for(
        std::min<std::chrono::steady_clock::duration>(when - now, std::chrono::milliseconds(50)));
    stop_if_interrupted();
  }
}

/// The live view of `opt.live`, listening before anything runs; throws CLI::ValidationError
/// naming the port when it cannot.
std::unique_ptr<output::LiveServer> live_view(const SimOptions& opt) {
  if (!opt.live) return nullptr;
  try {
    return std::make_unique<output::LiveServer>(*opt.live, "otaform sim");
  } catch (const output::LiveServerError& e) {
    throw CLI::ValidationError("--live", e.what());
  }
}

int run_sim(const SimOptions& opt) {
  // Noted, not fatal: the run in progress stops at its next instant and is recorded interrupted
  // (summary.json "status", "failure" and the broken-off run, the reserve given back), as
  // `otaform run` does.
  runtime::catch_interrupts();
  const core::Scenario scenario = config::load_scenario(opt.scenario, opt.seed);
  const auto live = live_view(opt);
  const auto out_dir = opt.out_dir(scenario);
  spdlog::info("sim: scenario '{}' ({} runs, seed {}) -> {}", scenario.name, scenario.runs.size(),
               scenario.seed, out_dir.string());
  opt.check_output_space(scenario, out_dir, "sim");
  const output::DirectoryLock lock(out_dir, "otaform sim");  // before anything is written
  output::OutputDirectory out(out_dir, scenario, "sim");
  out.record_mcap(opt.mcap);
  out.stream_to(live.get());
  analysis::write_scenario_record(out_dir, scenario);  // what runs, before anything ran
  const auto start = std::chrono::steady_clock::now();
  const auto interrupted = [&](const Interrupted& i) {
    const std::string reason = runtime::interrupted_reason("otaform sim", i.signal);
    spdlog::warn("sim: {}", reason);
    analysis::record_failure(out, scenario, "interrupted",
                             {{"reason", reason}, {"process", "otaform sim"}});
    return runtime::kExitInterrupted;
  };
  for (const auto& run : scenario.runs) {
    try {
      auto& recorder = out.begin_run(run);
      const core::Schedule schedule(run.timing, run.seed);
      output::Progress progress(run.slug, schedule.rounds());
      const auto run_start = std::chrono::steady_clock::now();
      sim::simulate_run(run, recorder, [&](int done, int /*total*/) {
        progress.update(done);
        stop_if_interrupted();
        // Paced: instant `done` (recorded next) waits for its time on the wall clock.
        if (opt.factor() > 0.0) {
          sleep_until(run_start +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(schedule.t(done) / opt.factor())));
        }
      });
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - run_start)
              .count();
      const auto summary = out.end_run({{"wall_ms", ms}});
      progress.finish(summary["outcome"].get<std::string>());
      analysis::log_run_summary(summary);
    } catch (const Interrupted& i) {
      return interrupted(i);
    } catch (const std::exception& e) {
      analysis::record_failure(out, scenario, "failed",
                               {{"reason", e.what()}, {"process", "otaform sim"}});
      throw;
    }
  }
  const double total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  try {                     // a full disk here too leaves summary.json saying so, not "complete"
    stop_if_interrupted();  // every run is whole; the analysis and figures are not made
    out.summary().set("wall_ms", total_ms);
    spdlog::info("sim: {} runs in {:.1f} ms", scenario.runs.size(), total_ms);
    analysis::finish_output(out, scenario, opt.plots);
  } catch (const Interrupted& i) {
    return interrupted(i);
  } catch (const std::exception& e) {
    analysis::record_failure(out, scenario, "failed",
                             {{"reason", e.what()}, {"process", "otaform sim"}});
    throw;
  }
  return runtime::kExitOk;
}

}  // namespace

void add_sim_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<SimOptions>();
  CLI::App* cmd = app.add_subcommand("sim", "Run every run of a scenario in one process (no DDS)");
  opt->add_to(*cmd);
  cmd->add_option("--real-time-factor", opt->real_time_factor,
                  "Pace the simulator against the wall clock: instant t_k at the run's start + "
                  "t_k / factor (1 = real time; 0: as fast as it goes); default 1 with --live, "
                  "else 0")
      ->check(CLI::Validator([](std::string& v) { return runtime::real_time_factor_error(v); },
                             "FACTOR"));
  cmd->callback([opt, &exit_code]() { exit_code = run_sim(*opt); });
}

}  // namespace otaform::cli
