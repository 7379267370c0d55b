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
