#include "agent/round_intake.h"

#include "idl/validate.h"

namespace otaform::agent {
namespace {

template <class Msg>
IntakeVerdict intake(const Msg& msg, const IntakeState& s) {
  if (s.resuming) return {Intake::kResuming, {}};
  if (s.awaiting_odometry) return {Intake::kBeforeBroadcast, {}};
  if (s.run && msg.run == *s.run && msg.round < s.next_round &&
      !idl::reject_reason(msg, {s.agents, {}, s.id})) {
    return {Intake::kLate, {}};
  }
  if (auto why = idl::reject_reason(msg, {s.agents, {s.run.value_or(0), s.next_round}, s.id})) {
    return {Intake::kRejected, *why};
  }
  if (!s.run || msg.run != *s.run || msg.round != s.next_round) return {Intake::kNotAwaited, {}};
  return {Intake::kTake, {}};
}

}  // namespace

IntakeVerdict intake_of(const idl::AggregateMsg& msg, const IntakeState& state) {
  return intake(msg, state);
}

IntakeVerdict intake_of(const idl::LinkMsg& msg, const IntakeState& state) {
  return intake(msg, state);
}

LinkCollector::Added LinkCollector::add(const idl::LinkMsg& msg, core::Aggregate& aggregate) {
  for (const auto& l : links_) {
    if (l.transmitter == msg.transmitter) return Added::kDuplicate;
  }
  core::DecodedLink link;
  link.transmitter = msg.transmitter;
  link.amplitude << msg.value, 1.0;
  link.weight = msg.weight;
  links_.push_back(link);
  if (static_cast<int>(links_.size()) < msg.link_count) return Added::kWaiting;
  aggregate = core::combine_decoded(links_);
  links_.clear();
  return Added::kComplete;
}

Resumption resumption_at(std::uint32_t restored, std::uint32_t round, bool final) {
  if (round <= restored) return Resumption::kWait;
  return final ? Resumption::kRunOver : Resumption::kRejoin;
}

}  // namespace otaform::agent
