#pragma once
/// Channel commands: what `otaform inject` sends to the channel service of a running deployment
/// (docs/channels.md, "Changing the channel of a running deployment"). A command is one timeline
/// event as JSON, e.g. {"coefficients": {"kind": "rayleigh"}} or {"leave": [3], "round": 120};
/// without "round" and "time" it applies at the next round boundary.

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/scenario.h"

namespace otaform::config {

/// Bodies longer than this are refused unparsed (a command is a few hundred bytes).
inline constexpr std::size_t kMaxCommandBytes = 64 * 1024;

/// The event a command body asks for in `run`, whose rounds before `next_round` have been run
/// (or are being run). Validated like a timeline entry (schema, then ids, round range, trace
/// files relative to `base_dir`), and its round must be >= next_round. Throws ScenarioError with
/// paths under "command": "command.coefficients.kind = \"raleigh\", expected one of ...",
/// "command.round = 3, expected a round >= 7 (rounds before it have been run)". A "restore" is
/// refused ("command.restore = [...], expected no restore in a command: ..."): a deployment
/// records one when an agent rejoins, and its running agents would not apply an injected one.
core::ChannelEvent parse_channel_command(const std::string& body, const core::RunSpec& run,
                                         int next_round, const std::filesystem::path& base_dir);

/// The event of a recorded event document (config::event_document: an injection, a channel's
/// leave, a deployment's late, held or restore) in `run`, resolved exactly like a timeline entry
/// of the run (schema, defaults, ids, round range, trace files relative to `base_dir`; "restore"
/// accepted, any round of the run). What the orchestrator turns its record back into events
/// with. Throws ScenarioError with paths under "event".
core::ChannelEvent parse_recorded_event(const nlohmann::json& document, const core::RunSpec& run,
                                        const std::filesystem::path& base_dir);

}  // namespace otaform::config
