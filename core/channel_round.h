#pragma once
/// One round of the channel, the one place where it is computed: the simulator (sim/) and the
/// channel service (channel/) both call ChannelRound::run, so `otaform run` = `otaform sim` holds
/// by construction and the channel process is a DDS adapter around it.
///
/// Round k: draw the round's channel from the run's model (topology, coefficients, impairments,
/// timeline), superpose every receiver's slots over the air (normalization slot included) or,
/// for the node-to-node baseline, decode one message per active link and combine them; then
/// derive what the round's record holds: H_k, the links that carried something, the radio slots
/// used, the hull excess and the timeline events of the round.
///
/// Who transmitted is an input. A transmitter whose broadcast is absent (it missed its slot, its
/// process is gone) is in no receiver's sum and not in the normalization slot: exactly as if it
/// had been silent. The model adds its own silences (dropout, agents out of the channel). Where the
/// channel depends on positions (geometric topologies, path loss) an absent transmitter counts at
/// the last position it broadcast (its initial position before that): the round never depends on
/// what the caller passes for it, so the simulator and the channel service agree.
///
/// Slot outcomes of the timeline (ChannelEvent::late, ::held, recorded by a deadline-mode
/// deployment): a transmitter late in round k is absent from it like one the caller marks absent;
/// a receiver held in round k gets an invalid aggregate (no link message, node to node) and
/// holds its reference. The round's metrics (H_k, links, hull excess) are those of what the
/// channel delivered, so a replay records the numbers the deployment recorded.
///
/// The radio (ChannelSpec::radio, core/modulation.h): the amplitudes are the transmitters'
/// powers and zeta is decoded from them; the round counts the component slots each transmitter
/// in the sums clipped (from where it broadcast, p~_j = position_j - d_j, as its radio did) and
/// the receivers in the run whose normalization sum nu' was not positive, who hold their
/// reference. Half duplex (ChannelSpec::duplex): the round's groups come from the model, and a
/// round uses kSlots G radio slots.

#include <cstdint>
#include <memory>
#include <vector>

#include "core/channel_model.h"
#include "core/scenario.h"
#include "core/timeline_channel.h"
#include "core/wmac.h"

namespace otaform::core {

/// What reached the channel in one round.
struct RoundInput {
  /// transmitter j's slot amplitudes (n): [p~_x, p~_y, 1], or its powers with a radio
  /// (core::Modulation::encode)
  std::vector<SlotVector> amplitudes;
  std::vector<Vec2> positions;  ///< where transmitter j broadcast from (n)
  /// present[j] == 0: j's broadcast is absent (amplitudes[j], positions[j] are not read). Empty:
  /// every transmitter is present.
  std::vector<char> present;
};

/// What the round produced.
struct RoundOutcome {
  ChannelRealisation realisation;  ///< the model's draw (its `transmitted` before presence)
  /// transmitted[j] == 1: j is in the sums (the model let it transmit and its broadcast is here).
  std::vector<char> transmitted;
  std::vector<Aggregate> aggregates;  ///< what receiver i computes (either protocol)
  /// Node-to-node only: the messages receiver i decodes, one per active link (self included),
  /// ascending transmitter; empty over the air.
  std::vector<std::vector<DecodedLink>> links;
  SparseMatrix weights;      ///< realised H_k (zero rows where nothing arrived)
  int active_links = 0;      ///< links j -> i, i != j, that carried something
  int slot_uses = 0;         ///< radio slots: OTA kSlots per round, node-to-node 2 per link
  int contributors = 0;      ///< transmitters summed, over all receivers
  double hull_excess = 0.0;  ///< core::hull_excess of the round
  int channel_events = 0;    ///< timeline events taking effect this round
  int present_count = 0;     ///< transmitters whose broadcast was here (not late nor absent)
  /// late[j] == 1: j's broadcast missed the slot (absent in the input or late by the timeline)
  /// while j is in the run. An agent out of the run (a timeline leave, the channel service's
  /// own departures among them) is not late: it has no slot to miss.
  std::vector<char> late;
  /// held[i] == 1: the timeline holds receiver i in this round (its aggregate is invalid).
  std::vector<char> held;
  int late_count = 0;         ///< transmitters late
  int held_count = 0;         ///< receivers held
  int transmitter_count = 0;  ///< transmitters in the sums (transmitted)
  /// clipped[j]: component slots (0..kDim) whose power transmitter j's radio clipped (0 for a
  /// transmitter not in the sums, and always without a radio).
  std::vector<int> clipped;
  int clipped_count = 0;  ///< sum of clipped
  /// unnormalized[i] == 1: receiver i is in the run and not held, but its aggregate is invalid
  /// (nu' <= 0 or not finite: nothing heard, or noise drove it there): it holds its reference.
  std::vector<char> unnormalized;
  int unnormalized_count = 0;
  /// With drawn receiver noise (over the air): the variance the round's noise gives each
  /// valid receiver's zeta_c to first order, span_c^2 s^2 (1 + u_c^2) / nu'^2 with s^2 the
  /// noise variance per slot, u_c = nu_c / nu' and nu' the noise-free sums (docs/channels.md
  /// "Radio", the predicted floor). Empty without drawn noise; 0 for invalid receivers.
  std::vector<Vec2> zeta_noise_variance;
};

class ChannelRound {
 public:
  /// The channel of a run: its channel spec, agents and seed; an absent transmitter counts at its
  /// initial position until it first broadcasts.
  explicit ChannelRound(const RunSpec& run);
  /// The channel of n agents; initial_positions are where absent transmitters count until they
  /// first broadcast (n entries; empty: the origin), displacements the agents' d_j (n entries;
  /// empty: 0), with which a radio's clipping is counted.
  ChannelRound(const ChannelSpec& spec, int n, std::uint64_t seed,
               std::vector<Vec2> initial_positions = {}, std::vector<Vec2> displacements = {});

  /// Replaces the channel (e.g. with an injected event in its timeline). Rounds already run are
  /// unaffected; the model is a function of the round, so later rounds draw what the new spec
  /// draws in them.
  void reset(const ChannelSpec& spec);

  /// Runs round k. Rounds are cheapest in increasing order (models with memory, last positions).
  /// Throws std::invalid_argument when the input has not n entries.
  void run(int round, const RoundInput& input, RoundOutcome& out);

  const ChannelSpec& spec() const { return spec_; }
  int size() const { return n_; }

 private:
  ChannelSpec spec_;
  int n_;
  std::uint64_t seed_;
  std::unique_ptr<TimelineChannel> model_;
  Modulation modulation_;
  std::vector<Vec2> last_positions_;  ///< where each transmitter last broadcast
  std::vector<Vec2> displacements_;   ///< d_j
  std::vector<char> absent_;          ///< this round's absent transmitters (scratch)
};

}  // namespace otaform::core
