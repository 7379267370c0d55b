#pragma once
/// The one error type of config/: a scenario (or trace) file that cannot be run, named by the
/// offending field, its value and what was expected.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "config/json_path.h"

namespace otaform::config {

class ScenarioError : public std::runtime_error {
 public:
  /// what() reads "<field_path> = <value>, <expectation>", e.g.
  /// "runs[1].agents[3].dynamics.kappa = 1.2, expected 0 < kappa < 1", or
  /// "<field_path>: <expectation>" when there is no value to show
  /// ("base.timing: missing required field 'T'"). An empty field path reads "(top level)".
  ScenarioError(std::string field_path, std::string value, std::string expectation);

  /// Where: a field path ("runs[1].timing.T"), or a file name for file-level errors.
  const std::string& field_path() const noexcept { return field_path_; }
  /// The offending value as JSON text (long values shortened); empty when there is none.
  const std::string& value() const noexcept { return value_; }
  /// What was expected, e.g. "expected 0 < kappa < 1" or "unknown field 'kapa' (...)".
  const std::string& expectation() const noexcept { return expectation_; }

 private:
  std::string field_path_;
  std::string value_;
  std::string expectation_;
};

/// JSON text of `value` for an error message, shortened to about 80 characters.
std::string error_value_text(const nlohmann::json& value);

/// Throws ScenarioError(path, error_value_text(value), expectation).
[[noreturn]] void throw_at(const JsonPath& path, const nlohmann::json& value,
                           std::string expectation);

/// `value` (a JSON integer) read at its full width when it lies in [lo, hi]; else ScenarioError
/// at `path` with `expectation` (e.g. "expected an agent id in 0..5"): 4294967296 is out of range,
/// never 0 after a cut to 32 bits.
std::int64_t checked_integer(const nlohmann::json& value, const JsonPath& path, std::int64_t lo,
                             std::int64_t hi, const std::string& expectation);

/// The same error located in `file`: field path "<file>: <field path>" (or just "<file>").
ScenarioError in_file(const ScenarioError& error, const std::string& file);

}  // namespace otaform::config
