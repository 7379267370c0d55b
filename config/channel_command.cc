#include "config/channel_command.h"

#include "config/embedded_schemas.h"
#include "config/json_file.h"
#include "config/run_resolver.h"
#include "config/scenario_error.h"
#include "config/trace_cache.h"
#include "core/schedule.h"

namespace otaform::config {
namespace {

void require_object(const nlohmann::json& event, const JsonPath& path) {
  if (!event.is_object()) {
    throw_at(path, event, "expected a channel event object, e.g. {\"coefficients\": {...}}");
  }
}

/// `event` (an object) as a timeline entry of `run`: the schema's defaults, its checks, then
/// resolve_channel_event's, every error under `path`.
core::ChannelEvent resolve_event_object(nlohmann::json event, const JsonPath& path,
                                        const core::RunSpec& run,
                                        const std::filesystem::path& base_dir) {
  channel_event_validator().apply_defaults(event);
  channel_event_validator().validate(event, path);
  TraceCache traces;
  return resolve_channel_event(event, path, run, base_dir, traces);
}

}  // namespace

core::ChannelEvent parse_channel_command(const std::string& body, const core::RunSpec& run,
                                         int next_round, const std::filesystem::path& base_dir) {
  const JsonPath path("command");
  if (body.size() > kMaxCommandBytes) {
    throw ScenarioError("command", "",
                        "a body of " + std::to_string(body.size()) + " bytes, expected at most " +
                            std::to_string(kMaxCommandBytes));
  }
  nlohmann::json event = parse_json_text(body, "command");
  require_object(event, path);
  if (const auto restore = event.find("restore"); restore != event.end()) {
    throw_at(path / "restore", *restore,
             "expected no restore in a command: a restore is recorded by a deployment when an "
             "agent rejoins (otaform-agent --rejoin), it cannot be injected (the running agents "
             "would not apply it)");
  }
  // An empty "leave" or "join" changes nothing either: accepted, it would count as an event of
  // its round, and its event_document ({"round": k}) would not read back as a command.
  bool changes = false;
  for (const auto& [key, value] : event.items()) {
    const bool empty_list = (key == "leave" || key == "join" || key == "late" || key == "held") &&
                            value.is_array() && value.empty();
    changes = changes || (key != "round" && key != "time" && !empty_list);
  }
  if (!changes) {
    throw_at(path, event,
             "expected at least one of \"topology\", \"coefficients\", \"impairments\", "
             "\"leave\", \"join\", \"late\", \"held\"");
  }
  const int rounds = core::Schedule(run.timing, run.seed).rounds();
  if (next_round >= rounds) {
    throw ScenarioError("command", "",
                        "no round left to apply it to: run " + run.slug + " has run all its " +
                            std::to_string(rounds) + " rounds");
  }
  if (!event.contains("round") && !event.contains("time")) event["round"] = next_round;
  core::ChannelEvent resolved = resolve_event_object(event, path, run, base_dir);
  if (resolved.round < next_round) {
    const bool by_round = event.contains("round");
    throw_at(path / (by_round ? "round" : "time"), event.at(by_round ? "round" : "time"),
             "expected a round >= " + std::to_string(next_round) +
                 (by_round ? std::string(" (rounds before it have been run)")
                           : " (the first t_k >= time is round " + std::to_string(resolved.round) +
                                 ", which has been run)"));
  }
  return resolved;
}

core::ChannelEvent parse_recorded_event(const nlohmann::json& document, const core::RunSpec& run,
                                        const std::filesystem::path& base_dir) {
  const JsonPath path("event");
  require_object(document, path);
  return resolve_event_object(document, path, run, base_dir);
}

}  // namespace otaform::config
