#include "cli/sweep_command.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "analysis/finish_output.h"
#include "analysis/sweep.h"
#include "analysis/sweep_shard.h"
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
  analysis::SweepShard shard;  ///< --shard I/N; the whole sweep by default
};

struct MergeOptions {
  std::vector<std::string> shards;
  std::string out;
  bool plots = true;
};

/// heatmap.png and floor.png of `out` (as many as the sweep has): "" or the reasons.
std::string draw_sweep(const std::filesystem::path& out, const analysis::SweepSpec& spec,
                       const analysis::SweepResult& result) {
  std::string errors = analysis::plot_heatmap(out, spec, result);
  const std::string floor = analysis::plot_floor(out, spec, result);
  return errors + (errors.empty() || floor.empty() ? "" : "\n") + floor;
}

int run_sweep_command(const SweepOptions& opt) {
  const analysis::SweepSpec spec = analysis::load_sweep(opt.file);
  const int threads = opt.threads > 0
                          ? opt.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const std::filesystem::path out =
      opt.out.empty() ? default_out_dir(spec.name, "sweep") : std::filesystem::path(opt.out);
  const std::string part = opt.shard.whole()
                               ? std::string()
                               : fmt::format(", shard {}/{}", opt.shard.index, opt.shard.count);
  spdlog::info("sweep '{}': {} points ({} seeds each){} on {} threads -> {}", spec.name,
               spec.points.size(), spec.seeds.size(), part, threads, out.string());
  int mine = 0;
  for (const auto& p : spec.points) mine += opt.shard.has(p.index) ? 1 : 0;
  output::Progress progress("sweep", mine);
  const auto result = analysis::run_sweep(
      spec, out, threads, opt.keep_runs, [&](int done, int /*total*/) { progress.update(done); },
      opt.shard);
  progress.finish();
  analysis::write_sweep_csv(out, spec, result);
  analysis::write_sweep_timing(out, result);
  int failed = 0;
  for (const auto& row : result.rows) {
    if (!row.error.empty()) {
      ++failed;
      spdlog::warn("sweep point failed: {}", row.error);
    }
  }
  spdlog::info(
      "sweep: {} points in {:.2f} s wall on {} threads; the points' own times sum to {:.2f} s "
      "(parallel efficiency: {:.2f}x of one thread's work per wall second)",
      result.rows.size(), result.wall_s, result.threads, result.job_s,
      result.wall_s > 0 ? result.job_s / result.wall_s : 0.0);
  if (!opt.shard.whole()) {
    // A part of the sweep: no figure of its own; `otaform sweep merge` draws the whole.
    analysis::write_shard_record(out, spec, opt.shard);
    spdlog::info(
        "sweep: wrote {}/sweep.csv and shard.json (shard {}/{}: merge the {} shards with "
        "`otaform sweep merge DIR...`)",
        out.string(), opt.shard.index, opt.shard.count, opt.shard.count);
    return failed == 0 ? runtime::kExitOk : runtime::kExitFailed;
  }
  // heatmap.png is named as written only when it is: a figure that failed is a warning.
  const std::string plot_errors = opt.plots ? draw_sweep(out, spec, result) : "";
  analysis::warn_plot_failures(plot_errors);
  spdlog::info("sweep: wrote {}/sweep.csv{}", out.string(),
               opt.plots && plot_errors.empty() ? " and heatmap.png" : "");
  return failed == 0 ? runtime::kExitOk : runtime::kExitFailed;
}

int run_merge_command(const MergeOptions& opt) {
  std::vector<std::filesystem::path> dirs(opt.shards.begin(), opt.shards.end());
  analysis::MergedSweep merged;
  try {
    merged = analysis::merge_sweep_shards(dirs);
  } catch (const std::runtime_error& e) {
    spdlog::error("sweep merge: {}", e.what());
    return runtime::kExitInvalidScenario;
  }
  const std::filesystem::path out =
      opt.out.empty() ? default_out_dir(merged.spec.name, "sweep") : std::filesystem::path(opt.out);
  analysis::write_sweep_csv(out, merged.spec, merged.result);
  const std::string plot_errors = opt.plots ? draw_sweep(out, merged.spec, merged.result) : "";
  analysis::warn_plot_failures(plot_errors);
  int failed = 0;
  for (const auto& row : merged.result.rows) failed += row.error.empty() ? 0 : 1;
  spdlog::info("sweep merge: {} shards, {} points ({} failed) -> {}/sweep.csv{}", dirs.size(),
               merged.result.rows.size(), failed, out.string(),
               opt.plots && plot_errors.empty() ? " and heatmap.png" : "");
  return failed == 0 ? runtime::kExitOk : runtime::kExitFailed;
}

}  // namespace

void add_sweep_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run a grid over scenario fields times seeds in process, in parallel");
  cmd->add_option("sweep", opt->file, "Sweep file (JSON, see docs/theory.md)")
      ->check(CLI::ExistingFile);
  add_out_option(*cmd, opt->out, "Output directory (default: out/<sweep name>)");
  cmd->add_option("--threads,-j", opt->threads,
                  "Worker threads (default: every core, std::thread::hardware_concurrency)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--keep-runs", opt->keep_runs, "Keep every point's CSV files under DIR/points/");
  cmd->add_flag("!--no-plots", opt->plots, "Skip heatmap.png");
  cmd->add_option_function<std::string>(
         "--shard",
         [opt](const std::string& text) {
           if (const std::string why = analysis::parse_shard(text, opt->shard); !why.empty()) {
             throw CLI::ValidationError(why);
           }
         },
         "Run part I of N of the points (those whose index is I mod N) and write them with "
         "DIR/shard.json for `otaform sweep merge`; I may name an environment variable "
         "(JOB_COMPLETION_INDEX, SLURM_ARRAY_TASK_ID)")
      ->type_name("I/N");
  auto merge = std::make_shared<MergeOptions>();
  CLI::App* merge_cmd = cmd->add_subcommand(
      "merge",
      "Merge the shards of a sweep (`otaform sweep SWEEP --shard I/N`) into its "
      "sweep.csv and heatmap.png");
  merge_cmd->add_option("shards", merge->shards, "The shards' output directories")
      ->required()
      ->check(CLI::ExistingDirectory);
  add_out_option(*merge_cmd, merge->out, "Output directory (default: out/<sweep name>)");
  merge_cmd->add_flag("!--no-plots", merge->plots, "Skip heatmap.png");
  merge_cmd->callback([merge, &exit_code]() { exit_code = run_merge_command(*merge); });
  cmd->callback([opt, cmd, &exit_code]() {
    if (cmd->got_subcommand("merge")) return;
    if (opt->file.empty()) {
      throw CLI::RequiredError("sweep: the sweep file (or `otaform sweep merge DIR...`)",
                               CLI::ExitCodes::RequiredError);
    }
    exit_code = run_sweep_command(*opt);
  });
}

}  // namespace otaform::cli
