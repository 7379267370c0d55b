#include "core/channel_model.h"

#include <stdexcept>
#include <string>

#include "core/random_stream.h"
#include "core/topology.h"

namespace otaform::core {

RandomGraphChannel::RandomGraphChannel(const ChannelSpec& spec, int n, std::uint64_t seed)
    : spec_(spec), n_(n), seed_(seed) {}

void RandomGraphChannel::realise(int round, const std::vector<Vec2>& /*positions*/,
                                 ChannelRealisation& out) const {
  Matrix xi = draw_topology(spec_.topology, n_, seed_, round);
  const double lo = spec_.coefficients.xi_min;
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      if (xi(i, j) == 0.0) continue;
      RandomStream rng(seed_, StreamPurpose::kCoefficient, static_cast<std::uint64_t>(round),
                       static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j));
      xi(i, j) = rng.uniform_open_closed(lo, 1.0);
    }
  }
  out.set_all_slots(xi);
  out.noise.resize(0, 0);
}

TraceChannel::TraceChannel(std::shared_ptr<const CoefficientTrace> trace)
    : trace_(std::move(trace)) {
  if (!trace_) throw std::invalid_argument("TraceChannel: no trace loaded");
}

void TraceChannel::realise(int round, const std::vector<Vec2>& /*positions*/,
                           ChannelRealisation& out) const {
  if (round < 0 || round >= static_cast<int>(trace_->rounds.size())) {
    throw std::out_of_range("trace has " + std::to_string(trace_->rounds.size()) +
                            " rounds, round " + std::to_string(round) + " requested");
  }
  out.set_all_slots(trace_->rounds[static_cast<std::size_t>(round)]);
  out.noise.resize(0, 0);
}

std::unique_ptr<ChannelModel> make_channel_model(const ChannelSpec& spec, int n,
                                                 std::uint64_t seed) {
  if (spec.coefficients.kind == CoefficientKind::kTrace) {
    return std::make_unique<TraceChannel>(spec.coefficients.trace);
  }
  return std::make_unique<RandomGraphChannel>(spec, n, seed);
}

}  // namespace otaform::core
