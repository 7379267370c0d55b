#include "orchestrator/tick_clock.h"

#include <algorithm>
#include <stdexcept>

namespace otaform::orchestrator {

TickClock::TickClock(const core::Schedule& schedule, double real_time_factor, bool deadline)
    : schedule_(schedule), real_time_factor_(real_time_factor), deadline_(deadline) {
  if (deadline_ && real_time_factor_ <= 0.0) {
    throw std::invalid_argument("TickClock: a deadline clock needs a real-time factor > 0");
  }
}

void TickClock::start(Clock::time_point at) {
  start_ = at;
  released_ = deadline_ ? schedule_.rounds() : 0;
  sent_ = -1;
}

void TickClock::round_complete(int k) {
  if (k == released_ && k < schedule_.rounds()) ++released_;
}

std::optional<int> TickClock::take_due(Clock::time_point now) {
  const auto due = next_due();
  if (!due || *due > now) return std::nullopt;
  return ++sent_;
}

std::optional<TickClock::Clock::time_point> TickClock::next_due() const {
  if (sent_ >= released_) return std::nullopt;
  return due_at(sent_ + 1);
}

TickClock::Clock::time_point TickClock::due_at(int k) const {
  if (real_time_factor_ <= 0.0) return start_;
  const std::chrono::duration<double> offset((schedule_.t(k) - schedule_.t(0)) / real_time_factor_);
  return start_ + std::chrono::duration_cast<Clock::duration>(offset);
}

double half_period(const core::Schedule& schedule, int k, double real_time_factor, double minimum) {
  if (schedule.rounds() == 0) return minimum;
  const int from = std::min(k, schedule.rounds() - 1);
  return std::max(0.5 * (schedule.t(from + 1) - schedule.t(from)) / real_time_factor, minimum);
}

}  // namespace otaform::orchestrator
