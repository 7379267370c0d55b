#pragma once
/// Scenario files (format: docs/scenarios.md; structure, ranges and defaults:
/// config/scenario.schema.json). A file holds a base run and optional named runs, each a JSON
/// merge patch (RFC 7386) over base; loading validates everything, expands every generator and
/// draw, and checks what the schema cannot, before anything runs.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/scenario.h"

namespace otaform::config {

/// A name that can be a folder of its own: 1 to 100 letters, digits, '.', '_' or '-', not "." or
/// ".." (run slugs; the scenario name when it names the default output folder). Checked without
/// std::regex, whose recursion a long string overflows.
bool file_system_safe(const std::string& name);

/// Reads, validates and resolves a scenario file; trace files are looked up relative to it.
/// `seed_override` replaces the scenario's seed and every run's seed. Sets Scenario::hash.
/// Throws ScenarioError: "runs[1].agents[3].dynamics.kappa = 1.2, expected 0 < kappa < 1"
/// (paths of a run are those of base merged with its override; with no "runs" array, "base."),
/// or "<file>: invalid JSON at line L, column C (byte B): ..." for syntax errors.
core::Scenario load_scenario(const std::filesystem::path& file,
                             std::optional<std::uint64_t> seed_override = {});

/// The same for a parsed document; trace files are looked up relative to `base_dir`.
core::Scenario parse_scenario(const nlohmann::json& doc, const std::filesystem::path& base_dir,
                              std::optional<std::uint64_t> seed_override = {});

/// Checks a --seed given on a command line: empty when it is an integer in [0, 2^63) (the range
/// a scenario file accepts), else the reason.
std::string seed_option_error(const std::string& text);

}  // namespace otaform::config
