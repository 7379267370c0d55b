#include "config/scenario_hash.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <variant>

#include "config/scenario_document.h"

namespace otaform::config {
namespace {

std::string hex64(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

/// The trace's contents, not its path: the same trace read from elsewhere gives the same digest.
void digest_trace(const core::CoefficientSpec& spec, nlohmann::json& coefficients);

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

namespace {

void digest_trace(const core::CoefficientSpec& spec, nlohmann::json& coefficients) {
  const auto* replayed = std::get_if<core::TraceCoefficients>(&spec);
  if (!replayed || !replayed->trace) return;
  coefficients.erase(core::ModelTraits<core::TraceCoefficients>::kFileField);
  coefficients["trace_fnv1a64"] = hex64(fnv1a64(trace_document(*replayed->trace).dump()));
}

}  // namespace

std::string scenario_hash(const core::Scenario& scenario) {
  nlohmann::json runs = nlohmann::json::array();
  for (const core::RunSpec& run : scenario.runs) {
    nlohmann::json doc = run_document(run);
    digest_trace(run.channel.coefficients, doc["channel"]["coefficients"]);
    for (std::size_t e = 0; e < run.channel.timeline.size(); ++e) {
      const auto& event = run.channel.timeline[e];
      if (event.coefficients) {
        digest_trace(*event.coefficients, doc["channel"]["timeline"][e]["coefficients"]);
      }
    }
    runs.push_back({{"label", run.label}, {"slug", run.slug}, {"seed", run.seed}, {"run", doc}});
  }
  const nlohmann::json canonical = {{"format", "otaform-scenario/1"},
                                    {"name", scenario.name},
                                    {"seed", scenario.seed},
                                    {"runs", runs}};
  return hex64(fnv1a64(canonical.dump()));
}

}  // namespace otaform::config
