#pragma once
/// Coefficient trace files: {"n": N, "rounds": [{"xi": [[...N...], ... N rows]}, ...]} with
/// rounds[k].xi[i][j] = the coefficient from transmitter j to receiver i in round k (0 = no link;
/// values in [0, 1]). A round may also hold "groups" (N half-duplex group indices) and "noise"
/// (N rows [x, y, normalization]: the total noise added to receiver i's sums). Structure and
/// ranges come from config/trace.schema.json; the sizes (n rows of n, n groups, n rows of 3) and
/// finiteness are checked here, the diagonal (> 0 under full duplex) and the groups against the
/// run's channel.duplex by check_trace_duplex.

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

/// Checks a loaded trace against the run's duplex: under full duplex every diagonal coefficient
/// is > 0 (every receiver hears itself) and no round carries groups; under half duplex (G >= 2)
/// every group index is < G. Throws ScenarioError located in `source` like load_trace.
void check_trace_duplex(const core::CoefficientTrace& trace, const core::DuplexSpec& duplex,
                        const std::string& source);

}  // namespace otaform::config
