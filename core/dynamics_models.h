#pragma once
/// The table of dynamics models: for each platform its parameters (the struct, whose member
/// initialisers are the defaults) and its entry ModelTraits<Params> -- the scenario file's
/// "model" name, its fields with their per-agent draw indices, and how it is built. Adding a
/// platform: docs/platforms.md ("Adding a platform").

#include <array>
#include <memory>
#include <string_view>
#include <variant>

#include "core/model_table.h"

namespace otaform::core {

class TrackingSystem;

/// Entries of dynamics models also have
///   static constexpr bool kVelocityCommanded;                // driven by velocity commands
///   static std::unique_ptr<TrackingSystem> build(const P&);  // defined next to the system
/// which core::velocity_commanded and core::make_tracking_system read (a missing definition does
/// not compile, or not link). kVelocityCommanded: a robot can drive the platform by velocity
/// commands (ROS 2 cmd_vel, core/velocity_command.h): its state is its pose and nothing else,
/// the position (2 values) or the position and heading (3 values); tests/core check it against
/// each system's state.

/// u = -k (p - r).
struct SingleIntegratorParams {
  double k = 1.0;
};
template <>
struct ModelTraits<SingleIntegratorParams> {
  static constexpr std::string_view kName = "single_integrator";
  static constexpr std::array<Param<SingleIntegratorParams>, 1> kParams{{
      {"k", 0, [](auto& p) { return &p.k; }},
  }};
  static constexpr bool kVelocityCommanded = true;
  static std::unique_ptr<TrackingSystem> build(const SingleIntegratorParams& params);
};

/// The paper's headway feedback-linearization law: F(z) = -gamma z + mu J z, eps = kappa ||p - r||
/// (core/unicycle.h). Every platform driven by it holds one as `law`.
struct HeadwayLaw {
  double gamma = 1.0;
  double mu = 0.0;
  double kappa = 0.9;
};
/// The headway law's fields in the entry of any P with a `law`: per-agent draws j = 0, 1, 2.
template <class P>
constexpr std::array<Param<P>, 3> headway_law_params() {
  return {{
      {"gamma", 0, [](auto& p) { return &p.law.gamma; }},
      {"mu", 1, [](auto& p) { return &p.law.mu; }},
      {"kappa", 2, [](auto& p) { return &p.law.kappa; }},
  }};
}

/// A unicycle driven by the headway law (core/unicycle.h).
struct UnicycleParams {
  HeadwayLaw law;
};
template <>
struct ModelTraits<UnicycleParams> {
  static constexpr std::string_view kName = "unicycle";
  static constexpr std::array<Param<UnicycleParams>, 3> kParams =
      headway_law_params<UnicycleParams>();
  static constexpr bool kVelocityCommanded = true;
  static std::unique_ptr<TrackingSystem> build(const UnicycleParams& params);
};

/// p'' = -kp (p - r) - kd p'.
struct DoubleIntegratorParams {
  double kp = 1.0;
  double kd = 2.0;
};
template <>
struct ModelTraits<DoubleIntegratorParams> {
  static constexpr std::string_view kName = "double_integrator";
  static constexpr std::array<Param<DoubleIntegratorParams>, 2> kParams{{
      {"kp", 0, [](auto& p) { return &p.kp; }},
      {"kd", 1, [](auto& p) { return &p.kd; }},
  }};
  /// driven by accelerations: its state holds its velocity too
  static constexpr bool kVelocityCommanded = false;
  static std::unique_ptr<TrackingSystem> build(const DoubleIntegratorParams& params);
};

/// A differential-drive base driven by the headway law; wheel speeds wl, wr (rad/s) saturated at
/// max_wheel_speed with their ratio kept (core/differential_drive.h).
struct DifferentialDriveParams {
  HeadwayLaw law;
  double wheel_radius = 0.1;      ///< R, m
  double axle_length = 0.5;       ///< L, distance between the wheels, m
  double max_wheel_speed = 20.0;  ///< w_max, rad/s
};
template <>
struct ModelTraits<DifferentialDriveParams> {
  static constexpr std::string_view kName = "differential_drive";
  static constexpr std::array<Param<DifferentialDriveParams>, 6> kParams =
      join(headway_law_params<DifferentialDriveParams>(),
           std::array<Param<DifferentialDriveParams>, 3>{{
               {"wheel_radius", 3, [](auto& p) { return &p.wheel_radius; }},
               {"axle_length", 4, [](auto& p) { return &p.axle_length; }},
               {"max_wheel_speed", 5, [](auto& p) { return &p.max_wheel_speed; }},
           }});
  static constexpr bool kVelocityCommanded = true;
  static std::unique_ptr<TrackingSystem> build(const DifferentialDriveParams& params);
};

/// A kinematic bicycle (rear-axle position) with steering |delta| <= max_steering, tracking by
/// pure pursuit with speed gamma x (remaining arc length) (core/car_like.h).
struct CarLikeParams {
  double gamma = 1.0;         ///< rate of the arc-length decay, 1/s
  double wheelbase = 0.5;     ///< Lw, m
  double max_steering = 0.6;  ///< delta_max, rad, 0 < delta_max < pi/2
};
template <>
struct ModelTraits<CarLikeParams> {
  static constexpr std::string_view kName = "car_like";
  static constexpr std::array<Param<CarLikeParams>, 3> kParams{{
      {"gamma", 0, [](auto& p) { return &p.gamma; }},
      {"wheelbase", 1, [](auto& p) { return &p.wheelbase; }},
      {"max_steering", 2, [](auto& p) { return &p.max_steering; }},
  }};
  static constexpr bool kVelocityCommanded = true;
  static std::unique_ptr<TrackingSystem> build(const CarLikeParams& params);
};

/// One alternative per entry above; the order is the schema's enum order.
using DynamicsSpec = std::variant<SingleIntegratorParams, UnicycleParams, DoubleIntegratorParams,
                                  DifferentialDriveParams, CarLikeParams>;
static_assert(model_names<DynamicsSpec>().size() == std::variant_size_v<DynamicsSpec>);

}  // namespace otaform::core
