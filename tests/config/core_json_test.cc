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
  // (A name no example of docs/platforms.md or docs/channels.md adds.)
  const std::string dynamics = error_of([] {
    named_model<core::DynamicsSpec>(json("no_such_model"),
                                    JsonPath("base.agents") / "dynamics" / "model");
  });
  const std::string coefficients = error_of([] {
    named_model<core::CoefficientSpec>(json(3), JsonPath("command.coefficients") / "kind");
  });

  EXPECT_EQ(dynamics, "base.agents.dynamics.model = \"no_such_model\", expected one of " +
                          model_name_list<core::DynamicsSpec>());
  EXPECT_THAT(coefficients, HasSubstr("command.coefficients.kind = 3, expected one of " +
                                      model_name_list<core::CoefficientSpec>()));
  // Every model of the tables is in the list, in the tables' order.
  std::string names;
  for (const auto name : core::model_names<core::DynamicsSpec>()) {
    names += (names.empty() ? "" : ", ") + std::string(name);
  }
  EXPECT_EQ(model_name_list<core::DynamicsSpec>(), names);
  EXPECT_THAT(names, HasSubstr("single_integrator, unicycle, double_integrator"));
}

TEST(ReadEnum, ASpellingGivesItsValueAndWritesBackTheSame) {
  for (const auto& [value, name] : EnumSpellings<core::TopologyKind>::values) {
    EXPECT_EQ(read_enum<core::TopologyKind>(json(name), JsonPath("k")), value);
    EXPECT_EQ(json(value), json(name));
  }
  EXPECT_EQ(read_enum<core::Protocol>(json("node_to_node"), JsonPath("p")),
            core::Protocol::kNodeToNode);
  EXPECT_EQ(json(core::IntegratorMethod::kEuler), json("euler"));
}

TEST(ReadEnum, AnUnknownSpellingThrowsNamingTheFieldTheValueAndTheSpellings) {
  // nlohmann's enum mapping took an unknown string for the first value (erdos_renyi, ota, rk4).
  EXPECT_EQ(
      error_of([] {
        read_enum<core::TopologyKind>(json("star"), JsonPath("base.channel") / "topology" / "kind");
      }),
      "base.channel.topology.kind = \"star\", expected one of erdos_renyi, erdos_renyi_sparse, "
      "complete, ring, geometric, switching");
  EXPECT_EQ(error_of([] { read_enum<core::Protocol>(json("OTA"), JsonPath("c") / "protocol"); }),
            "c.protocol = \"OTA\", expected one of ota, node_to_node");
  EXPECT_EQ(error_of([] { read_enum<core::IntegratorMethod>(json(4), JsonPath("i") / "method"); }),
            "i.method = 4, expected one of rk4, euler");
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
