#include "analysis/finish_output.h"

#include <spdlog/spdlog.h>

#include <exception>
#include <sstream>

#include "analysis/analyze.h"
#include "analysis/scenario_record.h"
#include "output/file_io.h"

namespace otaform::analysis {

void finish_output(output::OutputDirectory& out, const core::Scenario& ran, bool plots) {
  warn_plot_failures(out.finish(plots));
  try {
    const AnalyzeResult analyzed = finish_analysis(out.dir(), ran, plots);
    log_theory(analyzed.summary, analyzed.warnings);
  } catch (const output::WriteError&) {
    throw;  // a file that cannot be written (a full disk) fails the run, with its name
  } catch (const std::exception& e) {
    spdlog::warn("analysis of {} failed: {}", out.dir().string(), e.what());
  }
  spdlog::info("wrote {}", out.summary().path().string());
}

void record_failure(output::OutputDirectory& out, const core::Scenario& ran,
                    const std::string& status, const nlohmann::json& failure) {
  try {
    out.fail(status, failure);
    write_scenario_record(out.dir(), ran);
  } catch (const std::exception& e) {
    spdlog::error("could not record the failure in {}: {}", out.dir().string(), e.what());
  }
}

void log_run_summary(const nlohmann::json& run) {
  spdlog::info("{}: {} (MSE {:.3e} -> {:.3e}), {} rounds in {:.0f} ms, OTA {} vs node-to-node {}",
               run["slug"].get<std::string>(), run["outcome"].get<std::string>(),
               run["mse_initial"].get<double>(), run["mse_final"].get<double>(),
               run["rounds"].get<int>(), run.value("wall_ms", 0.0),
               run["transmissions"]["ota"].get<long long>(),
               run["transmissions"]["node_to_node"].get<long long>());
}

void log_theory(const nlohmann::json& summary, const std::string& warnings) {
  for (const auto& run : summary["runs"]) {
    if (run.contains("theory")) spdlog::info("theory: {}", theory_line(run));
  }
  warn_plot_failures(warnings);
}

void warn_plot_failures(const std::string& errors) {
  std::istringstream lines(errors);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) spdlog::warn("plots: {}", line);
  }
}

}  // namespace otaform::analysis
