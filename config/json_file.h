#pragma once
/// Reading a JSON file with errors that name the file and, for syntax errors, line, column and
/// byte.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace otaform::config {

/// Throws ScenarioError (field path = the file name) when the file cannot be read or parsed.
nlohmann::json read_json_file(const std::filesystem::path& file);

/// Parses JSON text; syntax errors throw ScenarioError at field path `where` ("invalid JSON at
/// line L, column C (byte B): ...").
nlohmann::json parse_json_text(const std::string& text, const std::string& where);

}  // namespace otaform::config
