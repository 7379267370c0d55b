#include "analysis/scenario_record.h"

#include <fstream>
#include <stdexcept>

#include "config/json_file.h"
#include "config/scenario_document.h"
#include "config/scenario_loader.h"
#include "output/file_io.h"

namespace otaform::analysis {
namespace {

/// Every "coefficients": {"file": ...} made absolute, so the record loads from any directory.
void absolute_trace_paths(nlohmann::json& j) {
  if (j.is_object()) {
    for (auto& [key, value] : j.items()) {
      constexpr const char* kFile = core::ModelTraits<core::TraceCoefficients>::kFileField;
      if (key == "coefficients" && value.is_object() && value.contains(kFile) &&
          value[kFile].is_string()) {
        value[kFile] = std::filesystem::absolute(value[kFile].get<std::string>()).string();
      }
      absolute_trace_paths(value);
    }
  } else if (j.is_array()) {
    for (auto& v : j) absolute_trace_paths(v);
  }
}

}  // namespace

void write_scenario_record(const std::filesystem::path& dir, const core::Scenario& scenario) {
  nlohmann::json doc = config::resolved_document(scenario);
  absolute_trace_paths(doc);
  std::filesystem::create_directories(dir);
  output::write_file_atomically(dir / "scenario.json", doc.dump(2) + '\n');
}

core::Scenario read_scenario_record(const std::filesystem::path& dir) {
  return config::parse_scenario(config::read_json_file(dir / "scenario.json"), dir);
}

}  // namespace otaform::analysis
