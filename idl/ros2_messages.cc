#include "idl/ros2_messages.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace otaform::idl::ros2 {

Time stamp_of(double t) {
  constexpr std::int64_t kPerSecond = 1'000'000'000;
  const double clamped = std::isfinite(t) ? std::clamp(t, 0.0, kMaxStampSeconds) : 0.0;
  const std::int64_t ns = std::llround(clamped * 1e9);
  return {static_cast<std::int32_t>(ns / kPerSecond), static_cast<std::uint32_t>(ns % kPerSecond)};
}

std::string describe(Time stamp) { return fmt::format("{}.{:09d} s", stamp.sec, stamp.nanosec); }

std::string body_frame(int agent) { return "agent_" + std::to_string(agent); }

Pose planar_pose(const core::Vec2& p, double heading) {
  Pose pose;
  pose.position = {p.x(), p.y(), 0.0};
  pose.orientation = {0.0, 0.0, std::sin(heading / 2.0), std::cos(heading / 2.0)};
  return pose;
}

double yaw_of(const Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

std::string parse_namespace(std::string_view text, std::string_view source) {
  const auto refuse = [&](const std::string& why) {
    return std::invalid_argument(
        fmt::format("{} = '{}', expected a ROS 2 namespace: names of letters, digits and '_' "
                    "separated by '/', e.g. swarm or lab/swarm ({})",
                    source, text, why));
  };
  std::string_view rest = text;
  if (!rest.empty() && rest.front() == '/') rest.remove_prefix(1);
  if (rest.empty()) throw refuse("it is empty");
  std::size_t start = 0;
  while (start <= rest.size()) {
    const std::size_t end = std::min(rest.find('/', start), rest.size());
    const std::string_view name = rest.substr(start, end - start);
    if (name.empty()) throw refuse("an empty name");
    if (std::isdigit(static_cast<unsigned char>(name.front())) != 0) {
      throw refuse("'" + std::string(name) + "' starts with a digit");
    }
    for (const char c : name) {
      if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_') {
        throw refuse(fmt::format("'{}' is not a letter, digit or '_'", c));
      }
    }
    if (name.find("__") != std::string_view::npos) {
      throw refuse("'" + std::string(name) + "' has '__', which ROS 2 reserves");
    }
    start = end + 1;
  }
  return std::string(rest);
}

std::string topic_name(const std::string& ns, const std::string& name) {
  return "rt/" + ns + "/" + name;
}

std::string agent_name(int agent, std::string_view what) {
  return "agent_" + std::to_string(agent) + "/" + std::string(what);
}

}  // namespace otaform::idl::ros2
