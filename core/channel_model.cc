#include "core/channel_model.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/duplex.h"
#include "core/fading.h"
#include "core/impairments.h"
#include "core/timeline_channel.h"
#include "core/topology.h"

namespace otaform::core {

SettingChannel::SettingChannel(const ChannelSpec& spec, int n, std::uint64_t seed, int first_round)
    : spec_(spec), n_(n), seed_(seed), origin_(static_cast<std::size_t>(n), Vec2::Zero()) {
  spec_.timeline.clear();
  if (const auto* replayed = std::get_if<TraceCoefficients>(&spec_.coefficients);
      replayed && !replayed->trace) {
    throw std::invalid_argument("SettingChannel: no trace loaded");
  }
  if (spec_.impairments.outages.enabled()) {
    outages_.emplace(spec_.impairments.outages, n, seed, first_round);
  }
}

SparseMatrix SettingChannel::coefficients(int round, const std::vector<Vec2>& positions) const {
  const CoefficientSpec& c = spec_.coefficients;
  if (const auto* replayed = std::get_if<TraceCoefficients>(&c)) {
    const CoefficientTrace& trace = *replayed->trace;
    if (round < 0 || round >= static_cast<int>(trace.rounds.size())) {
      throw std::out_of_range("trace has " + std::to_string(trace.rounds.size()) +
                              " rounds, round " + std::to_string(round) + " requested");
    }
    return sparse_of(trace.rounds[static_cast<std::size_t>(round)]);
  }
  const bool geometric = spec_.topology.kind == TopologyKind::kGeometric || needs_positions(c);
  const bool located = positions.size() == static_cast<std::size_t>(n_);
  if (geometric && !located) {
    throw std::invalid_argument("channel: " + std::to_string(n_) + " positions expected, got " +
                                std::to_string(positions.size()));
  }
  const std::vector<Vec2>& p = located ? positions : origin_;
  SparseMatrix xi = draw_topology(spec_.topology, p, seed_, round);
  draw_coefficients(c, seed_, round, p, xi);
  return xi;
}

void SettingChannel::realise(int round, const std::vector<Vec2>& positions,
                             ChannelRealisation& out) const {
  SparseMatrix xi = coefficients(round, positions);
  if (outages_) {
    outages_->advance_to(round);
    for (int i = 0; i < n_; ++i) {
      for (SparseMatrix::InnerIterator it(xi, i); it; ++it) {
        if (outages_->out(i, static_cast<int>(it.col()))) it.valueRef() = 0.0;
      }
    }
  }
  out.set_all_slots(xi);
  out.transmitted.assign(static_cast<std::size_t>(n_), 1);
  const ImpairmentSpec& imp = spec_.impairments;
  draw_dropout(imp.dropout, seed_, round, out.transmitted);
  apply_slot_drift(imp.slot_drift, seed_, round, out);
  const auto* replayed = std::get_if<TraceCoefficients>(&spec_.coefficients);
  const CoefficientTrace* trace = replayed ? replayed->trace.get() : nullptr;
  out.self_weight = spec_.duplex.self_weight;
  if (const std::vector<int>* groups = trace ? trace->groups_of(round) : nullptr) {
    out.groups = *groups;
  } else {
    out.groups = duplex_groups(spec_.duplex, seed_, round, n_);
  }
  out.noise_variance = 0.0;
  if (const Matrix* noise = trace ? trace->noise_of(round) : nullptr) {
    out.noise = *noise;
  } else if (imp.noise) {
    const double sigma = Modulation(spec_.radio).noise_sigma(imp.snr_db);
    const int listens = listening_subrounds(spec_.duplex);
    draw_receiver_noise(sigma, listens, seed_, round, out);
    out.noise_variance = sigma * sigma * listens;
  } else {
    out.noise.resize(0, 0);
  }
}

std::unique_ptr<ChannelModel> make_channel_model(const ChannelSpec& spec, int n,
                                                 std::uint64_t seed) {
  return std::make_unique<TimelineChannel>(spec, n, seed);
}

int channel_events_at(const ChannelSpec& spec, int round) {
  return static_cast<int>(
      std::count_if(spec.timeline.begin(), spec.timeline.end(), [round](const ChannelEvent& event) {
        return event.round == round && event.changes_channel();
      }));
}

}  // namespace otaform::core
