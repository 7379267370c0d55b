#include "core/model_table.h"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <type_traits>

#include "core/scenario.h"

namespace otaform::core {
namespace {

template <class P>
constexpr bool kSpecial = std::is_same_v<P, TraceCoefficients>;

template <class Variant>
void expect_distinct_names() {
  std::set<std::string_view> seen;
  for (const std::string_view name : model_names<Variant>()) {
    EXPECT_FALSE(name.empty());
    EXPECT_TRUE(seen.insert(name).second) << name << " twice";
  }
}

TEST(ModelTable, NamesAreDistinct) {
  expect_distinct_names<DynamicsSpec>();
  expect_distinct_names<CoefficientSpec>();
}

template <class Variant>
void expect_named_models_are_the_defaults() {
  std::size_t index = 0;
  for_each_model<Variant>([&](const auto& defaults) {
    using P = std::decay_t<decltype(defaults)>;
    const std::string_view name = ModelTraits<P>::kName;
    const std::optional<Variant> model = default_model<Variant>(name);
    ASSERT_TRUE(model.has_value()) << name;
    EXPECT_EQ(model->index(), index) << name;
    EXPECT_EQ(model_name(*model), name);
    if constexpr (!kSpecial<P>) {
      EXPECT_TRUE(same_model(*model, Variant(defaults))) << name;
    }
    ++index;
  });
  EXPECT_FALSE(default_model<Variant>("tank").has_value());
  EXPECT_FALSE(default_model<Variant>("").has_value());
}

TEST(ModelTable, DefaultModelIsTheNamedModelWithItsDefaultsAndNothingForOtherNames) {
  expect_named_models_are_the_defaults<DynamicsSpec>();
  expect_named_models_are_the_defaults<CoefficientSpec>();
}

/// Distinct names and distinct members: two entries cannot fill the same double (params_of
/// checks by size that there are as many as P has members).
template <class Variant>
void expect_own_members() {
  for_each_model<Variant>([](auto params) {
    using P = decltype(params);
    if constexpr (!kSpecial<P>) {
      std::set<std::string> names;
      std::set<const double*> members;
      for (const auto& param : params_of<P>()) {
        EXPECT_TRUE(names.insert(param.name).second) << ModelTraits<P>::kName << "." << param.name;
        EXPECT_TRUE(members.insert(&param.ref(params)).second)
            << ModelTraits<P>::kName << "." << param.name << " shares a member";
      }
    }
  });
}

TEST(ModelTable, EveryParameterHasItsOwnNameAndMember) {
  expect_own_members<DynamicsSpec>();
  expect_own_members<CoefficientSpec>();
}

TEST(ModelTable, DynamicsDrawIndicesAreTheStreamsScenariosHaveAlwaysUsed) {
  // RandomStream(seed, kGain, 0, i, j): changing a j changes every drawn scenario's numbers.
  const std::map<std::string, std::map<std::string, int>> expected = {
      {"single_integrator", {{"k", 0}}},
      {"unicycle", {{"gamma", 0}, {"mu", 1}, {"kappa", 2}}},
      {"double_integrator", {{"kp", 0}, {"kd", 1}}},
      {"differential_drive",
       {{"gamma", 0},
        {"mu", 1},
        {"kappa", 2},
        {"wheel_radius", 3},
        {"axle_length", 4},
        {"max_wheel_speed", 5}}},
      {"car_like", {{"gamma", 0}, {"wheelbase", 1}, {"max_steering", 2}}},
  };
  for_each_model<DynamicsSpec>([&](const auto& defaults) {
    using P = std::decay_t<decltype(defaults)>;
    const std::string name(ModelTraits<P>::kName);
    std::map<std::string, int> draws;
    std::set<int> indices;
    for (const auto& param : params_of<P>()) {
      draws[param.name] = param.draw;
      EXPECT_GE(param.draw, 0) << name << "." << param.name;
      EXPECT_TRUE(indices.insert(param.draw).second) << name << "." << param.name;
      EXPECT_EQ(param.presence, Presence::kDefaulted) << name << "." << param.name;
    }
    if (const auto known = expected.find(name); known != expected.end()) {
      EXPECT_EQ(draws, known->second) << name;
    }
  });
}

TEST(ModelTable, CoefficientParametersHaveNoPerAgentDraw) {
  for_each_model<CoefficientSpec>([](const auto& defaults) {
    using P = std::decay_t<decltype(defaults)>;
    if constexpr (!kSpecial<P>) {
      for (const auto& param : params_of<P>()) {
        EXPECT_EQ(param.draw, Param<P>::kNoDraw) << ModelTraits<P>::kName << "." << param.name;
      }
    }
  });
}

template <class Variant>
void expect_every_parameter_compared() {
  for_each_model<Variant>([](const auto& defaults) {
    using P = std::decay_t<decltype(defaults)>;
    if constexpr (!kSpecial<P>) {
      EXPECT_TRUE(same_model(Variant(defaults), Variant(defaults)));
      for (const auto& param : params_of<P>()) {
        P changed = defaults;
        param.ref(changed) += 0.25;
        EXPECT_FALSE(same_model(Variant(defaults), Variant(changed)))
            << ModelTraits<P>::kName << "." << param.name;
      }
    }
  });
}

TEST(ModelTable, SameModelComparesEveryParameter) {
  expect_every_parameter_compared<DynamicsSpec>();
  expect_every_parameter_compared<CoefficientSpec>();
}

TEST(ModelTable, SameModelTellsModelsWithEqualParametersApart) {
  EXPECT_FALSE(same_model(CoefficientSpec(UniformCoefficients{0.2}),
                          CoefficientSpec(StaticCoefficients{0.2})));
  EXPECT_FALSE(same_model(DynamicsSpec(UnicycleParams{}), DynamicsSpec(DifferentialDriveParams{})));
}

TEST(ModelTable, TracesAreTheSameWhenTheirFileAndContentsAre) {
  const auto contents = std::make_shared<const CoefficientTrace>();
  const CoefficientSpec a = TraceCoefficients{"/t.json", contents};

  EXPECT_TRUE(same_model(a, CoefficientSpec(TraceCoefficients{"/t.json", contents})));
  EXPECT_FALSE(same_model(a, CoefficientSpec(TraceCoefficients{"/u.json", contents})));
  EXPECT_FALSE(same_model(a, CoefficientSpec(TraceCoefficients{
                                 "/t.json", std::make_shared<const CoefficientTrace>()})));
}

TEST(ModelTable, SameSystemSeesAgentAndTimelineModelParameters) {
  RunSpec a;
  a.agents.resize(2);
  a.agents[1].dynamics = DifferentialDriveParams{};
  a.channel.timeline.push_back(ChannelEvent{});
  a.channel.timeline[0].coefficients = RicianCoefficients{2.0};
  ASSERT_TRUE(same_system(a, a));

  RunSpec wheel = a;
  std::get<DifferentialDriveParams>(wheel.agents[1].dynamics).wheel_radius = 0.2;
  RunSpec law = a;
  std::get<DifferentialDriveParams>(law.agents[1].dynamics).law.mu = 1.0;
  RunSpec fading = a;
  std::get<RicianCoefficients>(*fading.channel.timeline[0].coefficients).floor = 0.01;
  RunSpec coefficients = a;
  coefficients.channel.coefficients = UniformCoefficients{0.1};

  EXPECT_FALSE(same_system(a, wheel));
  EXPECT_FALSE(same_system(a, law));
  EXPECT_FALSE(same_system(a, fading));
  EXPECT_FALSE(same_system(a, coefficients));
}

TEST(ModelTable, AModelReadsPositionsWhenItsEntrySaysSo) {
  for_each_model<CoefficientSpec>([](const auto& defaults) {
    using P = std::decay_t<decltype(defaults)>;
    EXPECT_EQ(needs_positions(CoefficientSpec(defaults)), ModelTraits<P>::kNeedsPositions)
        << ModelTraits<P>::kName;
  });
  EXPECT_TRUE(needs_positions(CoefficientSpec(PathLossCoefficients{})));  // distances
  EXPECT_FALSE(needs_positions(CoefficientSpec(UniformCoefficients{})));  // the paper's xi
  EXPECT_FALSE(needs_positions(CoefficientSpec(RayleighCoefficients{})));
}

}  // namespace
}  // namespace otaform::core
