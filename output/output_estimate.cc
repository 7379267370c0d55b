#include "output/output_estimate.h"

#include <fmt/format.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <system_error>

#include "core/channel_model.h"
#include "core/dynamics_factory.h"
#include "core/schedule.h"
#include "core/topology.h"
#include "core/wmac.h"
#include "output/mcap_writer.h"
#include "output/run_recorder.h"
#include "output/run_topics.h"

namespace otaform::output {
namespace {

/// Agents in the sample instant that is formatted and scaled.
constexpr std::size_t kSampleAgents = 16;

/// Round 0's coefficients of `run` over its first `m` agents (its trace, coefficient model and
/// topology), links counted.
double drawn_links(const core::RunSpec& run, std::size_t m) {
  std::vector<core::Vec2> positions;
  for (std::size_t i = 0; i < m; ++i) positions.push_back(run.agents[i].position);
  const core::SettingChannel channel(run.channel, static_cast<int>(m), run.seed);
  core::ChannelRealisation round0;
  channel.realise(0, positions, round0);
  return static_cast<double>(core::delivered_links(round0, round0.transmitted));
}

int digits(std::size_t v) { return v < 10 ? 1 : 1 + digits(v / 10); }

/// A double of 17 significant digits near `v`: the width the CSVs give a measured value.
double full(double v) { return v + 0.12345678901234567 * (std::abs(v) > 1.0 ? 1.0 : 1e-3); }

}  // namespace

double expected_links(const core::RunSpec& run) {
  const std::size_t n = run.agents.size();
  const double pairs = static_cast<double>(n) * static_cast<double>(n > 0 ? n - 1 : 0);
  const core::TopologySpec& topology = run.channel.topology;
  const bool traced = std::holds_alternative<core::TraceCoefficients>(run.channel.coefficients);
  if (n <= kDrawnAgents || traced) {
    try {
      return drawn_links(run, n);
    } catch (const std::exception&) {
      // No strongly connected draw, a trace shorter than asked: the kind's expectation below.
    }
  }
  const core::TopologyEntry& entry = core::topology_entry(topology.kind);
  if (entry.expected_links != nullptr)
    return entry.expected_links(topology, static_cast<double>(n));
  // Positions decide (geometric): the density of the first kDrawnAgents agents' graph, over
  // every pair.
  const std::size_t m = std::min(n, kDrawnAgents);
  const double sampled = drawn_links(run, m);
  return sampled * pairs / (static_cast<double>(m) * static_cast<double>(m - 1));
}

namespace {

std::uintmax_t run_bytes(const core::RunSpec& run, const core::Schedule& schedule, bool mcap) {
  const std::size_t n = run.agents.size();
  if (n == 0) return 0;
  const auto rounds = static_cast<double>(schedule.rounds());
  const double links = expected_links(run);
  const double nonzeros = static_cast<double>(n) + links;  // the self-weights beside the links

  // The sample: m agents, each row of H with the run's mean in-degree (at most m - 1).
  const std::size_t m = std::min(n, kSampleAgents);
  const auto in_degree = static_cast<std::size_t>(
      std::clamp(std::round(links / static_cast<double>(n)), 0.0, static_cast<double>(m - 1)));
  InstantRecord in;
  // The instant whose "k,t" is of median width among a sample of the run's (T = 0.5 s gives
  // "24.5", T = 0.1 s "24.500000000000004").
  std::vector<std::pair<std::size_t, int>> widths;
  for (int s = 0, K = schedule.rounds(); s <= 64; ++s) {
    const int k = static_cast<int>(static_cast<long long>(K) * s / 64);
    widths.emplace_back(fmt::format("{},{:.17g}", k, schedule.t(k)).size(), k);
  }
  std::nth_element(widths.begin(), widths.begin() + 32, widths.end());
  in.k = widths[32].second;
  in.t = schedule.t(in.k);
  core::Matrix sample_weights =
      core::Matrix::Zero(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  std::vector<core::Vec2> shifted;
  for (std::size_t i = 0; i < m; ++i) {
    AgentSample a;
    a.position = run.agents[i].position.unaryExpr(&full);
    // 0 in the CSVs for the models without one (single integrators).
    const auto system = core::make_tracking_system(run.agents[i].dynamics);
    const bool turns = system->heading(system->initial_state(a.position, 1.0)).has_value();
    a.heading = turns ? full(1.0) : 0.0;
    a.reference = a.position.unaryExpr(&full);
    a.displacement = run.agents[i].displacement;
    in.agents.push_back(a);
    shifted.push_back(a.shifted().unaryExpr(&full));
    for (std::size_t d = 0; d <= in_degree; ++d) {
      sample_weights(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>((i + d) % m)) =
          full(0.1);
    }
  }
  in.weights = core::sparse_of(sample_weights);
  const double sample_nonzeros = static_cast<double>(m * (in_degree + 1));
  in.active_links = static_cast<int>(links);
  in.hull_excess = full(1e-16);
  in.transmitters = static_cast<int>(n);
  in.latency_ms = full(1.0);
  RoundFigures figures{full(10.0), full(3.0), {3, static_cast<long long>(links)}, {}};
  figures.total.ota = static_cast<long long>(3 * rounds);
  figures.total.node_to_node = static_cast<long long>(links * rounds);
  const InstantText text = format_instant(in, shifted, figures);

  // Indices of n agents are wider than the sample's.
  const double wider = digits(n - 1) - digits(m - 1);
  const double per_agent = static_cast<double>(text.agents.size()) / m + wider;
  const double per_nonzero = static_cast<double>(text.weights.size()) / sample_nonzeros + 2 * wider;
  const double per_instant = static_cast<double>(text.rounds.size()) + per_agent * n;
  // rounds.csv and agents.csv at every instant, weights.csv and theory.csv (as rounds.csv) at
  // every round.
  double bytes = per_instant * (rounds + 1) +
                 (per_nonzero * nonzeros + static_cast<double>(text.rounds.size())) * rounds;

  if (mcap) {
    const RunTopics topics(m);
    // Each recorded message with its record; /channel/weights apart, sized twice: as sampled and
    // with every entry zero, which tells an entry's bytes from a nonzero's (the message carries
    // H_k's rows whole today: n^2 entries; a sparse encoding would make the first term vanish).
    const auto sizes = [&](const InstantRecord& instant) {
      // Per agent, the weights, fixed (the chunk's own records among them).
      std::array<double, 3> part{0.0, 0.0, static_cast<double>(McapWriter::kChunkOverhead)};
      for (const TopicMessage& msg : topics.encode(instant, shifted, figures)) {
        const TopicChannel& channel = topics.channels().at(msg.channel);
        if (!channel.recorded) continue;
        // One message per channel and instant, and an instant is a chunk (RunRecorder flushes).
        const double size = static_cast<double>(msg.data.size() + McapWriter::kMessageOverhead +
                                                McapWriter::kChannelInChunkOverhead);
        const bool agent_topic =
            channel.topic.rfind("/agent_", 0) == 0 || channel.topic == "/formation";
        part[channel.topic == "/channel/weights" ? 1 : agent_topic ? 0 : 2] += size;
      }
      return part;
    };
    const auto sampled = sizes(in);
    InstantRecord zeros = in;
    zeros.weights.setZero();
    const double empty = sizes(zeros)[1];
    const double per_entry = empty / static_cast<double>(m * m);
    const double nonzero_bytes = (sampled[1] - empty) / sample_nonzeros;
    const double scale = static_cast<double>(n) / static_cast<double>(m);
    const double weights =
        per_entry * static_cast<double>(n) * static_cast<double>(n) + nonzero_bytes * nonzeros;
    bytes += (sampled[2] + sampled[0] * scale) * (rounds + 1) + weights * rounds;
  }
  return static_cast<std::uintmax_t>(bytes);
}

}  // namespace

std::uintmax_t estimate_run_bytes(const core::RunSpec& run, bool mcap) {
  return run_bytes(run, core::Schedule(run.timing, run.seed), mcap);
}

OutputEstimate estimate_output(const core::Scenario& scenario, bool mcap) {
  OutputEstimate e;
  for (const core::RunSpec& run : scenario.runs) {
    const core::Schedule schedule(run.timing, run.seed);  // drawn once per run
    e.bytes += run_bytes(run, schedule, mcap);
    e.instants += static_cast<std::uint64_t>(schedule.rounds()) + 1;
    e.scenario_seconds += schedule.end();
  }
  return e;
}

std::optional<std::uintmax_t> available_space(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::path at = std::filesystem::absolute(dir, ec);
  if (ec) return std::nullopt;
  while (!std::filesystem::exists(at, ec) && at.has_parent_path() && at.parent_path() != at) {
    at = at.parent_path();
  }
  struct statvfs fs {};
  if (::statvfs(at.c_str(), &fs) != 0) return std::nullopt;
  return static_cast<std::uintmax_t>(fs.f_bavail) * fs.f_frsize;
}

std::string human_bytes(double bytes) {
  static const char* const kUnits[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  std::size_t u = 0;
  while (bytes >= 1000.0 && u + 1 < std::size(kUnits)) {
    bytes /= 1000.0;
    ++u;
  }
  return u == 0 ? fmt::format("{:.0f} B", bytes) : fmt::format("{:.3g} {}", bytes, kUnits[u]);
}

std::string describe(const OutputEstimate& e, std::size_t runs) {
  return fmt::format("writes about {} ({} run{}, {} instants; {} a second of scenario time)",
                     human_bytes(static_cast<double>(e.bytes)), runs, runs == 1 ? "" : "s",
                     e.instants, human_bytes(e.bytes_per_second()));
}

std::string space_error(const OutputEstimate& e, std::uintmax_t available,
                        const std::filesystem::path& dir) {
  if (e.bytes <= available) return {};
  return fmt::format(
      "the scenario writes about {} to {} and its file system has {} free; expected room for "
      "it: free space, another --out, a shorter horizon or fewer agents (or --no-space-check "
      "to run anyway)",
      human_bytes(static_cast<double>(e.bytes)), dir.string(),
      human_bytes(static_cast<double>(available)));
}

}  // namespace otaform::output
