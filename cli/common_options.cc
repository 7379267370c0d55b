#include "cli/common_options.h"

#include <spdlog/spdlog.h>

#include <sstream>

#include "config/scenario_loader.h"

namespace otaform::cli {

void CommonOptions::add_to(CLI::App& cmd) {
  cmd.add_option("scenario", scenario, "Scenario file (JSON, see docs/scenarios.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd.add_option("--out,-o", out, "Output directory (default: out/<scenario name>)");
  cmd.add_option("--seed", seed, "Override the scenario's seed (every run's seed)")
      ->check(CLI::Validator([](std::string& s) { return config::seed_option_error(s); }, "SEED"));
  cmd.add_flag("!--no-plots", plots, "Skip the PNG figures");
}

std::filesystem::path CommonOptions::out_dir(const core::Scenario& s) const {
  return out.empty() ? std::filesystem::path("out") / s.name : std::filesystem::path(out);
}

void log_run_summary(const nlohmann::json& run) {
  spdlog::info("{}: {} (MSE {:.3e} -> {:.3e}), {} rounds, transmissions OTA {} vs node-to-node {}",
               run["slug"].get<std::string>(), run["outcome"].get<std::string>(),
               run["mse_initial"].get<double>(), run["mse_final"].get<double>(),
               run["rounds"].get<int>(), run["transmissions"]["ota"].get<long long>(),
               run["transmissions"]["node_to_node"].get<long long>());
}

void warn_plot_failures(const std::string& errors) {
  std::istringstream lines(errors);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) spdlog::warn("plots: {}", line);
  }
}

}  // namespace otaform::cli
