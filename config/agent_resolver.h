#pragma once
/// Expands a run's "agents" (explicit list or generator) into per-agent specs: every draw done,
/// every value a number, agents sorted by id.
///
/// Draws (counter-based, so they depend only on the seed and the agent index i, never on order):
///   position   RandomStream(seed, kInitialPosition, 0, i): x, then y, uniform in the box
///   heading    RandomStream(seed, kInitialHeading, 0, i)
///   parameter  RandomStream(seed, kGain, 0, i, j), j = the parameter's draw index in its
///              model's table entry (core/dynamics_models.h; listed in docs/platforms.md)
/// In an explicit list the agent index i is the agent's id.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "config/json_path.h"
#include "core/scenario.h"

namespace otaform::config {

/// `agents` is the "agents" value of a validated, defaulted run document at `path`. `fixed_T`
/// is the period when it is fixed (for mu = {"over_T": c}). Throws ScenarioError for ids other
/// than 0..n-1, intervals with lo > hi, over_T with a random T and a model no table entry has.
std::vector<core::AgentSpec> resolve_agents(const nlohmann::json& agents, const JsonPath& path,
                                            std::uint64_t seed, std::optional<double> fixed_T);

}  // namespace otaform::config
