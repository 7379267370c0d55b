#include "core/dynamics_factory.h"

#include <gtest/gtest.h>

namespace otaform::core {
namespace {

TEST(DynamicsFactory, SingleIntegratorSpecGivesSingleIntegrator) {
  const auto system = make_tracking_system(SingleIntegratorParams{3.0});

  EXPECT_EQ(system->name(), "single_integrator");
  EXPECT_EQ(system->state_dim(), 2);
  EXPECT_EQ(system->bound()->lambda, 3.0);
}

TEST(DynamicsFactory, UnicycleSpecGivesUnicycleWithItsParameters) {
  const auto system = make_tracking_system(UnicycleParams{HeadwayLaw{4.0, 1.0, 0.5}});

  EXPECT_EQ(system->name(), "unicycle");
  EXPECT_EQ(system->state_dim(), 3);
  EXPECT_EQ(system->bound()->lambda, 4.0);
  EXPECT_DOUBLE_EQ(system->bound()->C, 3.0);
}

TEST(DynamicsFactory, DoubleIntegratorSpecGivesDoubleIntegrator) {
  const auto system = make_tracking_system(DoubleIntegratorParams{4.0, 1.0});

  EXPECT_EQ(system->name(), "double_integrator");
  EXPECT_EQ(system->state_dim(), 4);
  EXPECT_NEAR(system->bound()->lambda, 0.5, 1e-12);
}

TEST(DynamicsFactory, DifferentialDriveSpecGivesDifferentialDrive) {
  const auto system = make_tracking_system(DifferentialDriveParams{});

  EXPECT_EQ(system->name(), "differential_drive");
  EXPECT_EQ(system->state_dim(), 3);
  EXPECT_FALSE(system->bound().has_value());
}

TEST(DynamicsFactory, CarLikeSpecGivesCarLike) {
  const auto system = make_tracking_system(CarLikeParams{});

  EXPECT_EQ(system->name(), "car_like");
  EXPECT_EQ(system->state_dim(), 3);
  EXPECT_FALSE(system->bound().has_value());
}

TEST(DynamicsFactory, EveryModelBuildsTheSystemItsTableEntryNames) {
  for_each_model<DynamicsSpec>([](const auto& params) {
    const auto system = make_tracking_system(params);

    ASSERT_NE(system, nullptr);
    EXPECT_EQ(system->name(), model_name(DynamicsSpec(params)));
  });
}

TEST(DynamicsFactory, InitialStateSizeMatchesStateDimension) {
  const DynamicsSpec specs[] = {SingleIntegratorParams{}, UnicycleParams{},
                                DoubleIntegratorParams{}, DifferentialDriveParams{},
                                CarLikeParams{}};
  for (const DynamicsSpec& spec : specs) {
    const auto system = make_tracking_system(spec);

    const State x = system->initial_state(Vec2(1.0, -1.0), 0.5);

    EXPECT_EQ(x.size(), system->state_dim()) << system->name();
    EXPECT_EQ(system->position(x), Vec2(1.0, -1.0)) << system->name();
  }
}

}  // namespace
}  // namespace otaform::core
