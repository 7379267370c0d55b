#include "config/agent_resolver.h"

#include <cmath>
#include <string>
#include <type_traits>
#include <variant>

#include "config/core_json.h"
#include "config/limits.h"
#include "config/scenario_error.h"
#include "core/random_stream.h"

namespace otaform::config {
namespace {

using core::RandomStream;
using core::StreamPurpose;
using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

struct Interval {
  double lo;
  double hi;
};

/// [lo, hi] with lo <= hi (the schema has checked the shape).
Interval interval(const json& value, const JsonPath& path) {
  const Interval result{value.at(0).get<double>(), value.at(1).get<double>()};
  if (result.lo > result.hi) throw_at(path, value, "expected an interval [lo, hi] with lo <= hi");
  return result;
}

/// A number, or one agent's draw: {"uniform": [lo, hi]} -> U[lo, hi);
/// {"minus_log_uniform": {lo, hi, scale}} -> -scale ln a, a ~ U[lo, hi); {"over_T": c} -> c / T.
double resolve_value(const json& spec, const JsonPath& path, RandomStream stream,
                     std::optional<double> fixed_T) {
  if (spec.is_number()) return spec.get<double>();
  if (const auto u = spec.find("uniform"); u != spec.end()) {
    const Interval range = interval(*u, path / "uniform");
    return stream.uniform(range.lo, range.hi);
  }
  if (const auto m = spec.find("minus_log_uniform"); m != spec.end()) {
    const double lo = m->at("lo").get<double>();
    const double hi = m->at("hi").get<double>();
    if (lo > hi) throw_at(path / "minus_log_uniform", *m, "expected lo <= hi");
    return -m->at("scale").get<double>() * std::log(stream.uniform(lo, hi));
  }
  const double c = spec.at("over_T").get<double>();
  if (!fixed_T) {
    throw_at(path, spec,
             "expected a number or a draw: {\"over_T\": c} means c / T and needs a fixed T "
             "(timing.T is a range)");
  }
  return c / *fixed_T;
}

/// The model the table names, each parameter a number or its own per-agent draw (the table's
/// draw index j keys the stream).
core::DynamicsSpec resolve_dynamics(const json& dynamics, const JsonPath& path, std::uint64_t seed,
                                    std::uint64_t agent, std::optional<double> fixed_T) {
  core::DynamicsSpec spec = named_model<core::DynamicsSpec>(dynamics.at("model"), path / "model");
  std::visit(
      [&](auto& params) {
        for (const auto& param : core::params_of<std::decay_t<decltype(params)>>()) {
          const RandomStream stream(seed, StreamPurpose::kGain, 0, agent,
                                    static_cast<std::uint64_t>(param.draw));
          param.ref(params) =
              resolve_value(dynamics.at(param.name), path / param.name, stream, fixed_T);
        }
      },
      spec);
  return spec;
}

core::Vec2 vec2(const json& value) {
  return {value.at(0).get<double>(), value.at(1).get<double>()};
}

std::vector<core::AgentSpec> explicit_agents(const json& list, const JsonPath& path,
                                             std::uint64_t seed, std::optional<double> fixed_T) {
  const std::size_t n = list.size();
  if (n > static_cast<std::size_t>(kMaxAgents)) {
    throw ScenarioError(path.str(), "",
                        "has " + std::to_string(n) + " agents, expected at most " +
                            std::to_string(kMaxAgents) + " (docs/limits.md)");
  }
  std::vector<core::AgentSpec> agents(n);
  std::vector<std::optional<std::size_t>> seen_at(n);  // id -> position in the list
  const std::string ids = "0.." + std::to_string(n - 1);
  for (std::size_t k = 0; k < n; ++k) {
    const json& entry = list.at(k);
    const JsonPath where = path[k];
    const auto id = static_cast<std::size_t>(checked_integer(
        entry.at("id"), where / "id", 0, static_cast<std::int64_t>(n) - 1,
        "expected an id in " + ids + " (the ids of " + std::to_string(n) + " agents are 0..n-1)"));
    if (seen_at[id]) {
      throw_at(where / "id", entry.at("id"),
               "expected each id in " + ids + " once (" + (path[*seen_at[id]] / "id").str() +
                   " has it too)");
    }
    seen_at[id] = k;
    core::AgentSpec& agent = agents[id];
    agent.id = static_cast<int>(id);
    agent.displacement = vec2(entry.at("displacement"));
    agent.position = vec2(entry.at("position"));
    agent.heading = entry.at("heading").get<double>();
    agent.dynamics = resolve_dynamics(entry.at("dynamics"), where / "dynamics", seed, id, fixed_T);
  }
  return agents;
}

std::vector<core::AgentSpec> generated_agents(const json& generator, const JsonPath& path,
                                              std::uint64_t seed, std::optional<double> fixed_T) {
  const auto n = static_cast<std::size_t>(checked_integer(
      generator.at("count"), path / "count", 2, kMaxAgents,
      "expected an integer count in 2.." + std::to_string(kMaxAgents) + " (docs/limits.md)"));
  const json& polygon = generator.at("formation").at("polygon");
  const double radius = polygon.at("radius").get<double>();
  const double phase = polygon.at("phase").get<double>();
  const JsonPath box_path = path / "initial_position" / "uniform_box";
  const json& box = generator.at("initial_position").at("uniform_box");
  const Interval x = interval(box.at("x"), box_path / "x");
  const Interval y = interval(box.at("y"), box_path / "y");
  std::vector<core::AgentSpec> agents(n);
  for (std::size_t i = 0; i < n; ++i) {
    core::AgentSpec& agent = agents[i];
    agent.id = static_cast<int>(i);
    // d_i = R (cos(phase + 2 pi i / n), sin(phase + 2 pi i / n))
    const double angle = phase + 2.0 * kPi * static_cast<double>(i) / static_cast<double>(n);
    agent.displacement = radius * core::Vec2(std::cos(angle), std::sin(angle));
    RandomStream position(seed, StreamPurpose::kInitialPosition, 0, i);
    agent.position.x() = position.uniform(x.lo, x.hi);
    agent.position.y() = position.uniform(y.lo, y.hi);
    agent.heading =
        resolve_value(generator.at("initial_heading"), path / "initial_heading",
                      RandomStream(seed, StreamPurpose::kInitialHeading, 0, i), std::nullopt);
    agent.dynamics =
        resolve_dynamics(generator.at("dynamics"), path / "dynamics", seed, i, fixed_T);
  }
  return agents;
}

}  // namespace

std::vector<core::AgentSpec> resolve_agents(const nlohmann::json& agents, const JsonPath& path,
                                            std::uint64_t seed, std::optional<double> fixed_T) {
  return agents.is_array() ? explicit_agents(agents, path, seed, fixed_T)
                           : generated_agents(agents, path, seed, fixed_T);
}

}  // namespace otaform::config
