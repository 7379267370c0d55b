#pragma once
/// A stable digest of a resolved scenario, so processes can check they run the same thing.

#include <cstdint>
#include <string>
#include <string_view>

#include "core/scenario.h"

namespace otaform::config {

/// 64-bit FNV-1a of `bytes`.
std::uint64_t fnv1a64(std::string_view bytes);

/// 16 lowercase hex digits: FNV-1a 64 of the canonical dump (sorted keys, shortest round-trip
/// numbers) of the scenario's name and seed and, per run, its label, slug, seed, resolved run
/// document and the contents of its trace (not the trace's path). Two processes reading the same
/// file from different paths agree; a change of any resolved value, seed or trace changes it;
/// formatting and explicitly written defaults do not.
std::string scenario_hash(const core::Scenario& scenario);

}  // namespace otaform::config
