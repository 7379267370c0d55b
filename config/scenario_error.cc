#include "config/scenario_error.h"

#include <utility>

namespace otaform::config {
namespace {

std::string message(const std::string& field_path, const std::string& value,
                    const std::string& expectation) {
  const std::string where = field_path.empty() ? "(top level)" : field_path;
  return value.empty() ? where + ": " + expectation : where + " = " + value + ", " + expectation;
}

}  // namespace

ScenarioError::ScenarioError(std::string field_path, std::string value, std::string expectation)
    : std::runtime_error(message(field_path, value, expectation)),
      field_path_(std::move(field_path)),
      value_(std::move(value)),
      expectation_(std::move(expectation)) {}

std::string error_value_text(const nlohmann::json& value) {
  constexpr std::size_t kMaxLength = 80;
  std::string text = value.dump();
  if (text.size() > kMaxLength) {
    text = text.substr(0, kMaxLength - 3) + "...";
  }
  return text;
}

void throw_at(const JsonPath& path, const nlohmann::json& value, std::string expectation) {
  throw ScenarioError(path.str(), error_value_text(value), std::move(expectation));
}

ScenarioError in_file(const ScenarioError& error, const std::string& file) {
  const std::string where = error.field_path().empty() ? file : file + ": " + error.field_path();
  return ScenarioError(where, error.value(), error.expectation());
}

std::int64_t checked_integer(const nlohmann::json& value, const JsonPath& path, std::int64_t lo,
                             std::int64_t hi, const std::string& expectation) {
  bool ok = false;
  std::int64_t x = 0;
  if (value.is_number_unsigned()) {
    const auto u = value.get<std::uint64_t>();
    ok = u <= static_cast<std::uint64_t>(hi) && static_cast<std::int64_t>(u) >= lo;
    x = ok ? static_cast<std::int64_t>(u) : 0;
  } else if (value.is_number_integer()) {
    x = value.get<std::int64_t>();
    ok = x >= lo && x <= hi;
  }
  if (!ok) throw_at(path, value, expectation);
  return x;
}

}  // namespace otaform::config
