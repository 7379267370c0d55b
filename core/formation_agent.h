#pragma once
/// One agent's side of the hybrid system, shared by the simulator and the agent process.
///   jump at t_k:  r_i,k+ = d_i + zeta_i,k   (positions do not jump)
///   flow on (t_k, t_{k+1}]: track r_i,k+ with the agent's own controller.

#include <memory>

#include "core/scenario.h"
#include "core/tracking_system.h"
#include "core/types.h"
#include "core/wmac.h"

namespace otaform::core {

class FormationAgent {
 public:
  FormationAgent(const AgentSpec& spec, const IntegratorSpec& integrator);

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
  /// Slot amplitudes of this agent's broadcast: [p~_x, p~_y, 1] (1 in the normalization slot).
  SlotVector broadcast() const;
  /// r_i,k+ = d_i + zeta_i,k.
  void jump(const Vec2& zeta) { reference_ = displacement_ + zeta; }
  /// Takes round k's aggregate: jumps when it is valid, else holds the reference (nothing
  /// arrived, or the normalization slot summed to 0). Returns whether it jumped.
  bool receive(const Aggregate& aggregate) {
    if (aggregate.valid) jump(aggregate.zeta);
    return aggregate.valid;
  }
  /// Tracks the held reference over (t0, t1].
  void flow(double t0, double t1);

 private:
  int id_;
  Vec2 displacement_;
  IntegratorSpec integrator_;
  std::unique_ptr<TrackingSystem> system_;
  State x_;
  Vec2 reference_;
  double initial_heading_;
};

}  // namespace otaform::core
