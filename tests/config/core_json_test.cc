#include "config/core_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <variant>

#include "scenario_samples.h"

namespace otaform::config {
namespace {

using nlohmann::json;
using testing::error_of;
using ::testing::HasSubstr;

TEST(NamedModel, AKnownNameGivesThatModelWithItsDefaults) {
  const core::DynamicsSpec car = named_model<core::DynamicsSpec>(json("car_like"), JsonPath("m"));
  const core::CoefficientSpec rician =
      named_model<core::CoefficientSpec>(json("rician"), JsonPath("k"));

  ASSERT_TRUE(std::holds_alternative<core::CarLikeParams>(car));
  EXPECT_TRUE(core::same_model(car, core::DynamicsSpec(core::CarLikeParams{})));
  ASSERT_TRUE(std::holds_alternative<core::RicianCoefficients>(rician));
}

TEST(NamedModel, AnUnknownNameThrowsNamingTheFieldTheValueAndTheModels) {
  // The schema's enum rejects these first; past it, no name may fall back to a default model.
  const std::string dynamics = error_of([] {
    named_model<core::DynamicsSpec>(json("tank"), JsonPath("base.agents") / "dynamics" / "model");
  });
  const std::string coefficients = error_of([] {
    named_model<core::CoefficientSpec>(json(3), JsonPath("command.coefficients") / "kind");
  });

  EXPECT_EQ(dynamics,
            "base.agents.dynamics.model = \"tank\", expected one of single_integrator, unicycle, "
            "double_integrator, differential_drive, car_like");
  EXPECT_THAT(coefficients, HasSubstr("command.coefficients.kind = 3, expected one of uniform, "
                                      "static, rayleigh, rician, path_loss, trace"));
}

TEST(ModelParams, WriteThenReadGivesTheSameParameters) {
  core::DifferentialDriveParams written;
  written.law = {2.0, 0.5, 0.7};
  written.max_wheel_speed = 12.0;
  json doc = json::object();

  write_params(written, doc);
  core::DifferentialDriveParams read;
  read_params(doc, read);

  EXPECT_EQ(doc, json::parse(R"({"gamma": 2.0, "mu": 0.5, "kappa": 0.7, "wheel_radius": 0.1,
                                 "axle_length": 0.5, "max_wheel_speed": 12.0})"));
  EXPECT_TRUE(core::same_params(read, written));
}

}  // namespace
}  // namespace otaform::config
