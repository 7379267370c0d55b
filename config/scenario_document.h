#pragma once
/// Resolved scenarios written back as JSON: the canonical form behind scenario_hash, a record of
/// exactly what ran (e.g. next to a run's outputs), and a scenario file that loads back to the
/// same runs.

#include <nlohmann/json.hpp>

#include "core/scenario.h"

namespace otaform::config {

/// The run as a run document: explicit agents sorted by id, numbers only, every default written
/// out. Valid against the schema's "run" definition. A trace is referred to by its path.
nlohmann::json run_document(const core::RunSpec& run);

/// A timeline event as a scenario file writes it: {"round": k, ...} with only what it changes.
nlohmann::json event_document(const core::ChannelEvent& event);

/// A scenario file equivalent to `scenario`: base = the first run's document, and every run's
/// override = the merge patch from base to its own document. parse_scenario reads it back to the
/// same runs. Throws std::invalid_argument for a scenario without runs.
nlohmann::json resolved_document(const core::Scenario& scenario);

/// The trace as a trace file: {"n": N, "rounds": [{"xi": [[...], ...]}, ...]}.
nlohmann::json trace_document(const core::CoefficientTrace& trace);

/// The RFC 7386 merge patch that turns `source` into `target`: source.merge_patch(result) ==
/// target, for targets without null members.
nlohmann::json merge_diff(const nlohmann::json& source, const nlohmann::json& target);

}  // namespace otaform::config
