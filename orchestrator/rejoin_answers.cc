#include "orchestrator/rejoin_answers.h"

namespace otaform::orchestrator {

std::optional<std::uint32_t> rejoin_nonce(const idl::StatusMsg& status) {
  if (status.state != "rejoining") return std::nullopt;
  const auto detail = nlohmann::json::parse(status.detail, nullptr, false);
  if (!detail.is_object() || !detail.contains("nonce") || !detail["nonce"].is_number_unsigned()) {
    return std::nullopt;
  }
  return detail["nonce"].get<std::uint32_t>();
}

idl::AgentRestoreMsg agent_restore_answer(std::uint32_t run, std::uint32_t nonce, int agent,
                                          const RejoinDecision& decision,
                                          const idl::AgentReportMsg* last, bool deadline) {
  idl::AgentRestoreMsg answer;
  answer.agent = agent;
  answer.nonce = nonce;
  answer.run = run;
  if (decision.verdict != RejoinVerdict::kAccept || last == nullptr) {
    answer.reason = decision.verdict == RejoinVerdict::kAccept
                        ? "no report of agent " + std::to_string(agent) + " to resume from"
                        : decision.reason;
    return answer;
  }
  answer.accepted = true;
  answer.round = last->round;
  answer.t = last->t;
  answer.state = last->state;
  answer.reference = last->reference;
  answer.at_next_tick = deadline;
  return answer;
}

idl::ChannelRestoreMsg channel_restore_answer(std::uint32_t run, std::uint32_t nonce,
                                              const RejoinDecision& decision, int first_unreported,
                                              const nlohmann::json& reported_events) {
  idl::ChannelRestoreMsg answer;
  answer.run = run;
  answer.nonce = nonce;
  if (decision.verdict != RejoinVerdict::kAccept) {
    answer.reason = decision.reason;
    return answer;
  }
  answer.accepted = true;
  answer.round = static_cast<std::uint32_t>(first_unreported);
  answer.events = reported_events.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return answer;
}

std::optional<nlohmann::json> restart_record(const idl::AgentRestoreMsg& accepted) {
  if (accepted.at_next_tick) return std::nullopt;
  return nlohmann::json{{"agent", accepted.agent}, {"round", accepted.round}, {"t", accepted.t}};
}

nlohmann::json restart_record(const idl::ChannelRestoreMsg& accepted,
                              const core::Schedule& schedule) {
  return {{"process", "channel"},
          {"round", accepted.round},
          {"t", schedule.t(static_cast<int>(accepted.round))}};
}

const RejoinAnswers::Answer* RejoinAnswers::resend_due(const RejoinKey& key,
                                                       Clock::time_point now) {
  const auto it = sent_.find(key);
  if (it == sent_.end() || now - it->second.at < kResendAfter) return nullptr;
  it->second.at = now;
  return &it->second.answer;
}

void RejoinAnswers::sent(const RejoinKey& key, Answer answer, Clock::time_point now) {
  sent_[key] = {std::move(answer), now};
}

void PendingRestarts::took_place(Place place) {
  const auto it = pending_.find(place);
  if (it == pending_.end()) return;
  restarts_.push_back(std::move(it->second));
  pending_.erase(it);
}

}  // namespace otaform::orchestrator
