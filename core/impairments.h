#pragma once
/// Slot-level impairments and transmitter dropout, drawn per round (docs/channels.md):
///   dropout     transmitter j misses round k with probability q (stream (kDropout, k, j))
///   slot drift  component slot s of link j -> i: xi[s]_ij = min(1, xi_ij (1 + drift u)),
///               u ~ U[-1, 1) from (kSlotDrift, k, i, j), counter s; the normalization slot keeps
///               xi_ij. Breaks the TDMA assumption: zeta is no longer a convex combination.
///   noise       n_i[s] = sigma (z_1 + ... + z_m), z ~ N(0, 1) from (kNoise, k, i), every slot
///               (normalization included), once per sub-round the receiver listens in (m = 1
///               under full duplex, G - 1 under half duplex: core/duplex.h); sigma from
///               core::Modulation::noise_sigma: 10^(-snr_db / 20), the SNR of a unit amplitude
///               received with xi = 1, or P 10^(-snr_db / 10) with a radio.

#include <cstdint>
#include <vector>

#include "core/scenario.h"
#include "core/wmac.h"

namespace otaform::core {

/// Clears transmitted[j] (n entries) with probability `dropout` per agent.
void draw_dropout(double dropout, std::uint64_t seed, int round, std::vector<char>& transmitted);
/// Makes the component slots drift from the normalization slot (links() is left as it is).
void apply_slot_drift(double drift, std::uint64_t seed, int round, ChannelRealisation& channel);
/// Fills channel.noise (n x kSlots): per slot the sum of `listens` draws of standard deviation
/// sigma (the first draw is the same whatever `listens` is).
void draw_receiver_noise(double sigma, int listens, std::uint64_t seed, int round,
                         ChannelRealisation& channel);

}  // namespace otaform::core
