#include "config/run_resolver.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <variant>

#include "config/agent_resolver.h"
#include "config/core_json.h"
#include "config/json_file.h"
#include "config/limits.h"
#include "config/scenario_error.h"
#include "core/dynamics_factory.h"
#include "core/overloaded.h"
#include "core/schedule.h"
#include "core/topology.h"

namespace otaform::config {
namespace {

using nlohmann::json;

std::string number(double x) { return json(x).dump(); }

/// The least chance a draw may have of giving every agent an in-neighbour (a necessary condition
/// for a strongly connected Erdos-Renyi graph; core::erdos_renyi_connectivity_bound).
constexpr double kMinConnectivity = 0.01;

core::TimingSpec resolve_timing(const json& timing, const JsonPath& path) {
  core::TimingSpec spec;
  const json& period = timing.at("T");
  if (period.is_number()) {
    spec.T_min = spec.T_max = period.get<double>();
  } else {
    spec.T_min = period.at("min").get<double>();
    spec.T_max = period.at("max").get<double>();
    if (spec.T_min > spec.T_max) throw_at(path / "T", period, "expected T_min <= T_max");
  }
  spec.horizon = timing.at("horizon").get<double>();
  if (spec.horizon < spec.T_max) {
    throw_at(path / "horizon", timing.at("horizon"),
             "expected horizon >= T_max = " + number(spec.T_max) + " (at least one round)");
  }
  // Before anything counts the rounds (a random schedule draws them one by one).
  if (spec.horizon / spec.T_min > static_cast<double>(kMaxRounds)) {
    throw_at(path / "horizon", timing.at("horizon"),
             "expected at most " + std::to_string(kMaxRounds) + " rounds, horizon / T_min = " +
                 // JSON has no infinity: number() would print a ratio beyond a double as null.
                 (std::isinf(spec.horizon / spec.T_min) ? std::string("inf")
                                                        : number(spec.horizon / spec.T_min)) +
                 " (docs/limits.md)");
  }
  return spec;
}

core::IntegratorSpec resolve_integrator(const json& integrator, const JsonPath& path,
                                        const core::TimingSpec& timing) {
  core::IntegratorSpec spec;
  spec.method = read_enum<core::IntegratorMethod>(integrator.at("method"), path / "method");
  spec.dt = integrator.at("dt").get<double>();
  if (spec.dt > timing.T_min) {
    throw_at(path / "dt", integrator.at("dt"),
             "expected dt <= T_min = " + number(timing.T_min) + " (a step fits in every interval)");
  }
  const double per_interval = std::ceil(timing.T_max / spec.dt);
  if (per_interval > static_cast<double>(kMaxStepsPerInterval)) {
    throw_at(path / "dt", integrator.at("dt"),
             "expected at most " + std::to_string(kMaxStepsPerInterval) +
                 " steps per interval, T_max / dt = " + number(per_interval) + " (docs/limits.md)");
  }
  const double per_run = per_interval * std::floor(timing.horizon / timing.T_min);
  if (per_run > static_cast<double>(kMaxStepsPerRun)) {
    throw_at(path / "dt", integrator.at("dt"),
             "expected at most " + std::to_string(kMaxStepsPerRun) +
                 " integrator steps per agent and run, (T_max / dt) x (horizon / T_min) = " +
                 number(per_run) + " (docs/limits.md)");
  }
  return spec;
}

/// The trace file `name` (relative to the scenario file), loaded and checked against the run.
core::TraceCoefficients trace_coefficients(const json& name, const JsonPath& path,
                                           const core::RunSpec& run,
                                           const std::filesystem::path& base_dir,
                                           TraceCache& traces) {
  const std::filesystem::path file = (base_dir / name.get<std::string>()).lexically_normal();
  // regular_file_error never throws: a name too long for the file system (ENAMETOOLONG) is refused
  // naming this field, not as a bare filesystem_error quoting the whole path.
  if (const std::string why = regular_file_error(file, kMaxTraceBytes); !why.empty()) {
    throw_at(path, name,
             "expected an existing trace file (looked for " + error_value_text(file.string()) +
                 ": " + why + ")");
  }
  core::TraceCoefficients spec;
  spec.path = file.string();
  spec.trace = traces.get(file);
  check_trace_duplex(*spec.trace, run.channel.duplex, file.string());
  if (static_cast<std::size_t>(spec.trace->n) != run.agents.size()) {
    throw_at(path, name,
             "expected a trace for the run's " + std::to_string(run.agents.size()) +
                 " agents, the file has n = " + std::to_string(spec.trace->n));
  }
  const std::size_t needed = max_rounds(run.timing);
  if (spec.trace->rounds.size() < needed) {
    throw_at(path, name,
             "expected a trace of at least " + std::to_string(needed) +
                 " rounds (floor(horizon / T_min) = floor(" + number(run.timing.horizon) + " / " +
                 number(run.timing.T_min) + ")), the file has " +
                 std::to_string(spec.trace->rounds.size()));
  }
  return spec;
}

/// n x n 0/1 adjacency with self-loops from [transmitter, receiver] links.
std::string agent_id_expectation(int n) {
  return "expected an agent id in 0.." + std::to_string(n - 1) + " (of " + std::to_string(n) +
         " agents)";
}

core::Matrix edge_graph(const json& edges, const JsonPath& path, int n) {
  core::Matrix a = core::Matrix::Identity(n, n);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    for (std::size_t end = 0; end < 2; ++end) {
      checked_integer(edges[e][end], path[e][end], 0, n - 1, agent_id_expectation(n));
    }
    a(edges[e][1].get<int>(), edges[e][0].get<int>()) = 1.0;  // checked above
  }
  return a;
}

core::TopologySpec resolve_topology(const json& topology, const JsonPath& path, int n) {
  core::TopologySpec spec;
  spec.kind = read_enum<core::TopologyKind>(topology.at("kind"), path / "kind");
  const core::TopologyEntry& entry = core::topology_entry(spec.kind);
  switch (entry.parameter) {
    case core::TopologyParameter::kEdgeProbability: {
      const bool by_degree = topology.contains("mean_degree");
      const char* field = by_degree ? "mean_degree" : "p";
      if (spec.kind == core::TopologyKind::kErdosRenyiSparse &&
          by_degree == topology.contains("p")) {
        throw_at(path / "kind", topology.at("kind"),
                 "expected exactly one of p (the edge probability) and mean_degree (p (n - 1)) "
                 "for an erdos_renyi_sparse topology");
      }
      if (by_degree) {
        const double degree = topology.at("mean_degree").get<double>();
        if (!(degree <= n - 1)) {
          throw_at(path / "mean_degree", topology.at("mean_degree"),
                   "expected a mean in-degree <= n - 1 = " + std::to_string(n - 1));
        }
        spec.edge_probability = degree / (n - 1);
      } else {
        spec.edge_probability = topology.at("p").get<double>();
      }
      // Rounds resample until the graph is strongly connected: refuse a p for which that
      // practically never happens (the round would resample 10^5 times and fail).
      if (core::erdos_renyi_connectivity_bound(n, spec.edge_probability) < kMinConnectivity) {
        const double least = core::erdos_renyi_min_p(n, kMinConnectivity);
        const std::string bound =
            by_degree ? "a mean_degree >= " + number(std::ceil(least * (n - 1) * 100) / 100)
                      : "a p >= " + number(std::ceil(least * 1e4) / 1e4);
        throw_at(path / field, topology.at(field),
                 "expected " + bound + " for " + std::to_string(n) + " agents: with a smaller " +
                     (by_degree ? "one" : "p") +
                     ", fewer than 1 draw in 100 gives every agent someone to hear, and each "
                     "round resamples until its graph is strongly connected");
      }
      break;
    }
    case core::TopologyParameter::kRadius:
      spec.radius = topology.at("radius").get<double>();
      break;
    case core::TopologyParameter::kPeriod:
      if (topology.contains("period")) {  // no schema default: see graphs
        spec.period = static_cast<int>(
            checked_integer(topology.at("period"), path / "period", 2, kMaxRounds,
                            "expected an integer period 2 <= L <= " + std::to_string(kMaxRounds)));
      }
      break;
    case core::TopologyParameter::kNone:
      break;
  }
  if (n > kMaxDenseAgents && !entry.sparse) {
    throw_at(path / "kind", topology.at("kind"),
             "expected " + core::topology_names(true) + " for " + std::to_string(n) + " > " +
                 std::to_string(kMaxDenseAgents) +
                 " agents: this kind costs n^2 a round (docs/limits.md; erdos_renyi_sparse "
                 "draws the same graphs' distribution in O(n + m))");
  }
  if (n > kMaxDenseAgents && spec.kind == core::TopologyKind::kErdosRenyiSparse &&
      spec.edge_probability * n * (n - 1.0) > kMaxRoundLinks) {
    const char* field = topology.contains("mean_degree") ? "mean_degree" : "p";
    throw_at(path / field, topology.at(field),
             "expected at most " + std::to_string(static_cast<long long>(kMaxRoundLinks)) +
                 " links a round for " + std::to_string(n) + " agents (a mean in-degree <= " +
                 std::to_string(static_cast<long long>(kMaxRoundLinks / n)) + "; docs/limits.md)");
  }
  if (entry.parameter != core::TopologyParameter::kPeriod) return spec;
  const auto graphs = topology.find("graphs");
  if (graphs == topology.end()) {
    if (spec.period > n) {
      throw_at(path / "period", topology.at("period"),
               "expected 2 <= period <= n = " + std::to_string(n) +
                   " (each round's receivers are the agents i = k mod period)");
    }
    return spec;
  }
  if (topology.contains("period") && static_cast<std::size_t>(spec.period) != graphs->size()) {
    throw_at(path / "period", topology.at("period"),
             "expected period = " + std::to_string(graphs->size()) + " (the number of graphs)");
  }
  spec.period = static_cast<int>(graphs->size());
  core::Matrix united = core::Matrix::Zero(n, n);
  for (std::size_t g = 0; g < graphs->size(); ++g) {
    spec.sequence.push_back(edge_graph((*graphs)[g], (path / "graphs")[g], n));
    united += spec.sequence.back();
  }
  if (!core::is_strongly_connected(united)) {
    throw_at(path / "graphs", *graphs,
             "expected graphs whose union is strongly connected (Assumption 2 over a window of " +
                 std::to_string(graphs->size()) + " rounds)");
  }
  return spec;
}

/// The model the table names with its parameters; a trace is loaded from its file.
core::CoefficientSpec resolve_coefficients(const json& coefficients, const JsonPath& path,
                                           const core::RunSpec& run,
                                           const std::filesystem::path& base_dir,
                                           TraceCache& traces) {
  core::CoefficientSpec spec =
      named_model<core::CoefficientSpec>(coefficients.at("kind"), path / "kind");
  std::visit(core::Overloaded{
                 [&](core::TraceCoefficients& trace) {
                   const char* file = core::ModelTraits<core::TraceCoefficients>::kFileField;
                   trace = trace_coefficients(coefficients.at(file), path / file, run, base_dir,
                                              traces);
                 },
                 [&](auto& params) { read_params(coefficients, params); },
             },
             spec);
  return spec;
}

/// channel.radio: the power and the range, lo < hi in each component.
core::RadioSpec resolve_radio(const json& radio, const JsonPath& path) {
  core::RadioSpec spec;
  spec.power = radio.at("power").get<double>();
  spec.min_power = radio.at("min_power").get<double>();
  const json& range = radio.at("range");
  const JsonPath at = path / "range";
  if (const auto h = range.find("half_width"); h != range.end()) {
    const double half = h->get<double>();
    const core::Vec2 center(range.at("center")[0].get<double>(),
                            range.at("center")[1].get<double>());
    spec.lo = center - core::Vec2::Constant(half);
    spec.hi = center + core::Vec2::Constant(half);
    if (!(spec.lo.array() < spec.hi.array()).all()) {
      throw_at(at / "half_width", *h,
               "expected a half-width that the center's magnitude does not round away (lo < hi)");
    }
    return spec;
  }
  for (int c = 0; c < core::kDim; ++c) {
    const char* axis = c == 0 ? "x" : "y";
    const json& interval = range.at(axis);
    spec.lo(c) = interval[0].get<double>();
    spec.hi(c) = interval[1].get<double>();
    if (!(spec.lo(c) < spec.hi(c))) {
      throw_at(at / axis, interval,
               std::string("expected a range [lo, hi] with lo < hi (the ") + axis +
                   " powers map lo to 0 and hi to the budget P)");
    }
  }
  return spec;
}

/// channel.duplex: 1 <= G <= n.
core::DuplexSpec resolve_duplex(const json& duplex, const JsonPath& path, int n) {
  core::DuplexSpec spec;
  spec.groups = static_cast<int>(
      checked_integer(duplex.at("groups"), path / "groups", 1, n,
                      "expected a group count 1 <= G <= n = " + std::to_string(n) +
                          " (1: full duplex; each of G sub-rounds has its transmitters)"));
  spec.assignment = read_enum<core::GroupAssignment>(duplex.at("assignment"), path / "assignment");
  spec.self_weight = duplex.at("self_weight").get<double>();
  return spec;
}

/// Gilbert-Elliott keeps a chain per ordered pair: refused for a large swarm.
void check_outages_fit(const core::ImpairmentSpec& spec, const JsonPath& path, int n) {
  if (n > kMaxDenseAgents && spec.outages.enabled()) {
    throw ScenarioError((path / "outages").str(), "",
                        "expected no outages for " + std::to_string(n) + " > " +
                            std::to_string(kMaxDenseAgents) +
                            " agents: Gilbert-Elliott keeps a chain per pair of agents, n^2 "
                            "states (docs/limits.md)");
  }
}

core::ImpairmentSpec resolve_impairments(const json& impairments) {
  core::ImpairmentSpec spec;
  if (const auto o = impairments.find("outages"); o != impairments.end()) {
    spec.outages.p_good_bad = o->at("p_good_bad").get<double>();
    spec.outages.p_bad_good = o->at("p_bad_good").get<double>();
  }
  spec.dropout = impairments.at("dropout").get<double>();
  spec.slot_drift = impairments.at("slot_drift").get<double>();
  if (const auto noise = impairments.find("noise"); noise != impairments.end()) {
    spec.noise = true;
    spec.snr_db = noise->at("snr_db").get<double>();
  }
  return spec;
}

std::vector<int> agent_ids(const json& ids, const JsonPath& path, int n) {
  std::vector<int> out;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    out.push_back(
        static_cast<int>(checked_integer(ids[k], path[k], 0, n - 1, agent_id_expectation(n))));
  }
  return out;
}

double finite_number(const json& value, const JsonPath& path) {
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw_at(path, value, "expected a finite number");
  return x;
}

/// One entry of an event's "restore": an agent of the swarm, a state of its dynamics' dimension.
core::StateRestore resolve_restore(const json& entry, const JsonPath& path,
                                   const core::RunSpec& run) {
  const int n = static_cast<int>(run.agents.size());
  core::StateRestore restore;
  restore.agent = static_cast<int>(
      checked_integer(entry.at("agent"), path / "agent", 0, n - 1, agent_id_expectation(n)));
  const core::DynamicsSpec& dynamics = run.agents[static_cast<std::size_t>(restore.agent)].dynamics;
  const int dim = core::make_tracking_system(dynamics)->state_dim();
  const json& state = entry.at("state");
  if (state.size() != static_cast<std::size_t>(dim)) {
    throw_at(path / "state", state,
             "expected " + std::to_string(dim) + " numbers, the state of agent " +
                 std::to_string(restore.agent) + "'s " + std::string(core::model_name(dynamics)) +
                 " dynamics");
  }
  restore.state.resize(dim);
  for (int s = 0; s < dim; ++s) {
    restore.state(s) = finite_number(state[static_cast<std::size_t>(s)], (path / "state")[s]);
  }
  const json& reference = entry.at("reference");
  for (int c = 0; c < core::kDim; ++c) {
    restore.reference(c) =
        finite_number(reference[static_cast<std::size_t>(c)], (path / "reference")[c]);
  }
  return restore;
}

/// An event's "restore" list: each agent at most once.
std::vector<core::StateRestore> resolve_restores(const json& restores, const JsonPath& path,
                                                 const core::RunSpec& run) {
  std::vector<core::StateRestore> out;
  std::vector<std::size_t> entry_of(run.agents.size(), restores.size());  // none yet
  for (std::size_t k = 0; k < restores.size(); ++k) {
    out.push_back(resolve_restore(restores[k], path[k], run));
    std::size_t& earlier = entry_of[static_cast<std::size_t>(out.back().agent)];
    if (earlier != restores.size()) {
      throw_at(
          path[k] / "agent", restores[k].at("agent"),
          "expected each agent once per event (" + path[earlier].str() + " restores it already)");
    }
    earlier = k;
  }
  return out;
}

/// The round of an event: "round" as written, or the first k with t_k >= "time".
int event_round(const json& event, const JsonPath& path, const core::RunSpec& run) {
  const bool by_round = event.contains("round");
  if (by_round == event.contains("time")) {
    throw_at(path, event, "expected exactly one of \"round\" and \"time\" in a channel event");
  }
  const core::Schedule schedule(run.timing, run.seed);
  const int rounds = schedule.rounds();
  if (by_round) {
    return static_cast<int>(checked_integer(event.at("round"), path / "round", 0, rounds - 1,
                                            "expected a round in 0.." + std::to_string(rounds - 1) +
                                                " (the run's " + std::to_string(rounds) +
                                                " rounds)"));
  }
  const double t = event.at("time").get<double>();
  for (int k = 0; k < rounds; ++k) {
    if (schedule.t(k) >= t) return k;
  }
  throw_at(path / "time", event.at("time"),
           "expected a time <= t_" + std::to_string(rounds - 1) + " = " +
               number(schedule.t(rounds - 1)) + " (the run's last communication instant)");
}

std::vector<core::ChannelEvent> resolve_timeline(const json& timeline, const JsonPath& path,
                                                 const core::RunSpec& run,
                                                 const std::filesystem::path& base_dir,
                                                 TraceCache& traces) {
  if (timeline.size() > static_cast<std::size_t>(kMaxTimelineEvents)) {
    throw ScenarioError(path.str(), "",
                        "has " + std::to_string(timeline.size()) + " events, expected at most " +
                            std::to_string(kMaxTimelineEvents) + " (docs/limits.md)");
  }
  std::vector<core::ChannelEvent> events;
  for (std::size_t e = 0; e < timeline.size(); ++e) {
    events.push_back(resolve_channel_event(timeline[e], path[e], run, base_dir, traces));
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const auto& a, const auto& b) { return a.round < b.round; });
  return events;
}

/// Fills run.channel in order: protocol, radio and duplex first (a trace is checked against the
/// duplex), then topology, coefficients, impairments and the timeline.
void resolve_channel(const json& channel, const JsonPath& path, core::RunSpec& run,
                     const std::filesystem::path& base_dir, TraceCache& traces) {
  const int n = static_cast<int>(run.agents.size());
  core::ChannelSpec& spec = run.channel;
  spec = core::ChannelSpec();
  spec.protocol = read_enum<core::Protocol>(channel.at("protocol"), path / "protocol");
  const bool node_to_node = spec.protocol == core::Protocol::kNodeToNode;
  for (const char* field : {"radio", "duplex"}) {
    if (node_to_node && channel.contains(field)) {
      throw ScenarioError((path / field).str(), "",
                          "expected no " + std::string(field) +
                              " with protocol node_to_node (its link messages are decoded "
                              "digitally; the over-the-air run counts node-to-node "
                              "transmissions beside its own)");
    }
  }
  if (const auto r = channel.find("radio"); r != channel.end()) {
    spec.radio = resolve_radio(*r, path / "radio");
  }
  if (const auto d = channel.find("duplex"); d != channel.end()) {
    spec.duplex = resolve_duplex(*d, path / "duplex", n);
  }
  spec.topology = resolve_topology(channel.at("topology"), path / "topology", n);
  spec.coefficients = resolve_coefficients(channel.at("coefficients"), path / "coefficients", run,
                                           base_dir, traces);
  if (const auto i = channel.find("impairments"); i != channel.end()) {
    spec.impairments = resolve_impairments(*i);
    check_outages_fit(spec.impairments, path / "impairments", n);
  }
  if (const auto t = channel.find("timeline"); t != channel.end()) {
    spec.timeline = resolve_timeline(*t, path / "timeline", run, base_dir, traces);
  }
}

}  // namespace

core::ChannelEvent resolve_channel_event(const nlohmann::json& entry, const JsonPath& where,
                                         const core::RunSpec& run,
                                         const std::filesystem::path& base_dir,
                                         TraceCache& traces) {
  const int n = static_cast<int>(run.agents.size());
  core::ChannelEvent event;
  event.round = event_round(entry, where, run);
  if (const auto t = entry.find("topology"); t != entry.end()) {
    event.topology = resolve_topology(*t, where / "topology", n);
  }
  if (const auto c = entry.find("coefficients"); c != entry.end()) {
    event.coefficients = resolve_coefficients(*c, where / "coefficients", run, base_dir, traces);
  }
  if (const auto i = entry.find("impairments"); i != entry.end()) {
    event.impairments = resolve_impairments(*i);
    check_outages_fit(*event.impairments, where / "impairments", n);
  }
  if (const auto l = entry.find("leave"); l != entry.end()) {
    event.leave = agent_ids(*l, where / "leave", n);
  }
  if (const auto j = entry.find("join"); j != entry.end()) {
    event.join = agent_ids(*j, where / "join", n);
  }
  if (const auto l = entry.find("late"); l != entry.end()) {
    event.late = agent_ids(*l, where / "late", n);
  }
  if (const auto h = entry.find("held"); h != entry.end()) {
    event.held = agent_ids(*h, where / "held", n);
  }
  if (const auto r = entry.find("restore"); r != entry.end()) {
    event.restore = resolve_restores(*r, where / "restore", run);
  }
  return event;
}

std::size_t max_rounds(const core::TimingSpec& timing) {
  return static_cast<std::size_t>(std::floor(timing.horizon / timing.T_min + 1e-9));
}

core::RunSpec resolve_run(const nlohmann::json& run, const RunContext& context,
                          TraceCache& traces) {
  core::RunSpec spec;
  spec.seed = context.seed;
  spec.timing = resolve_timing(run.at("timing"), context.path / "timing");
  spec.integrator =
      resolve_integrator(run.at("integrator"), context.path / "integrator", spec.timing);
  const std::optional<double> fixed_T =
      spec.timing.fixed() ? std::optional<double>(spec.timing.T_min) : std::nullopt;
  spec.agents = resolve_agents(run.at("agents"), context.path / "agents", context.seed, fixed_T);
  resolve_channel(run.at("channel"), context.path / "channel", spec, context.base_dir, traces);
  return spec;
}

}  // namespace otaform::config
