#pragma once
/// One agent's side of the hybrid system, shared by the simulator and the agent process.
///   jump at t_k:  r_i,k+ = d_i + zeta_i,k   (positions do not jump)
///   flow on (t_k, t_{k+1}]: track r_i,k+ with the agent's own controller.

#include <memory>

#include "core/modulation.h"
#include "core/scenario.h"
#include "core/tracking_system.h"
#include "core/types.h"
#include "core/wmac.h"

namespace otaform::core {

/// |r - p| (max norm) at or below this times (1 + |d| + |zeta| + |p| + |range|) is round-off:
/// r = p. 16 ulps of the largest magnitude in r = d + (h p~) / h, p~ = p - d (each step rounds
/// once); with a radio zeta = lo + (hi - lo) (h q) / (h P) rounds at the range's magnitude too.
inline constexpr double kReferenceRoundOff = 16.0 * 2.220446049250313e-16;

class FormationAgent {
 public:
  /// `modulation`: what the agent's radio puts in its slots (the run's channel.radio).
  FormationAgent(const AgentSpec& spec, const IntegratorSpec& integrator,
                 const Modulation& modulation = Modulation());

  int id() const { return id_; }
  const TrackingSystem& system() const { return *system_; }
  const Vec2& displacement() const { return displacement_; }
  Vec2 position() const { return system_->position(x_); }
  /// Heading of the state, or the initial heading where the state defines none.
  double heading() const;
  const Vec2& reference() const { return reference_; }
  const State& state() const { return x_; }

  /// p~_i = p_i - d_i.
  Vec2 shifted_position() const { return position() - displacement_; }
  /// Slot amplitudes of this agent's broadcast: [p~_x, p~_y, 1] (1 in the normalization slot),
  /// or with a radio the powers its budget allows (core::Modulation::encode).
  SlotVector broadcast() const;
  /// r_i,k+ = d_i + zeta_i,k, except that a reference equal to the agent's position up to the
  /// round-off of computing it is its position exactly (kReferenceRoundOff): a receiver that heard
  /// only itself gets zeta = (h p~) / h and d + zeta = p within a few ulps, and a headway-law
  /// platform (unicycle, differential drive, car-like) must then rest, not turn at O(gamma/kappa)
  /// rad/s in a direction set by the round-off (docs/design.md, "At the reference").
  void jump(const Vec2& zeta);
  /// Takes round k's aggregate: jumps when it is valid, else holds the reference (nothing
  /// arrived, or the normalization slot summed to 0). Returns whether it jumped.
  bool receive(const Aggregate& aggregate) {
    if (aggregate.valid) jump(aggregate.zeta);
    return aggregate.valid;
  }
  /// Sets the state and the held reference to exactly `x` and `reference`: a rejoining agent
  /// resumes from what its process had (ChannelEvent::restore). Throws std::invalid_argument
  /// naming both sizes when x.size() != system().state_dim().
  void restore(const State& x, const Vec2& reference);
  /// Tracks the held reference over (t0, t1].
  void flow(double t0, double t1);

 private:
  int id_;
  Vec2 displacement_;
  IntegratorSpec integrator_;
  Modulation modulation_;
  std::unique_ptr<TrackingSystem> system_;
  State x_;
  Vec2 reference_;
  double initial_heading_;
};

/// Agent `index` of `run` (0 <= index < n), with the run's integrator and radio: the one way the
/// simulator and the agent process make an agent.
FormationAgent run_agent(const RunSpec& run, std::size_t index);

}  // namespace otaform::core
