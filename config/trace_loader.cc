#include "config/trace_loader.h"

#include <cmath>
#include <vector>

#include "config/embedded_schemas.h"
#include "config/json_file.h"
#include "config/limits.h"
#include "config/scenario_error.h"

namespace otaform::config {
namespace {

using nlohmann::json;

/// `value` must hold `size` entries; `count` names that number ("n = 6", "3 (x, y and the
/// normalization slot)") in the error.
void check_size(const json& value, const JsonPath& path, std::size_t size, const std::string& count,
                const char* what) {
  if (value.size() != size) {
    throw_at(path, value,
             "expected " + count + " " + what + ", found " + std::to_string(value.size()));
  }
}

std::string agents(std::size_t n) { return "n = " + std::to_string(n); }

core::Matrix parse_round(const json& xi, const JsonPath& path, int n) {
  const auto size = static_cast<std::size_t>(n);
  check_size(xi, path, size, agents(size), "rows");
  // Every row's size before the n x n matrix is allocated: a short file of n empty rows must not
  // allocate n^2 coefficients.
  for (int i = 0; i < n; ++i) check_size(xi.at(i), path[i], size, agents(size), "coefficients");
  core::Matrix matrix(n, n);
  for (int i = 0; i < n; ++i) {
    const json& row = xi.at(i);
    for (int j = 0; j < n; ++j) matrix(i, j) = row.at(j).get<double>();
  }
  return matrix;
}

std::vector<int> parse_groups(const json& groups, const JsonPath& path, int n) {
  check_size(groups, path, static_cast<std::size_t>(n), agents(static_cast<std::size_t>(n)),
             "group indices");
  std::vector<int> out;
  for (int i = 0; i < n; ++i) {
    out.push_back(static_cast<int>(checked_integer(groups.at(i), path[i], 0, kMaxDenseAgents - 1,
                                                   "expected a group index 0 <= g < n")));
  }
  return out;
}

core::Matrix parse_noise(const json& noise, const JsonPath& path, int n) {
  const auto size = static_cast<std::size_t>(n);
  check_size(noise, path, size, agents(size), "rows");
  for (int i = 0; i < n; ++i) {
    check_size(noise.at(i), path[i], static_cast<std::size_t>(core::kSlots),
               std::to_string(core::kSlots) + " (x, y, normalization)", "noise values");
  }
  core::Matrix matrix(n, core::kSlots);
  for (int i = 0; i < n; ++i) {
    for (int s = 0; s < core::kSlots; ++s) {
      const json& value = noise.at(i).at(s);
      matrix(i, s) = value.get<double>();
      if (!std::isfinite(matrix(i, s))) throw_at(path[i][s], value, "expected a finite number");
    }
  }
  return matrix;
}

}  // namespace

core::CoefficientTrace parse_trace(const nlohmann::json& doc, const std::string& source) {
  try {
    trace_file_validator().validate(doc, JsonPath());
    core::CoefficientTrace trace;
    trace.n = static_cast<int>(
        checked_integer(doc.at("n"), JsonPath("n"), 1, kMaxDenseAgents,
                        "expected an integer agent count in 1.." + std::to_string(kMaxDenseAgents) +
                            " (a trace's rounds are dense; docs/limits.md)"));
    const JsonPath rounds("rounds");
    const json& entries = doc.at("rounds");
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const json& round = entries.at(k);
      trace.rounds.push_back(parse_round(round.at("xi"), rounds[k] / "xi", trace.n));
      if (const auto g = round.find("groups"); g != round.end()) {
        trace.groups.resize(entries.size());
        trace.groups[k] = parse_groups(*g, rounds[k] / "groups", trace.n);
      }
      if (const auto z = round.find("noise"); z != round.end()) {
        trace.noise.resize(entries.size());
        trace.noise[k] = parse_noise(*z, rounds[k] / "noise", trace.n);
      }
    }
    return trace;
  } catch (const ScenarioError& e) {
    throw in_file(e, source);
  }
}

void check_trace_duplex(const core::CoefficientTrace& trace, const core::DuplexSpec& duplex,
                        const std::string& source) {
  try {
    const JsonPath rounds("rounds");
    for (std::size_t k = 0; k < trace.rounds.size(); ++k) {
      const int round = static_cast<int>(k);
      if (!duplex.half()) {
        if (trace.groups_of(round)) {
          throw ScenarioError((rounds[k] / "groups").str(), "",
                              "expected no groups: the run is full duplex (channel.duplex.groups "
                              "= 1); set channel.duplex.groups >= 2 to replay them");
        }
        const core::Matrix& xi = trace.rounds[k];
        for (Eigen::Index i = 0; i < xi.rows(); ++i) {
          if (!(xi(i, i) > 0.0)) {
            // The schema keeps coefficients in [0, 1]: a diagonal that is not > 0 is a zero, shown
            // as the file most likely spells it.
            throw_at((rounds[k] / "xi")[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)],
                     xi(i, i) == 0.0 ? json(0) : json(xi(i, i)),
                     "expected a diagonal coefficient > 0 (every receiver hears itself under "
                     "full duplex; with channel.duplex.groups >= 2 the diagonal is not used)");
          }
        }
        continue;
      }
      if (const std::vector<int>* groups = trace.groups_of(round)) {
        for (std::size_t i = 0; i < groups->size(); ++i) {
          if ((*groups)[i] >= duplex.groups) {
            throw_at((rounds[k] / "groups")[i], (*groups)[i],
                     "expected a group index 0 <= g < " + std::to_string(duplex.groups) +
                         " (channel.duplex.groups)");
          }
        }
      }
    }
  } catch (const ScenarioError& e) {
    throw in_file(e, source);
  }
}

core::CoefficientTrace load_trace(const std::filesystem::path& file) {
  return parse_trace(read_json_file(file, kMaxTraceBytes), file.string());
}

}  // namespace otaform::config
