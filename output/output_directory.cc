#include "output/output_directory.h"

#include <stdexcept>

namespace otaform::output {

OutputDirectory::OutputDirectory(std::filesystem::path dir, const core::Scenario& scenario,
                                 std::string mode)
    : dir_(std::move(dir)),
      summary_(dir_, {{"scenario", scenario.name},
                      {"seed", scenario.seed},
                      {"scenario_hash", scenario.hash},
                      {"mode", std::move(mode)}}) {}

RunRecorder& OutputDirectory::begin_run(const core::RunSpec& run) {
  current_ = std::make_unique<RunRecorder>(dir_, run);
  plotted_.push_back({run.label, run.slug});
  return *current_;
}

nlohmann::json OutputDirectory::end_run(const nlohmann::json& extra) {
  if (!current_) throw std::logic_error("OutputDirectory::end_run without begin_run");
  nlohmann::json run = current_->summary(extra);
  current_.reset();
  summary_.add_run(run);
  return run;
}

std::string OutputDirectory::finish() { return plot_all(dir_, plotted_); }

}  // namespace otaform::output
