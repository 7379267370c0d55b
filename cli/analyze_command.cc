#include "cli/analyze_command.h"

#include <spdlog/spdlog.h>

#include <memory>

#include "analysis/analyze.h"
#include "analysis/finish_output.h"
#include "runtime/exit_codes.h"

namespace otaform::cli {

void add_analyze_command(CLI::App& app, int& exit_code) {
  struct Options {
    std::string dir;
    analysis::AnalyzeOptions analyze;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "analyze",
      "What the paper's conditions certify for each run of an output directory: adds `theory` "
      "to summary.json, theory figures and report.html");
  cmd->add_option("dir", opt->dir, "Output directory of `otaform sim` or `otaform run`")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--max-window", opt->analyze.theory.max_window,
                  "Longest window L of the mixing curve (Assumption 2)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--sigma-grid", opt->analyze.theory.sigma_grid,
                  "Points of the sigma_min grid for Theorem 2")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("!--no-plots", opt->analyze.plots, "Skip the PNG figures");
  cmd->callback([opt, &exit_code]() {
    const auto result = analysis::analyze_directory(opt->dir, opt->analyze);
    analysis::log_theory(result.summary, result.warnings);
    spdlog::info("analyze: wrote {}/summary.json and report.html", opt->dir);
    exit_code = runtime::kExitOk;
  });
}

}  // namespace otaform::cli
