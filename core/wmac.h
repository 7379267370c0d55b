#pragma once
/// The wireless multiple-access channel, slot by slot.
/// In slot s receiver i gets nu_i[s] = sum_{j in N_i} xi[s]_ij a_j[s] + noise_i[s]; in the
/// normalization slot every transmitter sends 1, so nu'_i = sum_j xi_ij and
/// zeta_i = nu_i / nu'_i = sum_j h_ij p~_j with h_ij = xi_ij / sum_j xi_ij (row-stochastic H_k)
/// whenever the coefficients are equal in all slots of the round (TDMA assumption) and noise is 0.
/// With a radio the amplitudes are powers and zeta is decoded from nu / nu' (core/modulation.h).
/// Under half duplex receiver i hears only transmitters of other groups and adds its own
/// amplitudes locally with weight w: nu_i = sum_{j heard} xi_ij a_j + w a_i, h_ii = w / nu'_i.

#include <array>
#include <vector>

#include "core/modulation.h"
#include "core/types.h"

namespace otaform::core {

/// One round's physical channel. xi[s](i, j) is the coefficient from transmitter j to receiver i
/// in slot s (0 = no link, xi_ii > 0); under TDMA all slots hold the same matrix.
struct ChannelRealisation {
  /// By rows: the entries a receiver has are the links it may hear (stored zeros: links out).
  std::array<SparseMatrix, kSlots> xi;
  Matrix noise;  ///< n x kSlots additive receiver noise per slot; empty = none
  /// The variance of each entry of `noise` when it was drawn (sigma^2 times the sub-rounds
  /// listened to); 0 without noise or when it was replayed from a trace.
  double noise_variance = 0.0;
  /// transmitted[j] == 0: transmitter j is silent this round (dropout, out of the channel) and
  /// in no receiver's sum. Filled by the channel model (all 1 unless it says otherwise).
  std::vector<char> transmitted;
  /// Half duplex (channel.duplex, G >= 2): groups[i] is agent i's transmitter group this round
  /// (core/duplex.h). Empty: full duplex, every receiver hears itself through xi_ii.
  std::vector<int> groups;
  double self_weight = 1.0;  ///< w: half duplex, a receiver's own amplitudes added locally

  /// Link coefficients of the normalization slot: the round's graph and weights.
  const SparseMatrix& links() const { return xi[kNormalizationSlot]; }
  int size() const { return static_cast<int>(links().rows()); }
  /// Receiver i hears transmitter j over the air, whose normalization-slot coefficient is xi_ij:
  /// j sent (sent[j]), xi_ij > 0 and, under half duplex, j transmits in another sub-round than i.
  bool hears(int i, int j, double xi_ij, const std::vector<char>& sent) const {
    return sent[j] && xi_ij > 0.0 && (groups.empty() || groups[i] != groups[j]);
  }
  /// The same, looking xi_ij up (O(log d)).
  bool hears(int i, int j, const std::vector<char>& sent) const {
    return hears(i, j, links().coeff(i, j), sent);
  }
  /// The weight receiver i gives its own amplitudes locally: w under half duplex when i sent[i]
  /// (a receiver whose own broadcast is absent has nothing to add), else 0.
  double local_weight(int i, const std::vector<char>& sent) const {
    return !groups.empty() && sent[i] ? self_weight : 0.0;
  }
  /// Same coefficients in every slot.
  void set_all_slots(const SparseMatrix& coefficients);
  void set_all_slots(const Matrix& coefficients) { set_all_slots(sparse_of(coefficients)); }
};

/// Directed links j -> i (i != j) with a coefficient whose transmitter sent (transmitted[j]):
/// the links that carried something this round.
int delivered_links(const ChannelRealisation& channel, const std::vector<char>& transmitted);

/// What receiver i decodes from one round.
struct Aggregate {
  SlotVector nu = SlotVector::Zero();  ///< per-slot sums; nu[kNormalizationSlot] = nu'
  Vec2 zeta = Vec2::Zero();            ///< nu / nu'
  int contributors = 0;                ///< transmitters that reached this receiver
  bool valid = false;                  ///< nu' > 0 and finite
  double normalization() const { return nu(kNormalizationSlot); }
};

/// Superposes every receiver's slots and decodes zeta with `modulation`. amplitudes[j] is
/// transmitter j's broadcast; transmitted[j] == 0 drops j from every sum (a missing
/// transmitter). out is resized to n.
void superpose(const ChannelRealisation& channel, const std::vector<SlotVector>& amplitudes,
               const std::vector<char>& transmitted, const Modulation& modulation,
               std::vector<Aggregate>& out);
/// The paper's code: amplitudes [p~_x, p~_y, 1], zeta = nu / nu'.
inline void superpose(const ChannelRealisation& channel, const std::vector<SlotVector>& amplitudes,
                      const std::vector<char>& transmitted, std::vector<Aggregate>& out) {
  superpose(channel, amplitudes, transmitted, Modulation(), out);
}

/// One message of the node-to-node baseline: what receiver i decodes from transmitter j alone.
struct DecodedLink {
  int transmitter = 0;
  SlotVector amplitude = SlotVector::Zero();
  double weight = 0.0;  ///< xi_ij of the normalization slot
};

/// The node-to-node messages receiver i decodes in one round: one per active link j -> i
/// (self included) whose transmitter sent, carrying p~_j and xi_ij; under half duplex the
/// links receiver i hears and its own value with weight w.
std::vector<DecodedLink> decode_links(const ChannelRealisation& channel,
                                      const std::vector<SlotVector>& amplitudes,
                                      const std::vector<char>& transmitted, int receiver);

/// Node-to-node combination zeta_i = sum_j xi_ij p~_j / sum_j xi_ij over separately decoded
/// messages, in ascending transmitter order: the same arithmetic as superpose() under TDMA
/// without noise, so both protocols give bit-identical trajectories.
Aggregate combine_decoded(std::vector<DecodedLink> links);

/// The round's realised row-stochastic H_k: h_ij = xi_ij / sum_j xi_ij over the normalization
/// slot and the transmitters receiver i heard, its local weight w in h_ii under half duplex
/// (zero rows where nothing arrived).
SparseMatrix realised_weights(const ChannelRealisation& channel,
                              const std::vector<char>& transmitted);

/// How far the round's aggregates stray from what a convex combination can reach: the largest
/// distance of a valid zeta_i from the convex hull of the values receiver i heard (hears(), and
/// its own under half duplex; a value as `modulation` decodes it: p~_j, clipped to the range
/// with a radio); 0 when no aggregate is valid. A receiver that heard nobody (its aggregate
/// valid only because noise made nu' positive) has no hull and is left out. Under the TDMA
/// assumption without noise zeta_i
/// is a convex combination and this is 0 up to round-off (~1e-15 of the values' scale); slot
/// drift and receiver noise make it positive (docs/channels.md).
double hull_excess(const ChannelRealisation& channel, const std::vector<SlotVector>& amplitudes,
                   const std::vector<char>& transmitted, const Modulation& modulation,
                   const std::vector<Aggregate>& aggregates);
/// The paper's code.
inline double hull_excess(const ChannelRealisation& channel,
                          const std::vector<SlotVector>& amplitudes,
                          const std::vector<char>& transmitted,
                          const std::vector<Aggregate>& aggregates) {
  return hull_excess(channel, amplitudes, transmitted, Modulation(), aggregates);
}

}  // namespace otaform::core
