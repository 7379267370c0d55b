/// Fuzz target: channel commands (what `otaform inject` sends to the channel service). Bytes ->
/// parse_channel_command against run 0 of scenarios/paper.json at round 0, as the channel service
/// does. An accepted event must be inside the run (round, agent ids, the ids as written), must come
/// back from its event_document unchanged (the orchestrator re-reads it that way for
/// DIR/scenario.json, config::parse_recorded_event), and the run's channel with the event in its
/// timeline must run the event's round and the next one with finite aggregates.

#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "config/channel_command.h"
#include "config/json_file.h"
#include "config/scenario_document.h"
#include "config/scenario_error.h"
#include "config/scenario_loader.h"
#include "core/channel_round.h"
#include "core/schedule.h"
#include "fuzz/fuzz_target.h"
#include "fuzz/sample_traces.h"

#ifndef OTAFORM_FUZZ_COMMAND_SCENARIO
#error "OTAFORM_FUZZ_COMMAND_SCENARIO: the scenario file whose first run takes the commands"
#endif

namespace {

namespace config = otaform::config;
namespace core = otaform::core;
using otaform::fuzz::finding;

struct Fixture {
  Fixture() : traces("channel_command") {
    otaform::fuzz::write_sample_traces(traces);
    run = config::load_scenario(OTAFORM_FUZZ_COMMAND_SCENARIO).runs.at(0);
    rounds = core::Schedule(run.timing, run.seed).rounds();
  }
  otaform::fuzz::ScratchDir traces;  ///< base directory of the commands' trace files
  core::RunSpec run;
  int rounds = 0;
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void check_inside_run(const core::ChannelEvent& event, const Fixture& f) {
  if (event.round < 0 || event.round >= f.rounds) {
    finding("accepted an event at round " + std::to_string(event.round) + " of " +
            std::to_string(f.rounds));
  }
  const int n = static_cast<int>(f.run.agents.size());
  for (const auto* ids : {&event.leave, &event.join}) {
    for (int id : *ids) {
      if (id < 0 || id >= n) finding("accepted agent id " + std::to_string(id));
    }
  }
}

/// The agents the command names are the agents the event moves: every id written is one of the
/// run's (an id beyond the range of an int must not wrap onto a real agent), and the event moves
/// exactly those.
void check_ids_as_written(const std::string& body, const core::ChannelEvent& event,
                          const Fixture& f) {
  const nlohmann::json command = config::parse_json_text(body, "command");
  const auto n = static_cast<std::int64_t>(f.run.agents.size());
  for (const auto& [key, ids] :
       {std::pair{"leave", &event.leave}, std::pair{"join", &event.join}}) {
    std::set<std::int64_t> written;
    if (command.contains(key)) {
      for (const nlohmann::json& id : command.at(key)) {
        const bool in_range =
            (id.is_number_unsigned() && id.get<std::uint64_t>() < std::uint64_t(n)) ||
            (id.is_number_integer() && id.get<std::int64_t>() >= 0 && id.get<std::int64_t>() < n);
        if (!in_range) finding(std::string("accepted ") + key + " id " + id.dump());
        written.insert(id.get<std::int64_t>());
      }
    }
    if (written != std::set<std::int64_t>(ids->begin(), ids->end())) {
      finding(std::string("the event's ") + key + " ids are not the command's");
    }
  }
}

/// The orchestrator's path: the resolved event as JSON, read back as a recorded event.
void check_round_trip(const core::ChannelEvent& event, const Fixture& f) {
  const nlohmann::json document = config::event_document(event);
  try {
    const core::ChannelEvent again = config::parse_recorded_event(document, f.run, f.traces.path());
    if (config::event_document(again) != document) {
      finding("event_document reads back to another event: " + document.dump() + " -> " +
              config::event_document(again).dump());
    }
  } catch (const config::ScenarioError& e) {
    finding("event_document of an accepted command is refused: " + document.dump() + ": " +
            e.what());
  }
}

/// The channel service's path: the run's channel rebuilt with the event, its rounds run.
void check_channel_runs(const core::ChannelEvent& event, const Fixture& f) {
  core::ChannelSpec channel = f.run.channel;
  channel.timeline.push_back(event);
  core::ChannelRound round(f.run);
  round.reset(channel);
  const std::size_t n = f.run.agents.size();
  core::RoundInput input;
  for (const core::AgentSpec& agent : f.run.agents) {
    core::SlotVector slots;
    slots << agent.position - agent.displacement, 1.0;
    input.amplitudes.push_back(slots);
    input.positions.push_back(agent.position);
  }
  core::RoundOutcome out;
  for (int k = event.round; k < f.rounds && k <= event.round + 1; ++k) {
    round.run(k, input, out);
    if (out.aggregates.size() != n) finding("a round without n aggregates");
    for (const core::Aggregate& a : out.aggregates) {
      if (!a.nu.allFinite() || !a.zeta.allFinite()) {
        finding("round " + std::to_string(k) + " gave a non-finite aggregate");
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Fixture& f = fixture();
  core::ChannelEvent event;
  try {
    event = config::parse_channel_command(otaform::fuzz::as_text(data, size), f.run, 0,
                                          f.traces.path());
  } catch (const config::ScenarioError& e) {
    otaform::fuzz::refused(e);
    return 0;
  }
  otaform::fuzz::accepted("a channel event");
  check_inside_run(event, f);
  check_ids_as_written(otaform::fuzz::as_text(data, size), event, f);
  check_round_trip(event, f);
  check_channel_runs(event, f);
  return 0;
}
