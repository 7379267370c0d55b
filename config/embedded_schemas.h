#pragma once
/// The JSON Schemas of scenario and trace files, embedded in the library at build time from
/// config/scenario.schema.json and config/trace.schema.json (so a binary works from anywhere),
/// and the validators built from them (parsed once, on first use).

#include <nlohmann/json.hpp>
#include <string_view>

#include "config/schema_validator.h"

namespace otaform::config {

/// The text of config/scenario.schema.json (e.g. for `otaform schema` or an editor).
std::string_view scenario_schema_text();
/// The text of config/trace.schema.json.
std::string_view trace_schema_text();

/// Validates whole scenario files.
const SchemaValidator& scenario_file_validator();
/// Validates one run document (the "run" definition: base, or base merged with an override).
const SchemaValidator& run_validator();
/// Validates one channel event (the "channel_event" definition: a timeline entry, an injection).
const SchemaValidator& channel_event_validator();
/// Validates trace files.
const SchemaValidator& trace_file_validator();

}  // namespace otaform::config
