#include "output/run_topics.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace otaform::output {
namespace {

using nlohmann::json;

json number() { return {{"type", "number"}}; }
json integer() { return {{"type", "integer"}}; }
json string() { return {{"type", "string"}}; }

json object(json properties) { return {{"type", "object"}, {"properties", std::move(properties)}}; }

/// Foxglove's well-known schemas (docs.foxglove.dev, "Message schemas"), as JSON Schema.
json time_schema() { return object({{"sec", integer()}, {"nsec", integer()}}); }
json pose_schema() {
  return object({{"position", object({{"x", number()}, {"y", number()}, {"z", number()}})},
                 {"orientation",
                  object({{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}})}});
}
json pose_in_frame_schema() {
  return object({{"timestamp", time_schema()}, {"frame_id", string()}, {"pose", pose_schema()}});
}
json poses_in_frame_schema() {
  return object({{"timestamp", time_schema()},
                 {"frame_id", string()},
                 {"poses", {{"type", "array"}, {"items", pose_schema()}}}});
}
json round_schema() {
  return object({{"k", integer()},
                 {"t", number()},
                 {"mse", number()},
                 {"disagreement", number()},
                 {"active_links", integer()},
                 {"ota_transmissions", integer()},
                 {"node_to_node_transmissions", integer()},
                 {"ota_cumulative", integer()},
                 {"node_to_node_cumulative", integer()},
                 {"hull_excess", number()},
                 {"channel_events", integer()},
                 {"transmitters", integer()},
                 {"late", integer()},
                 {"held", integer()},
                 {"clipped", integer()},
                 {"unnormalized", integer()}});
}
json weights_schema() {
  return object({{"k", integer()},
                 {"t", number()},
                 {"h", {{"type", "array"}, {"items", {{"type", "array"}, {"items", number()}}}}}});
}
/// An entry of summary.json's `injections` at the instant it took effect.
json event_schema() {
  return object({{"k", integer()},
                 {"t", number()},
                 {"injection", object({{"issuer", string()},
                                       {"seq", integer()},
                                       {"event", {{"type", "object"}}},
                                       {"agent", integer()},
                                       {"cause", string()},
                                       {"applied_round", integer()},
                                       {"applied_t", number()}})}});
}

json timestamp(std::uint64_t ns) { return {{"sec", ns / 1000000000u}, {"nsec", ns % 1000000000u}}; }

/// A pose in the plane at (x, y) turned by `heading` about z.
json pose(const core::Vec2& p, double heading) {
  return {
      {"position", {{"x", p.x()}, {"y", p.y()}, {"z", 0.0}}},
      {"orientation",
       {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(heading / 2.0)}, {"w", std::cos(heading / 2.0)}}}};
}

json pose_in_frame(std::uint64_t ns, const json& p) {
  return {{"timestamp", timestamp(ns)}, {"frame_id", "world"}, {"pose", p}};
}

json round_message(const InstantRecord& in, const RoundFigures& figures) {
  json round = {{"k", in.k},
                {"t", in.t},
                {"mse", figures.mse},
                {"disagreement", figures.disagreement},
                {"active_links", in.active_links},
                {"ota_transmissions", figures.round.ota},
                {"node_to_node_transmissions", figures.round.node_to_node},
                {"ota_cumulative", figures.total.ota},
                {"node_to_node_cumulative", figures.total.node_to_node},
                {"channel_events", in.channel_events}};
  if (in.weights.size() != 0) {  // the final instant has no round: rounds.csv leaves these empty
    round["hull_excess"] = in.hull_excess;
    round["transmitters"] = in.transmitters;
    round["late"] = in.late;
    round["held"] = in.held;
    round["clipped"] = in.clipped;
    round["unnormalized"] = in.unnormalized;
  }
  return round;
}

// Rows whole, zeros too: n^2 numbers (output_estimate.cc sizes recordings so).
json weights_message(const InstantRecord& in) {
  json h = json::array();
  std::vector<double> dense(static_cast<std::size_t>(in.weights.cols()));
  for (Eigen::Index i = 0; i < in.weights.rows(); ++i) {
    std::fill(dense.begin(), dense.end(), 0.0);
    for (core::SparseMatrix::InnerIterator it(in.weights, i); it; ++it) {
      dense[static_cast<std::size_t>(it.col())] = it.value();
    }
    h.push_back(dense);
  }
  return {{"k", in.k}, {"t", in.t}, {"h", std::move(h)}};
}

}  // namespace

std::uint64_t log_time_ns(double t) { return static_cast<std::uint64_t>(std::llround(t * 1e9)); }

RunTopics::RunTopics(std::size_t n_agents) {
  schemas_ = {{"foxglove.PoseInFrame", pose_in_frame_schema().dump()},
              {"foxglove.PosesInFrame", poses_in_frame_schema().dump()},
              {"otaform.Round", round_schema().dump()},
              {"otaform.Weights", weights_schema().dump()},
              {"otaform.Event", event_schema().dump()}};
  const auto add = [this](std::string topic, std::size_t schema, bool recorded = true) {
    channels_.push_back({std::move(topic), schema, recorded});
    return channels_.size() - 1;
  };
  for (std::size_t i = 0; i < n_agents; ++i) {
    const std::string prefix = "/agent_" + std::to_string(i);
    AgentChannels c{};
    c.pose = add(prefix + "/pose", 0);
    c.reference = add(prefix + "/reference", 0);
    c.shifted = add(prefix + "/shifted", 0);
    agents_.push_back(c);
  }
  formation_ = add("/formation", 1);
  round_ = add("/round", 2);
  weights_ = add("/channel/weights", 3);
  events_ = add("/events", 4, false);
}

std::vector<TopicMessage> RunTopics::encode(const InstantRecord& in,
                                            const std::vector<core::Vec2>& shifted,
                                            const RoundFigures& figures) const {
  const std::uint64_t ns = log_time_ns(in.t);
  std::vector<TopicMessage> out;
  out.reserve(3 * agents_.size() + 3 + in.injections.size());
  const auto message = [&](std::size_t channel, const json& data) {
    out.push_back({channel, ns, data.dump()});
  };
  json poses = json::array();
  for (std::size_t i = 0; i < in.agents.size() && i < agents_.size(); ++i) {
    const AgentSample& a = in.agents[i];
    const json p = pose(a.position, a.heading);
    poses.push_back(p);
    message(agents_[i].pose, pose_in_frame(ns, p));
    message(agents_[i].reference, pose_in_frame(ns, pose(a.reference, 0.0)));
    message(agents_[i].shifted, pose_in_frame(ns, pose(shifted[i], 0.0)));
  }
  message(formation_,
          {{"timestamp", timestamp(ns)}, {"frame_id", "world"}, {"poses", std::move(poses)}});
  message(round_, round_message(in, figures));
  if (in.weights.size() != 0) message(weights_, weights_message(in));
  for (const nlohmann::json& injection : in.injections) {
    message(events_, {{"k", in.k}, {"t", in.t}, {"injection", injection}});
  }
  return out;
}

}  // namespace otaform::output
