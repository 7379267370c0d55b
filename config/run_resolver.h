#pragma once
/// Turns one validated, defaulted run document (base, or base merged with a run's override) into
/// a core::RunSpec, checking what the schema cannot: T_min <= T_max, horizon >= T_max,
/// dt <= T_min, agent ids, and that a trace file exists, fits the swarm and is long enough.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "config/json_path.h"
#include "config/trace_cache.h"
#include "core/scenario.h"

namespace otaform::config {

struct RunContext {
  JsonPath path;                   ///< where the run document sits: "runs[1]" or "base"
  std::uint64_t seed = 1;          ///< the run's seed (draws of generators)
  std::filesystem::path base_dir;  ///< trace files are relative to it
};

/// Everything but label and slug. Throws ScenarioError naming the field under `context.path`.
core::RunSpec resolve_run(const nlohmann::json& run, const RunContext& context, TraceCache& traces);

/// One channel event of a run's timeline (validated and defaulted against the schema's
/// "channel_event"): its round ("round", or the first t_k >= "time", checked < the run's rounds),
/// topology, coefficients, impairments, leave, join, late and held (ids < n) and restore (ids < n,
/// each once, a state of the agent's dynamics' state_dim() and a reference, finite numbers).
/// Throws ScenarioError at `path`.
core::ChannelEvent resolve_channel_event(const nlohmann::json& event, const JsonPath& path,
                                         const core::RunSpec& run,
                                         const std::filesystem::path& base_dir, TraceCache& traces);

/// Upper bound on the rounds of a run: floor(horizon / T_min + 1e-9) (exact for a fixed T).
std::size_t max_rounds(const core::TimingSpec& timing);

}  // namespace otaform::config
