#include "config/trace_loader.h"

#include "config/embedded_schemas.h"
#include "config/json_file.h"
#include "config/limits.h"
#include "config/scenario_error.h"

namespace otaform::config {
namespace {

using nlohmann::json;

void check_size(const json& value, const JsonPath& path, std::size_t n, const char* what) {
  if (value.size() != n) {
    throw_at(path, value,
             "expected n = " + std::to_string(n) + " " + what + ", found " +
                 std::to_string(value.size()));
  }
}

core::Matrix parse_round(const json& xi, const JsonPath& path, int n) {
  const auto size = static_cast<std::size_t>(n);
  check_size(xi, path, size, "rows");
  // Every row's size before the n x n matrix is allocated: a short file of n empty rows must not
  // allocate n^2 coefficients.
  for (int i = 0; i < n; ++i) check_size(xi.at(i), path[i], size, "coefficients");
  core::Matrix matrix(n, n);
  for (int i = 0; i < n; ++i) {
    const json& row = xi.at(i);
    for (int j = 0; j < n; ++j) matrix(i, j) = row.at(j).get<double>();
    if (!(matrix(i, i) > 0.0)) {
      throw_at(path[i][i], row.at(i),
               "expected a diagonal coefficient > 0 (every receiver hears itself)");
    }
  }
  return matrix;
}

}  // namespace

core::CoefficientTrace parse_trace(const nlohmann::json& doc, const std::string& source) {
  try {
    trace_file_validator().validate(doc, JsonPath());
    core::CoefficientTrace trace;
    trace.n =
        static_cast<int>(checked_integer(doc.at("n"), JsonPath("n"), 1, kMaxAgents,
                                         "expected an integer agent count in 1.." +
                                             std::to_string(kMaxAgents) + " (docs/limits.md)"));
    const JsonPath rounds("rounds");
    for (std::size_t k = 0; k < doc.at("rounds").size(); ++k) {
      trace.rounds.push_back(
          parse_round(doc.at("rounds").at(k).at("xi"), rounds[k] / "xi", trace.n));
    }
    return trace;
  } catch (const ScenarioError& e) {
    throw in_file(e, source);
  }
}

core::CoefficientTrace load_trace(const std::filesystem::path& file) {
  return parse_trace(read_json_file(file, kMaxTraceBytes), file.string());
}

}  // namespace otaform::config
