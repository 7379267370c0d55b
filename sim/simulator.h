#pragma once
/// The reference simulator: the core objects wired directly in one process, no DDS.
///   for k = 0..K-1:  set the states of round k's restores (ChannelEvent::restore); sample p_k;
///                    channel round k (slot-by-slot superposition); every agent jumps
///                    r_i,k+ = d_i + zeta_i,k; record instant k; every agent flows to t_{k+1}.
///   record the final instant K.

#include <functional>

#include "core/channel_round.h"
#include "core/scenario.h"
#include "output/instant_sink.h"

namespace otaform::sim {

/// Called after each round with (rounds done, rounds in all).
using ProgressFn = std::function<void(int, int)>;

/// Called with each round k's channel outcome (e.g. the noise-floor prediction of a sweep).
using RoundObserver = std::function<void(int, const core::RoundOutcome&)>;

/// Runs one run, feeding every instant to the recorder (its files: output::RunRecorder). Throws
/// std::invalid_argument before the first round for a restore of an agent outside the swarm or with
/// a state of another size.
void simulate_run(const core::RunSpec& run, output::InstantSink& recorder,
                  const ProgressFn& progress = {}, const RoundObserver& observer = {});

}  // namespace otaform::sim
