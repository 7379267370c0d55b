#pragma once
/// DIR/report.html: one self-contained page per output directory (inline CSS, figures embedded as
/// base64 PNG data URIs, no external resources), readable without otaform installed.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace otaform::analysis {

/// Writes DIR/report.html from the analyzed summary.json and the PNGs present in DIR.
/// Throws std::runtime_error when the file cannot be written.
void write_report(const std::filesystem::path& dir, const nlohmann::json& summary);

/// RFC 4648 base64 of `bytes`.
std::string base64(const std::string& bytes);

}  // namespace otaform::analysis
