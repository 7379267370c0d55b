#include "core/velocity_command.h"

#include <gtest/gtest.h>

#include "core/car_like.h"
#include "core/differential_drive.h"
#include "core/double_integrator.h"
#include "core/dynamics_factory.h"
#include "core/single_integrator.h"
#include "core/unicycle.h"

namespace otaform::core {
namespace {

TEST(VelocityCommand, SingleIntegratorCommandIsItsLawsWorldVelocityToTheLastBit) {
  const SingleIntegrator system(SingleIntegratorParams{1.5});
  const State x = system.initial_state(Vec2(3.0, 1.0), 0.0);
  const Vec2 r(-0.25, 2.125);

  const auto command = velocity_command(SingleIntegratorParams{1.5}, system, x, r);

  ASSERT_TRUE(command.has_value());
  // What a robot integrating the command must reproduce from the messages alone (docs/ros2.md).
  EXPECT_EQ(command->linear.x(), -1.5 * (3.0 - -0.25));
  EXPECT_EQ(command->linear.y(), -1.5 * (1.0 - 2.125));
  EXPECT_EQ(command->angular, 0.0);
}

/// (v, omega) of a law against the body-frame command: forward = v, no sideways speed, yaw rate =
/// omega; and the rates rebuilt from the command equal the model's derivative.
void expect_unicycle_command(const DynamicsSpec& spec, const TrackingSystem& system, const State& x,
                             const Vec2& r, const Vec2& v_omega) {
  const auto command = velocity_command(spec, system, x, r);
  ASSERT_TRUE(command.has_value());
  EXPECT_NEAR(command->linear.x(), v_omega(0), 1e-12);
  EXPECT_NEAR(command->linear.y(), 0.0, 1e-12);
  EXPECT_EQ(command->angular, v_omega(1));
  State dx;
  system.derivative(x, r, dx);
  const double th = x(2);
  EXPECT_NEAR(command->linear.x() * std::cos(th), dx(0), 1e-12);
  EXPECT_NEAR(command->linear.x() * std::sin(th), dx(1), 1e-12);
}

TEST(VelocityCommand, HeadwayPlatformsCommandTheirLawsForwardSpeedAndYawRate) {
  const Vec2 r(2.0, -1.0);
  UnicycleParams unicycle_params;
  unicycle_params.law = {2.0, 0.3, 0.8};
  const Unicycle unicycle(unicycle_params);
  const State x = unicycle.initial_state(Vec2(-1.0, 0.5), 2.0);
  expect_unicycle_command(unicycle_params, unicycle, x, r, unicycle.control(x, r));

  DifferentialDriveParams drive_params;
  drive_params.max_wheel_speed = 5.0;  // saturated here: the command is the applied (v, omega)
  const DifferentialDrive drive(drive_params);
  ASSERT_LT(drive.saturation_scale(x, r), 1.0);
  expect_unicycle_command(drive_params, drive, x, r, drive.control(x, r));
}

TEST(VelocityCommand, CarLikeCommandsItsSpeedAndTheYawRateOfItsCurvature) {
  const CarLike car(CarLikeParams{});
  const State x = car.initial_state(Vec2(0.0, 0.0), 0.3);
  const Vec2 r(4.0, 1.0);
  const Vec2 v_c = car.control(x, r);
  expect_unicycle_command(CarLikeParams{}, car, x, r, Vec2(v_c(0), v_c(0) * v_c(1)));
}

TEST(VelocityCommand, OnlyPlatformsWhoseStateIsTheirPoseAreVelocityCommanded) {
  EXPECT_TRUE(velocity_commanded(SingleIntegratorParams{}));
  EXPECT_TRUE(velocity_commanded(UnicycleParams{}));
  EXPECT_TRUE(velocity_commanded(DifferentialDriveParams{}));
  EXPECT_TRUE(velocity_commanded(CarLikeParams{}));
  EXPECT_FALSE(velocity_commanded(DoubleIntegratorParams{}));
  const DoubleIntegrator accelerated(DoubleIntegratorParams{});
  EXPECT_FALSE(velocity_command(DoubleIntegratorParams{}, accelerated,
                                accelerated.initial_state(Vec2(1.0, 1.0), 0.0), Vec2::Zero())
                   .has_value());
}

// What each entry of the dynamics table declares (kVelocityCommanded) is what its system is: a
// state that is the pose and nothing else, the position or the position and heading.
TEST(VelocityCommand, TheTablesDeclarationAgreesWithEverySystemsState) {
  for (const std::string_view name : model_names<DynamicsSpec>()) {
    const DynamicsSpec spec = *default_model<DynamicsSpec>(name);
    const auto system = make_tracking_system(spec);
    const State x = system->initial_state(Vec2(1.0, -2.0), 0.5);
    const bool pose_only = system->state_dim() == (system->heading(x).has_value() ? 3 : 2);
    EXPECT_EQ(velocity_commanded(spec), pose_only) << name;
    EXPECT_EQ(velocity_command(spec, *system, x, Vec2(3.0, 1.0)).has_value(), pose_only) << name;
  }
}

TEST(VelocityCommand, AStateOfAnotherSizeHasNoCommand) {
  const Unicycle unicycle(UnicycleParams{});
  State x(2);
  x << 1.0, 2.0;
  EXPECT_FALSE(velocity_command(UnicycleParams{}, unicycle, x, Vec2::Zero()).has_value());
}

}  // namespace
}  // namespace otaform::core
