#include "cli/sim_command.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>

#include "analysis/finish_output.h"
#include "analysis/scenario_record.h"
#include "cli/common_options.h"
#include "config/scenario_loader.h"
#include "core/schedule.h"
#include "output/directory_lock.h"
#include "output/output_directory.h"
#include "output/progress.h"
#include "runtime/exit_codes.h"
#include "sim/simulator.h"

namespace otaform::cli {
namespace {

int run_sim(const CommonOptions& opt) {
  const core::Scenario scenario = config::load_scenario(opt.scenario, opt.seed);
  const auto out_dir = opt.out_dir(scenario);
  spdlog::info("sim: scenario '{}' ({} runs, seed {}) -> {}", scenario.name, scenario.runs.size(),
               scenario.seed, out_dir.string());
  const output::DirectoryLock lock(out_dir, "otaform sim");  // before anything is written
  output::OutputDirectory out(out_dir, scenario, "sim");
  out.record_mcap(opt.mcap);
  analysis::write_scenario_record(out_dir, scenario);  // what runs, before anything ran
  const auto start = std::chrono::steady_clock::now();
  for (const auto& run : scenario.runs) {
    try {
      auto& recorder = out.begin_run(run);
      output::Progress progress(run.slug, core::Schedule(run.timing, run.seed).rounds());
      const auto run_start = std::chrono::steady_clock::now();
      sim::simulate_run(run, recorder, [&](int done, int /*total*/) { progress.update(done); });
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - run_start)
              .count();
      const auto summary = out.end_run({{"wall_ms", ms}});
      progress.finish(summary["outcome"].get<std::string>());
      analysis::log_run_summary(summary);
    } catch (const std::exception& e) {
      analysis::record_failure(out, scenario, "failed",
                               {{"reason", e.what()}, {"process", "otaform sim"}});
      throw;
    }
  }
  const double total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  out.summary().set("wall_ms", total_ms);
  spdlog::info("sim: {} runs in {:.1f} ms", scenario.runs.size(), total_ms);
  analysis::finish_output(out, scenario, opt.plots);
  return runtime::kExitOk;
}

}  // namespace

void add_sim_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<CommonOptions>();
  CLI::App* cmd = app.add_subcommand("sim", "Run every run of a scenario in one process (no DDS)");
  opt->add_to(*cmd);
  cmd->callback([opt, &exit_code]() { exit_code = run_sim(*opt); });
}

}  // namespace otaform::cli
