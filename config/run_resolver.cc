#include "config/run_resolver.h"

#include <cmath>
#include <optional>
#include <string>

#include "config/agent_resolver.h"
#include "config/core_json.h"
#include "config/scenario_error.h"

namespace otaform::config {
namespace {

using nlohmann::json;

std::string number(double x) { return json(x).dump(); }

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
  return spec;
}

core::IntegratorSpec resolve_integrator(const json& integrator, const JsonPath& path,
                                        const core::TimingSpec& timing) {
  core::IntegratorSpec spec;
  spec.method = integrator.at("method").get<core::IntegratorMethod>();
  spec.dt = integrator.at("dt").get<double>();
  if (spec.dt > timing.T_min) {
    throw_at(path / "dt", integrator.at("dt"),
             "expected dt <= T_min = " + number(timing.T_min) + " (a step fits in every interval)");
  }
  return spec;
}

core::CoefficientSpec trace_coefficients(const json& name, const JsonPath& path,
                                         const core::RunSpec& run,
                                         const std::filesystem::path& base_dir,
                                         TraceCache& traces) {
  const std::filesystem::path file = (base_dir / name.get<std::string>()).lexically_normal();
  if (!std::filesystem::is_regular_file(file)) {
    throw_at(path, name, "expected an existing trace file (looked for " + file.string() + ")");
  }
  core::CoefficientSpec spec;
  spec.kind = core::CoefficientKind::kTrace;
  spec.trace_path = file.string();
  spec.trace = traces.get(file);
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

core::ChannelSpec resolve_channel(const json& channel, const JsonPath& path,
                                  const core::RunSpec& run, const std::filesystem::path& base_dir,
                                  TraceCache& traces) {
  core::ChannelSpec spec;
  spec.protocol = channel.at("protocol").get<core::Protocol>();
  const json& topology = channel.at("topology");
  spec.topology.kind = topology.at("kind").get<core::TopologyKind>();
  if (spec.topology.kind == core::TopologyKind::kErdosRenyi) {
    spec.topology.edge_probability = topology.at("p").get<double>();
  }
  const json& coefficients = channel.at("coefficients");
  if (coefficients.at("kind").get<core::CoefficientKind>() == core::CoefficientKind::kTrace) {
    spec.coefficients = trace_coefficients(coefficients.at("file"), path / "coefficients" / "file",
                                           run, base_dir, traces);
  } else {
    spec.coefficients.kind = core::CoefficientKind::kUniform;
    spec.coefficients.xi_min = coefficients.at("xi_min").get<double>();
  }
  return spec;
}

}  // namespace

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
  spec.channel =
      resolve_channel(run.at("channel"), context.path / "channel", spec, context.base_dir, traces);
  return spec;
}

}  // namespace otaform::config
