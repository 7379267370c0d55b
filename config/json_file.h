#pragma once
/// Reading a JSON file with errors that name the file and, for syntax errors, line, column and
/// byte.

#include <filesystem>
#include <nlohmann/json.hpp>

namespace otaform::config {

/// Throws ScenarioError (field path = the file name) when the file cannot be read or parsed.
nlohmann::json read_json_file(const std::filesystem::path& file);

}  // namespace otaform::config
