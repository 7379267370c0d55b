#pragma once
/// The velocity command of a platform driven from outside (a robot that takes velocity commands,
/// e.g. ROS 2's cmd_vel): what its tracking law asks for at a sampled state, held over the next
/// period (a zero-order hold of the law instead of the continuous closed loop).

#include <optional>

#include "core/dynamics_models.h"
#include "core/tracking_system.h"
#include "core/types.h"

namespace otaform::core {

/// A planar velocity in the platform's body frame: linear = (forward, leftward) m/s, angular =
/// yaw rate rad/s. A platform without a heading (a point mass) has its body frame aligned with the
/// world's: linear is then its world velocity.
struct VelocityCommand {
  Vec2 linear = Vec2::Zero();
  double angular = 0.0;
};

/// Whether the platform `spec` names is driven by velocities, as its entry of the dynamics table
/// declares (ModelTraits<P>::kVelocityCommanded, core/dynamics_models.h): single integrator,
/// unicycle, differential drive and car-like are; a double integrator (driven by accelerations)
/// is not.
bool velocity_commanded(const DynamicsSpec& spec);

/// The command of `system`'s law (the system of `spec`, core::make_tracking_system) at state x
/// toward reference r: the pose rates of x' = f(x, u(x, r)) (TrackingSystem::derivative) in the
/// body frame. Without a heading, linear = p'; with heading th, linear = (e . p', (J e) . p') with
/// e = (cos th, sin th), angular = th'. nullopt when !velocity_commanded(spec) or
/// x.size() != system.state_dim().
std::optional<VelocityCommand> velocity_command(const DynamicsSpec& spec,
                                                const TrackingSystem& system, const State& x,
                                                const Vec2& r);

}  // namespace otaform::core
