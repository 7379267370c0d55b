#include "config/scenario_document.h"

#include <stdexcept>
#include <variant>
#include <vector>

#include "config/core_json.h"
#include "core/overloaded.h"
#include "core/topology.h"

namespace otaform::config {
namespace {

using nlohmann::json;

json vec2(const core::Vec2& v) { return json::array({v.x(), v.y()}); }

json dynamics_document(const core::DynamicsSpec& dynamics) {
  json doc = {{"model", std::string(core::model_name(dynamics))}};
  std::visit([&doc](const auto& params) { write_params(params, doc); }, dynamics);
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

json edge_list(const core::Matrix& graph) {
  json edges = json::array();
  for (Eigen::Index j = 0; j < graph.cols(); ++j) {
    for (Eigen::Index i = 0; i < graph.rows(); ++i) {
      if (i != j && graph(i, j) != 0.0) edges.push_back({j, i});
    }
  }
  return edges;
}

json topology_document(const core::TopologySpec& topology) {
  json doc = {{"kind", topology.kind}};
  switch (core::topology_entry(topology.kind).parameter) {
    case core::TopologyParameter::kEdgeProbability:
      doc["p"] = topology.edge_probability;
      break;
    case core::TopologyParameter::kRadius:
      doc["radius"] = topology.radius;
      break;
    case core::TopologyParameter::kPeriod:
      doc["period"] = topology.period;
      if (!topology.sequence.empty()) {
        json graphs = json::array();
        for (const core::Matrix& g : topology.sequence) graphs.push_back(edge_list(g));
        doc["graphs"] = graphs;
      }
      break;
    case core::TopologyParameter::kNone:
      break;
  }
  return doc;
}

json coefficients_document(const core::CoefficientSpec& coefficients) {
  json doc = {{"kind", std::string(core::model_name(coefficients))}};
  std::visit(core::Overloaded{
                 [&doc](const core::TraceCoefficients& trace) {
                   doc[core::ModelTraits<core::TraceCoefficients>::kFileField] = trace.path;
                 },
                 [&doc](const auto& params) { write_params(params, doc); },
             },
             coefficients);
  return doc;
}

json impairments_document(const core::ImpairmentSpec& impairments) {
  json doc = {{"dropout", impairments.dropout}, {"slot_drift", impairments.slot_drift}};
  if (impairments.outages.enabled()) {
    doc["outages"] = {{"p_good_bad", impairments.outages.p_good_bad},
                      {"p_bad_good", impairments.outages.p_bad_good}};
  }
  if (impairments.noise) doc["noise"] = {{"snr_db", impairments.snr_db}};
  return doc;
}

json restore_document(const core::StateRestore& restore) {
  return {{"agent", restore.agent},
          {"state", std::vector<double>(restore.state.begin(), restore.state.end())},
          {"reference", vec2(restore.reference)}};
}

bool unimpaired(const core::ImpairmentSpec& i) {
  return !i.outages.enabled() && i.dropout == 0.0 && i.slot_drift == 0.0 && !i.noise;
}

json radio_document(const core::RadioSpec& radio) {
  return {{"power", radio.power},
          {"range",
           {{"x", json::array({radio.lo.x(), radio.hi.x()})},
            {"y", json::array({radio.lo.y(), radio.hi.y()})}}},
          {"min_power", radio.min_power}};
}

json duplex_document(const core::DuplexSpec& duplex) {
  return {{"groups", duplex.groups},
          {"assignment", duplex.assignment},
          {"self_weight", duplex.self_weight}};
}

bool default_duplex(const core::DuplexSpec& d) {
  const core::DuplexSpec none;
  return d.groups == none.groups && d.assignment == none.assignment &&
         d.self_weight == none.self_weight;
}

/// Impairments, radio, duplex and timeline appear only when the run has them, so that scenarios
/// written before they existed keep their documents and hashes.
json channel_document(const core::ChannelSpec& channel) {
  json doc = {{"protocol", channel.protocol},
              {"topology", topology_document(channel.topology)},
              {"coefficients", coefficients_document(channel.coefficients)}};
  if (!unimpaired(channel.impairments))
    doc["impairments"] = impairments_document(channel.impairments);
  if (channel.radio) doc["radio"] = radio_document(*channel.radio);
  if (!default_duplex(channel.duplex)) doc["duplex"] = duplex_document(channel.duplex);
  if (!channel.timeline.empty()) {
    json timeline = json::array();
    for (const core::ChannelEvent& event : channel.timeline)
      timeline.push_back(event_document(event));
    doc["timeline"] = timeline;
  }
  return doc;
}

}  // namespace

nlohmann::json event_document(const core::ChannelEvent& event) {
  json doc = {{"round", event.round}};
  if (event.topology) doc["topology"] = topology_document(*event.topology);
  if (event.coefficients) doc["coefficients"] = coefficients_document(*event.coefficients);
  if (event.impairments) doc["impairments"] = impairments_document(*event.impairments);
  if (!event.leave.empty()) doc["leave"] = event.leave;
  if (!event.join.empty()) doc["join"] = event.join;
  if (!event.late.empty()) doc["late"] = event.late;
  if (!event.held.empty()) doc["held"] = event.held;
  if (!event.restore.empty()) {
    json restores = json::array();
    for (const core::StateRestore& restore : event.restore) {
      restores.push_back(restore_document(restore));
    }
    doc["restore"] = restores;
  }
  return doc;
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

namespace {

json matrix_rows(const core::Matrix& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

nlohmann::json trace_document(const core::CoefficientTrace& trace) {
  json rounds = json::array();
  for (std::size_t k = 0; k < trace.rounds.size(); ++k) {
    json round = {{"xi", matrix_rows(trace.rounds[k])}};
    const int r = static_cast<int>(k);
    if (const std::vector<int>* groups = trace.groups_of(r)) round["groups"] = *groups;
    if (const core::Matrix* noise = trace.noise_of(r)) round["noise"] = matrix_rows(*noise);
    rounds.push_back(round);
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
