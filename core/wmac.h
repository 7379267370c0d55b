#pragma once
/// The wireless multiple-access channel, slot by slot.
/// In slot s receiver i gets nu_i[s] = sum_{j in N_i} xi[s]_ij a_j[s] + noise_i[s]; in the
/// normalization slot every transmitter sends 1, so nu'_i = sum_j xi_ij and
/// zeta_i = nu_i / nu'_i = sum_j h_ij p~_j with h_ij = xi_ij / sum_j xi_ij (row-stochastic H_k)
/// whenever the coefficients are equal in all slots of the round (TDMA assumption) and noise is 0.

#include <array>
#include <vector>

#include "core/types.h"

namespace otaform::core {

/// One round's physical channel. xi[s](i, j) is the coefficient from transmitter j to receiver i
/// in slot s (0 = no link, xi_ii > 0); under TDMA all slots hold the same matrix.
struct ChannelRealisation {
  std::array<Matrix, kSlots> xi;
  Matrix noise;  ///< n x kSlots additive receiver noise per slot; empty = none
  /// transmitted[j] == 0: transmitter j is silent this round (dropout, out of the channel) and
  /// in no receiver's sum. Filled by the channel model (all 1 unless it says otherwise).
  std::vector<char> transmitted;
  /// Link coefficients of the normalization slot: the round's graph and weights.
  const Matrix& links() const { return xi[kNormalizationSlot]; }
  int size() const { return static_cast<int>(links().rows()); }
  /// Same coefficients in every slot.
  void set_all_slots(const Matrix& coefficients);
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

/// Superposes every receiver's slots. amplitudes[j] is transmitter j's broadcast;
/// transmitted[j] == 0 drops j from every sum (a missing transmitter). out is resized to n.
void superpose(const ChannelRealisation& channel, const std::vector<SlotVector>& amplitudes,
               const std::vector<char>& transmitted, std::vector<Aggregate>& out);

/// One message of the node-to-node baseline: what receiver i decodes from transmitter j alone.
struct DecodedLink {
  int transmitter = 0;
  SlotVector amplitude = SlotVector::Zero();
  double weight = 0.0;  ///< xi_ij of the normalization slot
};

/// The node-to-node messages receiver i decodes in one round: one per active link j -> i
/// (self included) whose transmitter sent, carrying p~_j and xi_ij.
std::vector<DecodedLink> decode_links(const ChannelRealisation& channel,
                                      const std::vector<SlotVector>& amplitudes,
                                      const std::vector<char>& transmitted, int receiver);

/// Node-to-node combination zeta_i = sum_j xi_ij p~_j / sum_j xi_ij over separately decoded
/// messages, in ascending transmitter order: the same arithmetic as superpose() under TDMA
/// without noise, so both protocols give bit-identical trajectories.
Aggregate combine_decoded(std::vector<DecodedLink> links);

/// The round's realised row-stochastic H_k: h_ij = xi_ij / sum_j xi_ij over the normalization
/// slot and the transmitters that sent (zero rows where nothing arrived).
Matrix realised_weights(const ChannelRealisation& channel, const std::vector<char>& transmitted);

/// How far the round's aggregates stray from what a convex combination can reach: the largest
/// distance of a valid zeta_i from the convex hull of the values p~_j receiver i heard (j sent,
/// xi_ij > 0 in the normalization slot); 0 when no aggregate is valid. Under the TDMA assumption
/// without noise zeta_i is a convex combination and this is 0 up to round-off (~1e-15 of the
/// values' scale); slot drift and receiver noise make it positive (docs/channels.md).
double hull_excess(const ChannelRealisation& channel, const std::vector<SlotVector>& amplitudes,
                   const std::vector<char>& transmitted, const std::vector<Aggregate>& aggregates);

}  // namespace otaform::core
