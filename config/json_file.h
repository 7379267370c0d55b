#pragma once
/// Reading JSON that may be hostile: scenario files, trace files, channel commands (otaform
/// inject). Errors name the file and, where they can, the field path, line and column. Refused
/// before anything else reads them (docs/limits.md):
///   - more than max_bytes (a file that is not a regular file: a FIFO, /dev/zero, a directory);
///   - nesting deeper than kMaxJsonDepth (what reads the document later recurses over it);
///   - a field twice in one object (the last one would win silently: "T": 0.1, "T": 0.2);
///   - a number beyond the range of a double (1e999), an integer beyond int64 (2^63 and up, also
///     written as an integer literal of more than 64 bits, which nlohmann reads as a double);
///   - anything that is not JSON.

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace otaform::config {

/// Deepest nesting of arrays and objects accepted (scenario files need about 8).
inline constexpr int kMaxJsonDepth = 64;
/// Largest scenario file (and scenario.json record) read.
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{16} << 20;
/// Largest coefficient trace file read (n x n matrices for every round).
inline constexpr std::size_t kMaxTraceBytes = std::size_t{512} << 20;
/// Largest Fast DDS XML profiles file accepted ($FASTRTPS_DEFAULT_PROFILES_FILE).
inline constexpr std::size_t kMaxProfilesBytes = std::size_t{4} << 20;

/// Empty when `file` is a regular file of at most max_bytes, else why not: "cannot open the file
/// (it does not exist)", "cannot open the file (File name too long)", "expected a regular file
/// (not a directory, FIFO, socket or device)", "expected a file of at most 16 MiB, it has N
/// bytes". Looks at the file without opening it (a FIFO without a writer would block the open,
/// /dev/zero never ends) and never throws: what every reader of a file a user names or an output
/// directory holds asks first (scenario, trace, sweep and summary files, CSVs, channel commands).
std::string regular_file_error(const std::filesystem::path& file, std::size_t max_bytes);

/// The bytes of `file`; throws ScenarioError (field path = the file name) with the reason of
/// regular_file_error, or when it cannot be read. The file is opened without blocking and checked
/// again once open, so a FIFO put in its place after the check is refused too.
std::string read_regular_file(const std::filesystem::path& file, std::size_t max_bytes);

/// Throws ScenarioError (field path = the file name) when the file cannot be read, is not a
/// regular file, is larger than max_bytes or is not acceptable JSON (see above).
nlohmann::json read_json_file(const std::filesystem::path& file,
                              std::size_t max_bytes = kMaxScenarioBytes);

/// Parses JSON text; errors throw ScenarioError at field path `where` (+ ": " + the path inside
/// the document where there is one): "invalid JSON at line L, column C (byte B): ...",
/// "duplicate field 'T'", "nesting deeper than 64 levels", "a number within +-1.8e308".
nlohmann::json parse_json_text(const std::string& text, const std::string& where,
                               std::size_t max_bytes = kMaxScenarioBytes);

}  // namespace otaform::config
