#pragma once
/// Coefficient trace files: {"n": N, "rounds": [{"xi": [[...N...], ... N rows]}, ...]} with
/// rounds[k].xi[i][j] = the coefficient from transmitter j to receiver i in round k (0 = no link;
/// the diagonal > 0; values in [0, 1]). Structure and ranges come from config/trace.schema.json;
/// the sizes (n rows of n) and the diagonal are checked here.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/scenario.h"

namespace otaform::config {

/// Reads and checks a trace file. Throws ScenarioError whose field path starts with the file
/// name: "t.json: rounds[3].xi[2][2] = 0, expected a diagonal coefficient > 0 (...)".
core::CoefficientTrace load_trace(const std::filesystem::path& file);

/// The same from a parsed document; `source` names it in errors (a file name).
core::CoefficientTrace parse_trace(const nlohmann::json& doc, const std::string& source);

}  // namespace otaform::config
