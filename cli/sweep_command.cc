#include "cli/sweep_command.h"

#include <spdlog/spdlog.h>

#include <memory>
#include <thread>

#include "analysis/finish_output.h"
#include "analysis/sweep.h"
#include "cli/common_options.h"
#include "output/progress.h"
#include "runtime/exit_codes.h"

namespace otaform::cli {
namespace {

struct SweepOptions {
  std::string file;
  std::string out;
  int threads = 0;
  bool keep_runs = false;
  bool plots = true;
};

int run_sweep_command(const SweepOptions& opt) {
  const analysis::SweepSpec spec = analysis::load_sweep(opt.file);
  const int threads = opt.threads > 0
                          ? opt.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::filesystem::path out =
      opt.out.empty() ? default_out_dir(spec.name, "sweep") : std::filesystem::path(opt.out);
  spdlog::info("sweep '{}': {} points ({} seeds each) on {} threads -> {}", spec.name,
               spec.points.size(), spec.seeds.size(), threads, out.string());
  output::Progress progress("sweep", static_cast<int>(spec.points.size()));
  const auto result = analysis::run_sweep(spec, out, threads, opt.keep_runs,
                                          [&](int done, int /*total*/) { progress.update(done); });
  progress.finish();
  analysis::write_sweep_csv(out, spec, result);
  int failed = 0;
  for (const auto& row : result.rows) {
    if (!row.error.empty()) {
      ++failed;
      spdlog::warn("sweep point failed: {}", row.error);
    }
  }
  // heatmap.png is named as written only when it is: a figure that failed is a warning.
  std::string plot_errors = opt.plots ? analysis::plot_heatmap(out, spec, result) : "";
  if (opt.plots) {
    const std::string floor = analysis::plot_floor(out, spec, result);
    plot_errors += plot_errors.empty() || floor.empty() ? floor : "\n" + floor;
  }
  analysis::warn_plot_failures(plot_errors);
  spdlog::info(
      "sweep: {} points in {:.2f} s wall on {} threads; the points' own times sum to {:.2f} s "
      "(parallel efficiency: {:.2f}x of one thread's work per wall second)",
      result.rows.size(), result.wall_s, result.threads, result.job_s,
      result.wall_s > 0 ? result.job_s / result.wall_s : 0.0);
  spdlog::info("sweep: wrote {}/sweep.csv{}", out.string(),
               opt.plots && plot_errors.empty() ? " and heatmap.png" : "");
  return failed == 0 ? runtime::kExitOk : runtime::kExitFailed;
}

}  // namespace

void add_sweep_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run a grid over scenario fields times seeds in process, in parallel");
  cmd->add_option("sweep", opt->file, "Sweep file (JSON, see docs/theory.md)")
      ->required()
      ->check(CLI::ExistingFile);
  add_out_option(*cmd, opt->out, "Output directory (default: out/<sweep name>)");
  cmd->add_option("--threads,-j", opt->threads,
                  "Worker threads (default: every core, std::thread::hardware_concurrency)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--keep-runs", opt->keep_runs, "Keep every point's CSV files under DIR/points/");
  cmd->add_flag("!--no-plots", opt->plots, "Skip heatmap.png");
  cmd->callback([opt, &exit_code]() { exit_code = run_sweep_command(*opt); });
}

}  // namespace otaform::cli
