#include "output/run_mcap.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

namespace otaform::output {
namespace {

using nlohmann::json;

json number() { return {{"type", "number"}}; }
json integer() { return {{"type", "integer"}}; }

json object(json properties) { return {{"type", "object"}, {"properties", std::move(properties)}}; }

/// Foxglove's well-known schemas (docs.foxglove.dev, "Message schemas"), as JSON Schema.
json time_schema() { return object({{"sec", integer()}, {"nsec", integer()}}); }
json pose_schema() {
  return object({{"position", object({{"x", number()}, {"y", number()}, {"z", number()}})},
                 {"orientation",
                  object({{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}})}});
}
json pose_in_frame_schema() {
  return object(
      {{"timestamp", time_schema()}, {"frame_id", {{"type", "string"}}}, {"pose", pose_schema()}});
}
json poses_in_frame_schema() {
  return object({{"timestamp", time_schema()},
                 {"frame_id", {{"type", "string"}}},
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
                 {"held", integer()}});
}
json weights_schema() {
  return object({{"k", integer()},
                 {"t", number()},
                 {"h", {{"type", "array"}, {"items", {{"type", "array"}, {"items", number()}}}}}});
}

/// t in seconds -> ns on the run's clock.
std::uint64_t nanoseconds(double t) { return static_cast<std::uint64_t>(std::llround(t * 1e9)); }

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

}  // namespace

RunMcap::RunMcap(const std::filesystem::path& path, const core::RunSpec& run)
    : writer_(path, std::string("otaform ") + OTAFORM_VERSION) {
  const auto pose_schema_id =
      writer_.add_schema("foxglove.PoseInFrame", "jsonschema", pose_in_frame_schema().dump());
  const auto poses_schema_id =
      writer_.add_schema("foxglove.PosesInFrame", "jsonschema", poses_in_frame_schema().dump());
  const auto round_schema_id =
      writer_.add_schema("otaform.Round", "jsonschema", round_schema().dump());
  const auto weights_schema_id =
      writer_.add_schema("otaform.Weights", "jsonschema", weights_schema().dump());
  for (std::size_t i = 0; i < run.agents.size(); ++i) {
    const std::string prefix = "/agent_" + std::to_string(i);
    AgentChannels c{};
    c.pose = writer_.add_channel(pose_schema_id, prefix + "/pose", "json");
    c.reference = writer_.add_channel(pose_schema_id, prefix + "/reference", "json");
    c.shifted = writer_.add_channel(pose_schema_id, prefix + "/shifted", "json");
    agents_.push_back(c);
  }
  formation_ = writer_.add_channel(poses_schema_id, "/formation", "json");
  round_ = writer_.add_channel(round_schema_id, "/round", "json");
  weights_ = writer_.add_channel(weights_schema_id, "/channel/weights", "json");
  writer_.flush();
}

void RunMcap::record(const InstantRecord& in, const std::vector<core::Vec2>& shifted,
                     const RoundFigures& figures) {
  const std::uint64_t ns = nanoseconds(in.t);
  json poses = json::array();
  for (std::size_t i = 0; i < in.agents.size() && i < agents_.size(); ++i) {
    const AgentSample& a = in.agents[i];
    const json p = pose(a.position, a.heading);
    poses.push_back(p);
    writer_.write_message(agents_[i].pose, ns, pose_in_frame(ns, p).dump());
    writer_.write_message(agents_[i].reference, ns,
                          pose_in_frame(ns, pose(a.reference, 0.0)).dump());
    writer_.write_message(agents_[i].shifted, ns, pose_in_frame(ns, pose(shifted[i], 0.0)).dump());
  }
  writer_.write_message(
      formation_, ns,
      json{{"timestamp", timestamp(ns)}, {"frame_id", "world"}, {"poses", std::move(poses)}}
          .dump());
  const bool is_round = in.weights.size() != 0;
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
  if (is_round) {  // the final instant has no round: rounds.csv leaves these empty
    round["hull_excess"] = in.hull_excess;
    round["transmitters"] = in.transmitters;
    round["late"] = in.late;
    round["held"] = in.held;
  }
  writer_.write_message(round_, ns, round.dump());
  if (is_round) {
    json h = json::array();
    for (Eigen::Index i = 0; i < in.weights.rows(); ++i) {
      json row = json::array();
      for (Eigen::Index j = 0; j < in.weights.cols(); ++j) row.push_back(in.weights(i, j));
      h.push_back(std::move(row));
    }
    writer_.write_message(weights_, ns, json{{"k", in.k}, {"t", in.t}, {"h", std::move(h)}}.dump());
  }
}

}  // namespace otaform::output
