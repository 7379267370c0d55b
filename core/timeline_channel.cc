#include "core/timeline_channel.h"

#include <algorithm>

namespace otaform::core {

TimelineChannel::TimelineChannel(const ChannelSpec& spec, int n, std::uint64_t seed)
    : n_(n), timeline_(spec.timeline) {
  std::stable_sort(timeline_.begin(), timeline_.end(),
                   [](const ChannelEvent& a, const ChannelEvent& b) { return a.round < b.round; });
  ChannelSpec current = spec;
  current.timeline.clear();
  segments_.push_back({0, std::make_unique<SettingChannel>(current, n, seed, 0)});
  for (const ChannelEvent& event : timeline_) {
    if (!event.topology && !event.coefficients && !event.impairments) continue;
    if (event.topology) current.topology = *event.topology;
    if (event.coefficients) current.coefficients = *event.coefficients;
    if (event.impairments) current.impairments = *event.impairments;
    auto model = std::make_unique<SettingChannel>(current, n, seed, event.round);
    if (segments_.back().first_round == event.round) {
      segments_.back().model = std::move(model);
    } else {
      segments_.push_back({event.round, std::move(model)});
    }
  }
}

const SettingChannel& TimelineChannel::segment(int round) const {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), round,
                             [](int k, const Segment& s) { return k < s.first_round; });
  return *std::prev(it == segments_.begin() ? std::next(it) : it)->model;
}

std::vector<char> TimelineChannel::present(int round) const {
  std::vector<char> in(static_cast<std::size_t>(n_), 1);
  for (const ChannelEvent& event : timeline_) {
    if (event.round > round) break;
    for (int j : event.leave) in[static_cast<std::size_t>(j)] = 0;
    for (int j : event.join) in[static_cast<std::size_t>(j)] = 1;
  }
  return in;
}

void TimelineChannel::realise(int round, const std::vector<Vec2>& positions,
                              ChannelRealisation& out) const {
  segment(round).realise(round, positions, out);
  const std::vector<char> in = present(round);
  for (int j = 0; j < n_; ++j) {
    if (in[static_cast<std::size_t>(j)]) continue;
    out.transmitted[static_cast<std::size_t>(j)] = 0;
    for (auto& slot : out.xi) {
      for (SparseMatrix::InnerIterator it(slot, j); it; ++it) it.valueRef() = 0.0;
    }
    if (out.noise.size() != 0) out.noise.row(j).setZero();
  }
}

}  // namespace otaform::core
