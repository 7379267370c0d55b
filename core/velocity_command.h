#pragma once
/// The velocity command of a platform driven from outside (a robot that takes velocity commands,
/// e.g. ROS 2's cmd_vel): what its tracking law asks for at a sampled state, held over the next
/// period (a zero-order hold of the law instead of the continuous closed loop).

#include <optional>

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

/// Whether `system` is driven by velocities: its state is its pose and nothing else, i.e. the
/// position (2 values, no heading: single integrator) or the position and heading (3 values:
/// unicycle, differential drive, car-like). A double integrator (position and velocity, driven
/// by accelerations) is not.
bool velocity_commanded(const TrackingSystem& system);

/// The command of `system`'s law at state x toward reference r: the pose rates of
/// x' = f(x, u(x, r)) (TrackingSystem::derivative) in the body frame. Without a heading,
/// linear = p'; with heading th, linear = (e . p', (J e) . p') with e = (cos th, sin th), angular
/// = th'. nullopt when !velocity_commanded(system) or x.size() != system.state_dim().
std::optional<VelocityCommand> velocity_command(const TrackingSystem& system, const State& x,
                                                const Vec2& r);

}  // namespace otaform::core
