#pragma once
/// DIR/scenario.json: the resolved scenario of an output directory (every default and draw written
/// out), so `otaform analyze DIR` knows each run's dynamics and timing without the original file.
/// Written by `otaform sim` and by the orchestrator of `otaform run` through this one function.

#include <filesystem>

#include "core/scenario.h"

namespace otaform::analysis {

/// Writes config::resolved_document(scenario) to DIR/scenario.json, with trace files referred to
/// by absolute path. Throws std::runtime_error when the file cannot be written.
void write_scenario_record(const std::filesystem::path& dir, const core::Scenario& scenario);

/// Loads DIR/scenario.json back with config::parse_scenario (throws config::ScenarioError).
core::Scenario read_scenario_record(const std::filesystem::path& dir);

}  // namespace otaform::analysis
