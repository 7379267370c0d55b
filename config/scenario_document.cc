#include "config/scenario_document.h"

#include <stdexcept>
#include <variant>

#include "config/core_json.h"

namespace otaform::config {
namespace {

using nlohmann::json;

json vec2(const core::Vec2& v) { return json::array({v.x(), v.y()}); }

json dynamics_document(const core::DynamicsSpec& dynamics) {
  json doc = {{"model", model_name(dynamics)}};
  if (const auto* s = std::get_if<core::SingleIntegratorParams>(&dynamics)) {
    doc["k"] = s->k;
  } else if (const auto* u = std::get_if<core::UnicycleParams>(&dynamics)) {
    doc["gamma"] = u->gamma;
    doc["mu"] = u->mu;
    doc["kappa"] = u->kappa;
  } else if (const auto* d = std::get_if<core::DoubleIntegratorParams>(&dynamics)) {
    doc["kp"] = d->kp;
    doc["kd"] = d->kd;
  }
  return doc;
}

json agent_document(const core::AgentSpec& agent) {
  return {{"id", agent.id},
          {"displacement", vec2(agent.displacement)},
          {"position", vec2(agent.position)},
          {"heading", agent.heading},
          {"dynamics", dynamics_document(agent.dynamics)}};
}

json timing_document(const core::TimingSpec& timing) {
  const json period =
      timing.fixed() ? json(timing.T_min) : json{{"min", timing.T_min}, {"max", timing.T_max}};
  return {{"T", period}, {"horizon", timing.horizon}};
}

json channel_document(const core::ChannelSpec& channel) {
  json topology = {{"kind", channel.topology.kind}};
  if (channel.topology.kind == core::TopologyKind::kErdosRenyi) {
    topology["p"] = channel.topology.edge_probability;
  }
  json coefficients = {{"kind", channel.coefficients.kind}};
  if (channel.coefficients.kind == core::CoefficientKind::kTrace) {
    coefficients["file"] = channel.coefficients.trace_path;
  } else {
    coefficients["xi_min"] = channel.coefficients.xi_min;
  }
  return {{"protocol", channel.protocol}, {"topology", topology}, {"coefficients", coefficients}};
}

}  // namespace

std::string model_name(const core::DynamicsSpec& dynamics) {
  constexpr const char* kNames[] = {"single_integrator", "unicycle", "double_integrator"};
  static_assert(std::size(kNames) == std::variant_size_v<core::DynamicsSpec>);
  return kNames[dynamics.index()];
}

nlohmann::json run_document(const core::RunSpec& run) {
  json agents = json::array();
  for (const core::AgentSpec& agent : run.agents) agents.push_back(agent_document(agent));
  return {{"agents", agents},
          {"timing", timing_document(run.timing)},
          {"integrator", {{"method", run.integrator.method}, {"dt", run.integrator.dt}}},
          {"channel", channel_document(run.channel)}};
}

nlohmann::json resolved_document(const core::Scenario& scenario) {
  if (scenario.runs.empty()) throw std::invalid_argument("resolved_document: scenario has no runs");
  const json base = run_document(scenario.runs.front());
  json runs = json::array();
  for (const core::RunSpec& run : scenario.runs) {
    runs.push_back({{"label", run.label},
                    {"slug", run.slug},
                    {"seed", run.seed},
                    {"override", merge_diff(base, run_document(run))}});
  }
  return {{"name", scenario.name}, {"seed", scenario.seed}, {"base", base}, {"runs", runs}};
}

nlohmann::json trace_document(const core::CoefficientTrace& trace) {
  json rounds = json::array();
  for (const core::Matrix& xi : trace.rounds) {
    json rows = json::array();
    for (Eigen::Index i = 0; i < xi.rows(); ++i) {
      json row = json::array();
      for (Eigen::Index j = 0; j < xi.cols(); ++j) row.push_back(xi(i, j));
      rows.push_back(row);
    }
    rounds.push_back({{"xi", rows}});
  }
  return {{"n", trace.n}, {"rounds", rounds}};
}

nlohmann::json merge_diff(const nlohmann::json& source, const nlohmann::json& target) {
  if (!source.is_object() || !target.is_object()) return target;
  json patch = json::object();
  for (const auto& item : source.items()) {
    if (!target.contains(item.key())) patch[item.key()] = nullptr;  // removes it
  }
  for (const auto& item : target.items()) {
    const auto old = source.find(item.key());
    if (old == source.end()) {
      patch[item.key()] = item.value();
    } else if (*old != item.value()) {
      patch[item.key()] = merge_diff(*old, item.value());
    }
  }
  return patch;
}

}  // namespace otaform::config
