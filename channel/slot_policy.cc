#include "channel/slot_policy.h"

#include <fmt/format.h>

#include "runtime/stopped_gap.h"

namespace otaform::channel {

void AgentLeases::reset(std::size_t agents, SteadyClock::time_point now) {
  last_heard_.assign(agents, now);
  heard_before_leaving_.assign(agents, now);
  departed_from_.assign(agents, -1);
  back_from_.assign(agents, -1);
  ever_departed_.clear();
  listed_.assign(agents, 0);
}

void AgentLeases::heard(std::size_t agent, SteadyClock::time_point now) {
  if (agent < last_heard_.size()) last_heard_[agent] = now;
}

std::vector<AgentLeases::Departure> AgentLeases::expire(double lease_s, int next,
                                                        SteadyClock::time_point now) {
  std::vector<Departure> departures;
  for (std::size_t i = 0; i < last_heard_.size(); ++i) {
    const double silent_s = std::chrono::duration<double>(now - last_heard_[i]).count();
    if (away(i) || silent_s <= lease_s) continue;
    departed_from_[i] = next;
    heard_before_leaving_[i] = last_heard_[i];
    note_departed(i);
    departures.push_back({i, next, silent_s});
  }
  return departures;
}

bool AgentLeases::away(std::size_t agent) const {
  return agent < departed_from_.size() && departed_from_[agent] >= 0 &&
         back_from_[agent] < departed_from_[agent];  // back from the round it left: not away
}

bool AgentLeases::gone(std::size_t agent, int round) const {
  if (agent >= departed_from_.size() || departed_from_[agent] < 0) return false;
  const bool back = back_from_[agent] >= departed_from_[agent] && round >= back_from_[agent];
  return round >= departed_from_[agent] && !back;
}

int AgentLeases::departed_from(std::size_t agent) const {
  return agent < departed_from_.size() ? departed_from_[agent] : -1;
}

double AgentLeases::take_back(std::size_t agent, int round, SteadyClock::time_point now) {
  // Since it was last heard before it left (late broadcasts since have refreshed last_heard_).
  const double away_s = std::chrono::duration<double>(now - heard_before_leaving_[agent]).count();
  back_from_[agent] = round;
  last_heard_[agent] = now;
  return away_s;
}

void AgentLeases::forgive_gap(SteadyClock::time_point last_pass, SteadyClock::time_point now) {
  runtime::forgive_stopped_gap<SteadyClock>(last_heard_, last_pass, now);
  runtime::forgive_stopped_gap<SteadyClock>(heard_before_leaving_, last_pass, now);
}

void AgentLeases::restore_departure(std::size_t agent, int from) {
  if (agent >= departed_from_.size()) return;
  departed_from_[agent] = from;
  note_departed(agent);
}

void AgentLeases::restore_return(std::size_t agent, int from) {
  if (agent < back_from_.size()) back_from_[agent] = from;
}

void AgentLeases::note_departed(std::size_t agent) {
  if (listed_[agent]) return;
  listed_[agent] = 1;
  ever_departed_.push_back(agent);
}

bool slot_closed(int received, int awaited, std::optional<SteadyClock::time_point> closes_at,
                 bool later_tick, SteadyClock::time_point now) {
  if (received >= awaited) return true;
  if (!closes_at) return false;  // lockstep: every broadcast
  return now >= *closes_at || later_tick;
}

bool beyond_lookahead(idl::RoundId id, idl::RoundId current, std::uint32_t lookahead) {
  return id.run == current.run ? id.round > current.round + lookahead
                               : !(id.run == current.run + 1 && id.round <= lookahead);
}

LeaseEvent departure_event(const AgentLeases::Departure& departure, double lease_s) {
  LeaseEvent out;
  out.event.round = departure.from;
  out.event.leave = {static_cast<int>(departure.agent)};
  out.cause =
      fmt::format("no broadcast for {:.2f} s (agent lease {} s)", departure.silent_s, lease_s);
  return out;
}

LeaseEvent return_event(int agent, std::uint32_t round, const core::State& state,
                        const core::Vec2& reference, double away_s, int departed_from) {
  LeaseEvent out;
  out.event.round = static_cast<int>(round);
  out.event.join = {agent};
  core::StateRestore restore;
  restore.agent = agent;
  restore.state = state;
  restore.reference = reference;
  out.event.restore = {restore};
  out.cause = fmt::format(
      "back: its broadcast of round {} came in time for its slot, {:.2f} s after it was last "
      "heard (it left from round {})",
      round, away_s, departed_from);
  return out;
}

}  // namespace otaform::channel
