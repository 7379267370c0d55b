#include "config/embedded_schemas.h"

#include "scenario_schema_text.h"
#include "trace_schema_text.h"

namespace otaform::config {

std::string_view scenario_schema_text() { return kScenarioSchemaText; }
std::string_view trace_schema_text() { return kTraceSchemaText; }

const SchemaValidator& scenario_file_validator() {
  static const SchemaValidator validator(nlohmann::json::parse(scenario_schema_text()));
  return validator;
}

const SchemaValidator& run_validator() {
  static const SchemaValidator validator(nlohmann::json::parse(scenario_schema_text()), "run");
  return validator;
}

const SchemaValidator& channel_event_validator() {
  static const SchemaValidator validator(nlohmann::json::parse(scenario_schema_text()),
                                         "channel_event");
  return validator;
}

const SchemaValidator& trace_file_validator() {
  static const SchemaValidator validator(nlohmann::json::parse(trace_schema_text()));
  return validator;
}

}  // namespace otaform::config
