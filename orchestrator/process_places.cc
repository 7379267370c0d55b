#include "orchestrator/process_places.h"

#include <fmt/format.h>

namespace otaform::orchestrator {

const char* place_state_name(PlaceState state) {
  switch (state) {
    case PlaceState::kInRun:
      return "in the run";
    case PlaceState::kLost:
      return "lost";
    case PlaceState::kReplacing:
      return "being replaced";
  }
  return "?";
}

ProcessPlaces::ProcessPlaces(int agents, PlacePolicy policy, Clock::time_point start)
    : policy_(policy) {
  channel_.last_report = start;
  agents_.resize(static_cast<std::size_t>(std::max(agents, 0)));
  for (Slot& s : agents_) s.last_report = start;
}

ProcessPlaces::Slot* ProcessPlaces::slot(Place place) {
  return const_cast<Slot*>(static_cast<const ProcessPlaces*>(this)->slot(place));
}

const ProcessPlaces::Slot* ProcessPlaces::slot(Place place) const {
  if (place.channel) return &channel_;
  if (place.agent < 0 || place.agent >= static_cast<int>(agents_.size())) return nullptr;
  return &agents_[static_cast<std::size_t>(place.agent)];
}

bool ProcessPlaces::reported(Place place, Clock::time_point now) {
  Slot* s = slot(place);
  if (s == nullptr) return false;
  s->reported = true;
  s->last_report = now;
  // Whoever reports now holds the place: the replacement (or the process that was lost).
  const bool replaced = s->accepted_at.has_value();
  s->accepted_at.reset();
  s->accepted.reset();
  return replaced;
}

void ProcessPlaces::set_departed(int agent, bool departed) {
  if (Slot* s = slot(Place::of_agent(agent))) s->departed = departed;
}

double ProcessPlaces::silent_s(const Slot& s, Clock::time_point now) const {
  const Clock::time_point since =
      s.accepted_at && *s.accepted_at > s.last_report ? *s.accepted_at : s.last_report;
  return std::chrono::duration<double>(now - since).count();
}

PlaceState ProcessPlaces::state(Place place, Clock::time_point now) const {
  const Slot* s = slot(place);
  if (s == nullptr) return PlaceState::kLost;
  const bool silent = silent_s(*s, now) >= policy_.lease_s;
  if (s->accepted_at) return silent ? PlaceState::kLost : PlaceState::kReplacing;
  // The channel takes lost agents out of a deadline run; lockstep and paced clocks wait for them.
  // An agent back in its reports is not lost while the channel has yet to take it back.
  const bool out = policy_.deadline && !place.channel ? s->departed && silent : silent;
  return out ? PlaceState::kLost : PlaceState::kInRun;
}

bool ProcessPlaces::has_reported(Place place) const {
  const Slot* s = slot(place);
  return s != nullptr && s->reported;
}

RejoinDecision ProcessPlaces::ask(Place place, const ReplacementKey& key, Clock::time_point now) {
  const Clock::time_point asked = asked_.try_emplace(key, now).first->second;
  Slot* s = slot(place);
  if (s == nullptr) {
    return {RejoinVerdict::kRefuse,
            fmt::format("agent {} is not in this run ({} agents)", place.agent, agents_.size())};
  }
  if (s->accepted == key) return {RejoinVerdict::kAccept, ""};
  const std::string who =
      place.channel ? std::string("the channel service") : fmt::format("agent {}", place.agent);
  if (state(place, now) == PlaceState::kReplacing) {
    return {RejoinVerdict::kWait,
            fmt::format("{}'s replacement {} was accepted {:.2f} s ago and has not reported yet: "
                        "waiting for its lease of {} s to run out",
                        who, s->accepted->first, silent_s(*s, now), policy_.lease_s)};
  }
  RejoinFacts facts;
  facts.continue_on_fault = policy_.continue_on_fault;
  facts.lease_s = policy_.lease_s;
  facts.silent_s = silent_s(*s, now);
  facts.reported_since_asked = s->reported && s->last_report > asked;
  RejoinDecision decision;
  if (place.channel) {
    decision = decide_channel_rejoin(facts);
  } else {
    AgentRejoinFacts agent;
    static_cast<RejoinFacts&>(agent) = facts;
    agent.agent = place.agent;
    agent.reported = s->reported;
    agent.deadline = policy_.deadline;
    // Out of the run: taken out by the channel and silent, or a replacement accepted and silent
    // since for the lease (lost as its predecessor was).
    agent.departed = state(place, now) == PlaceState::kLost;
    decision = decide_agent_rejoin(agent);
  }
  if (decision.verdict == RejoinVerdict::kAccept) {
    s->accepted = key;
    s->accepted_at = now;
  }
  return decision;
}

}  // namespace otaform::orchestrator
