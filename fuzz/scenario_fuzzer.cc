/// Fuzz target: scenario files. Bytes -> the checked JSON reader -> parse_scenario (validation,
/// generators, draws, semantic checks); a scenario that loads is written back with
/// resolved_document, which must load again to the same scenario_hash, and each of its runs must
/// start as otaform sim starts it: its schedule of instants, its channel, round 0 of the channel
/// with finite aggregates (a file that loads and then cannot run is a crash too). Trace files named
/// trace2.json, trace3.json and trace6.json (n = 2, 3, 6) exist next to the scenario; any other
/// name does not.

#include <string>

#include "config/json_file.h"
#include "config/scenario_document.h"
#include "config/scenario_error.h"
#include "config/scenario_hash.h"
#include "config/scenario_loader.h"
#include "core/channel_round.h"
#include "core/schedule.h"
#include "fuzz/fuzz_target.h"
#include "fuzz/sample_traces.h"

namespace {

const otaform::fuzz::ScratchDir& base_dir() {
  static const otaform::fuzz::ScratchDir dir("scenario");
  static const bool written = (otaform::fuzz::write_sample_traces(dir), true);
  (void)written;
  return dir;
}

void check_runs_start(const otaform::core::Scenario& scenario) {
  namespace core = otaform::core;
  for (const core::RunSpec& run : scenario.runs) {
    const core::Schedule schedule(run.timing, run.seed);
    if (schedule.rounds() < 1) otaform::fuzz::finding("a run of no rounds loaded: " + run.slug);
    core::ChannelRound channel(run);
    core::RoundInput input;
    for (const core::AgentSpec& agent : run.agents) {
      core::SlotVector slots;
      slots << agent.position - agent.displacement, 1.0;
      input.amplitudes.push_back(slots);
      input.positions.push_back(agent.position);
    }
    core::RoundOutcome out;
    channel.run(0, input, out);
    for (const core::Aggregate& a : out.aggregates) {
      if (!a.nu.allFinite() || !a.zeta.allFinite()) {
        otaform::fuzz::finding("round 0 of run " + run.slug + " gave a non-finite aggregate");
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace config = otaform::config;
  otaform::core::Scenario scenario;
  try {
    const nlohmann::json doc = config::parse_json_text(otaform::fuzz::as_text(data, size), "fuzz");
    scenario = config::parse_scenario(doc, base_dir().path());
  } catch (const config::ScenarioError& e) {
    otaform::fuzz::refused(e);  // the normal answer to a broken file
    return 0;
  }
  otaform::fuzz::accepted("a scenario");
  const nlohmann::json resolved = config::resolved_document(scenario);
  otaform::core::Scenario again;
  try {
    again = config::parse_scenario(resolved, base_dir().path());
  } catch (const config::ScenarioError& e) {
    otaform::fuzz::finding(std::string("resolved_document does not load back: ") + e.what() +
                           "\nresolved: " + resolved.dump());
  }
  if (again.hash != scenario.hash || config::scenario_hash(again) != scenario.hash) {
    otaform::fuzz::finding("resolved_document loads back to another scenario: hash " +
                           scenario.hash + " -> " + again.hash + "\nresolved: " + resolved.dump());
  }
  check_runs_start(scenario);
  return 0;
}
