#include "output/run_recorder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "core/outcome.h"
#include "core/stochastic.h"

namespace otaform::output {
namespace {

/// Linear-interpolated percentile q in [0, 100].
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

nlohmann::json timing_json(const core::TimingSpec& t) {
  if (t.fixed()) return t.T_min;
  return {{"min", t.T_min}, {"max", t.T_max}};
}

}  // namespace

nlohmann::json percentiles_json(const std::vector<double>& samples) {
  if (samples.empty()) return {{"samples", 0}};
  return {{"p50", percentile(samples, 50)},
          {"p90", percentile(samples, 90)},
          {"p99", percentile(samples, 99)},
          {"max", percentile(samples, 100)},
          {"samples", samples.size()}};
}

std::string protocol_name(core::Protocol protocol) {
  return protocol == core::Protocol::kNodeToNode ? "node_to_node" : "ota";
}

RunRecorder::RunRecorder(const std::filesystem::path& out_dir, const core::RunSpec& run, bool mcap,
                         TopicSink* live)
    : run_(run), dir_(out_dir / run.slug), topics_(run.agents.size()), live_(live) {
  std::filesystem::create_directories(dir_);
  rounds_ = std::make_unique<OutputFile>(dir_ / "rounds.csv");
  agents_ = std::make_unique<OutputFile>(dir_ / "agents.csv");
  weights_ = std::make_unique<OutputFile>(dir_ / "weights.csv");
  rounds_->write(
      "k,t,mse,disagreement,tau1,active_links,ota_transmissions,node_to_node_transmissions,"
      "ota_cumulative,node_to_node_cumulative,hull_excess,channel_events,transmitters,late,held,"
      "latency_ms\n");
  agents_->write("k,t,agent,x,y,heading,ref_x,ref_y,shifted_x,shifted_y\n");
  weights_->write("k,i,j,h\n");
  if (mcap) mcap_ = std::make_unique<RunMcap>(out_dir / (run.slug + ".mcap"), topics_);
  flush();
  if (live_) live_->begin_run(run.slug, topics_);
}

RunRecorder::~RunRecorder() = default;

void RunRecorder::flush() {
  rounds_->flush();
  agents_->flush();
  weights_->flush();
  if (mcap_) mcap_->flush();
}

void RunRecorder::close() {
  rounds_->close();
  agents_->close();
  weights_->close();
  if (mcap_) mcap_->close();
}

void RunRecorder::record(const InstantRecord& in) {
  std::vector<core::Vec2> shifted;
  shifted.reserve(in.agents.size());
  for (const AgentSample& a : in.agents) shifted.push_back(a.shifted());
  const double mse = core::formation_mse(shifted);
  const double disagreement = core::disagreement(shifted);
  const bool is_round = in.weights.size() != 0;
  const core::TransmissionCount round =
      is_round ? core::round_transmissions(in.active_links) : core::TransmissionCount{};
  total_ += round;
  if (is_round) {
    ++rounds_done_;
    links_total_ += in.active_links;
    hull_excess_max_ = std::max(hull_excess_max_, in.hull_excess);
    channel_events_ += in.channel_events;
    late_ += in.late;
    held_ += in.held;
    if (slots_missed_.size() < in.agents.size()) {
      slots_missed_.resize(in.agents.size(), 0);
      references_held_.resize(in.agents.size(), 0);
    }
    for (std::size_t i = 0; i < in.agents.size(); ++i) {
      slots_missed_[i] += in.agents[i].late ? 1 : 0;
      references_held_[i] += in.agents[i].held ? 1 : 0;
    }
  }
  times_.push_back(in.t);
  mse_.push_back(mse);
  if (in.latency_ms >= 0.0) latencies_ms_.push_back(in.latency_ms);

  const std::string tau = is_round ? fmt::format("{:.17g}", core::tau1(in.weights)) : "nan";
  const std::string hull = is_round ? fmt::format("{:.17g}", in.hull_excess) : "nan";
  const std::string latency = in.latency_ms >= 0.0 ? fmt::format("{:.6f}", in.latency_ms) : "";
  const auto count = [is_round](int c) { return is_round ? std::to_string(c) : std::string(); };
  rounds_->write(fmt::format("{},{:.17g},{:.17g},{:.17g},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                             in.k, in.t, mse, disagreement, tau, in.active_links, round.ota,
                             round.node_to_node, total_.ota, total_.node_to_node, hull,
                             in.channel_events, count(in.transmitters), count(in.late),
                             count(in.held), latency));
  fmt::memory_buffer rows;
  for (std::size_t i = 0; i < in.agents.size(); ++i) {
    const AgentSample& a = in.agents[i];
    fmt::format_to(std::back_inserter(rows),
                   "{},{:.17g},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", in.k,
                   in.t, i, a.position.x(), a.position.y(), a.heading, a.reference.x(),
                   a.reference.y(), shifted[i].x(), shifted[i].y());
  }
  agents_->write({rows.data(), rows.size()});
  // h_ij,k of receiver i from transmitter j, nonzero entries only.
  rows.clear();
  for (Eigen::Index i = 0; i < in.weights.rows(); ++i) {
    for (Eigen::Index j = 0; j < in.weights.cols(); ++j) {
      if (in.weights(i, j) != 0.0) {
        fmt::format_to(std::back_inserter(rows), "{},{},{},{:.17g}\n", in.k, i, j,
                       in.weights(i, j));
      }
    }
  }
  weights_->write({rows.data(), rows.size()});
  std::vector<TopicMessage> messages;
  if (mcap_ || live_) messages = topics_.encode(in, shifted, {mse, disagreement, round, total_});
  if (mcap_) mcap_->record(messages);
  flush();
  last_k_ = in.k;  // on disk
  if (live_) live_->publish(std::move(messages));
}

nlohmann::json RunRecorder::summary(const nlohmann::json& extra) const {
  const core::Outcome outcome = core::classify_outcome(times_, mse_);
  nlohmann::json j = {
      {"label", run_.label},
      {"slug", run_.slug},
      {"seed", run_.seed},
      {"n_agents", run_.agents.size()},
      {"rounds", rounds_done_},
      {"T", timing_json(run_.timing)},
      {"horizon", times_.empty() ? 0.0 : times_.back()},
      {"protocol", protocol_name(run_.channel.protocol)},
      {"mse_initial", mse_.empty() ? 0.0 : mse_.front()},
      {"mse_final", mse_.empty() ? 0.0 : mse_.back()},
      {"decay_rate", core::decay_rate(times_, mse_)},
      {"outcome", std::string(core::outcome_name(outcome))},
      {"active_links", links_total_},
      {"transmissions", {{"ota", total_.ota}, {"node_to_node", total_.node_to_node}}},
      {"hull_excess_max", hull_excess_max_},
      {"channel_events", channel_events_},
      {"late_broadcasts", late_},
      {"held_references", held_},
      {"deadline_miss_rate",
       rounds_done_ == 0 || run_.agents.empty()
           ? 0.0
           : static_cast<double>(late_) /
                 (static_cast<double>(rounds_done_) * static_cast<double>(run_.agents.size()))},
  };
  if (late_ > 0 || held_ > 0) {
    nlohmann::json per_agent = nlohmann::json::array();
    for (std::size_t i = 0; i < slots_missed_.size(); ++i) {
      per_agent.push_back({{"agent", i},
                           {"slots_missed", slots_missed_[i]},
                           {"references_held", references_held_[i]}});
    }
    j["agents"] = per_agent;
  }
  if (!latencies_ms_.empty()) j["round_latency_ms"] = percentiles_json(latencies_ms_);
  j.update(extra);
  return j;
}

}  // namespace otaform::output
