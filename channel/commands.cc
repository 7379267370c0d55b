#include "channel/commands.h"

#include <exception>

#include "config/channel_command.h"
#include "config/scenario_document.h"
#include "config/scenario_error.h"
#include "core/schedule.h"

namespace otaform::channel {

CommandDecision decide_command(const idl::ChannelCommandMsg& msg, const core::Scenario& scenario,
                               idl::RoundId current, std::size_t accepted,
                               const std::filesystem::path& base_dir) {
  CommandDecision decision;
  idl::ChannelCommandAckMsg& ack = decision.ack;
  ack.issuer = msg.issuer;
  ack.seq = msg.seq;
  ack.run = current.run;
  ack.applied_round = current.round;
  if (current.run >= scenario.runs.size()) {
    ack.reason = "the deployment has run all its " + std::to_string(scenario.runs.size()) +
                 " runs: no run in progress to apply it to";
    return decision;
  }
  const core::RunSpec& spec = scenario.runs[current.run];
  if (accepted >= kMaxInjectionsPerRun) {
    ack.reason = "run " + spec.slug + " has accepted " + std::to_string(kMaxInjectionsPerRun) +
                 " commands, the most one run takes";
    return decision;
  }
  core::ChannelEvent event;
  try {
    event =
        config::parse_channel_command(msg.body, spec, static_cast<int>(current.round), base_dir);
  } catch (const config::ScenarioError& e) {
    ack.reason = e.what();
    return decision;
  } catch (const std::exception& e) {
    // Whatever else a malformed command trips over, it is refused: the run goes on.
    ack.reason = std::string("command: not a channel event this run can take (") + e.what() + ")";
    return decision;
  }
  const nlohmann::json document = config::event_document(event);
  ack.accepted = true;
  ack.applied_round = static_cast<std::uint32_t>(event.round);
  ack.applied_t = core::Schedule(spec.timing, spec.seed).t(event.round);
  ack.event = document.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  decision.injection =
      Injection{event, {{"issuer", msg.issuer}, {"seq", msg.seq}, {"event", document}}};
  return decision;
}

Takeover take_over(const idl::ChannelRestoreMsg& msg, const core::Scenario& scenario,
                   const std::filesystem::path& base_dir) {
  Takeover takeover;
  const auto not_in_scenario = [&] {
    takeover.error = "run " + std::to_string(msg.run) + " round " + std::to_string(msg.round) +
                     " is not in the scenario";
    return takeover;
  };
  if (msg.run >= scenario.runs.size()) return not_in_scenario();
  const core::RunSpec& spec = scenario.runs[msg.run];
  const core::Schedule schedule(spec.timing, spec.seed);
  if (msg.round > static_cast<std::uint32_t>(schedule.rounds())) return not_in_scenario();
  const auto records = nlohmann::json::parse(msg.events, nullptr, false);
  if (!msg.events.empty() && !records.is_array()) {
    takeover.error = "its events are not a JSON array";
    return takeover;
  }
  try {
    for (const nlohmann::json& record : records.is_array() ? records : nlohmann::json::array()) {
      takeover.injections.push_back(
          {config::parse_recorded_event(record.at("event"), spec, base_dir), record});
    }
  } catch (const std::exception& e) {
    takeover.error = std::string("an event it handed over: ") + e.what();
    takeover.injections.clear();
    return takeover;
  }
  for (const Injection& injection : takeover.injections) {
    const nlohmann::json& record = injection.record;
    const std::string issuer = record.value("issuer", std::string());
    const int round = injection.event.round;
    if (issuer == "channel") {
      ++takeover.own_events;
      for (int i : injection.event.leave) {
        takeover.departures.emplace_back(static_cast<std::size_t>(i), round);
      }
      for (int i : injection.event.join) {
        takeover.returns.emplace_back(static_cast<std::size_t>(i), round);
      }
      continue;
    }
    idl::ChannelCommandAckMsg ack;
    ack.issuer = issuer;
    ack.seq = record.value("seq", 0U);
    ack.accepted = true;
    ack.run = msg.run;
    ack.applied_round = static_cast<std::uint32_t>(round);
    ack.applied_t = schedule.t(round);
    ack.event = record.value("event", nlohmann::json()).dump();
    takeover.answers.push_back(ack);
  }
  return takeover;
}

const idl::ChannelCommandAckMsg* CommandAnswers::find(const Key& key) const {
  const auto it = answers_.find(key);
  return it == answers_.end() ? nullptr : &it->second;
}

const idl::ChannelCommandAckMsg& CommandAnswers::remember(const Key& key,
                                                          idl::ChannelCommandAckMsg ack) {
  if (const auto* kept = find(key)) return *kept;
  while (!order_.empty() && order_.size() >= kept_) {
    answers_.erase(order_.front());
    order_.pop_front();
  }
  order_.push_back(key);
  return answers_.emplace(key, std::move(ack)).first->second;
}

}  // namespace otaform::channel
