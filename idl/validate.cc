#include "idl/validate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

namespace otaform::idl {
namespace {

std::string describe(RoundId id) {
  return "(run " + std::to_string(id.run) + ", round " + std::to_string(id.round) + ")";
}

Rejection stale(const char* type, RoundId got, const ReceiveContext& ctx) {
  if (!(got < ctx.oldest)) return std::nullopt;
  return std::string(type) + describe(got) + " is stale, expected " + describe(ctx.oldest) +
         " or later";
}

Rejection not_finite(const std::string& field, double value) {
  if (std::isfinite(value)) return std::nullopt;
  std::ostringstream out;
  out << field << " = " << value << ", expected a finite number";
  return out.str();
}

template <class Vec>
Rejection not_finite(const std::string& field, const Vec& v) {
  for (Eigen::Index s = 0; s < v.size(); ++s) {
    if (auto why = not_finite(field + "[" + std::to_string(s) + "]", v(s))) return why;
  }
  return std::nullopt;
}

Rejection bad_id(const std::string& field, int id, const ReceiveContext& ctx) {
  if (id >= 0 && id < ctx.swarm_size) return std::nullopt;
  return field + " = " + std::to_string(id) + ", expected < n = " + std::to_string(ctx.swarm_size);
}

Rejection wrong_receiver(const char* type, int receiver, const ReceiveContext& ctx) {
  if (ctx.receiver < 0 || receiver == ctx.receiver) return std::nullopt;
  return std::string(type) + ".receiver = " + std::to_string(receiver) + ", expected " +
         std::to_string(ctx.receiver) + " (this process)";
}

Rejection bad_interval(const char* type, double t, double t_next) {
  if (auto why = not_finite(std::string(type) + ".t", t)) return why;
  if (auto why = not_finite(std::string(type) + ".t_next", t_next)) return why;
  if (t <= t_next) return std::nullopt;
  std::ostringstream out;
  out << type << ".t_next = " << t_next << ", expected >= t = " << t;
  return out.str();
}

Rejection out_of_range(const std::string& field, long long value, long long lo, long long hi) {
  if (value >= lo && value <= hi) return std::nullopt;
  return field + " = " + std::to_string(value) + ", expected " + std::to_string(lo) +
         " <= " + field.substr(field.find('.') + 1) + " <= " + std::to_string(hi);
}

/// A number of seconds a Tick carries: 0 (`zero_means`) or in (0, kMaxSlotDeadline].
Rejection bad_seconds(const std::string& field, double value, const char* zero_means) {
  if (std::isfinite(value) && value >= 0.0 && value <= kMaxSlotDeadline) return std::nullopt;
  std::ostringstream out;
  out << field << " = " << value << ", expected 0 (" << zero_means << ") or seconds in (0, "
      << kMaxSlotDeadline << "]";
  return out.str();
}

/// A list of agent ids: each in 0..n-1, each once.
Rejection bad_ids(const std::string& field, const std::vector<int>& ids,
                  const ReceiveContext& ctx) {
  std::vector<char> seen(static_cast<std::size_t>(std::max(ctx.swarm_size, 0)), 0);
  for (std::size_t s = 0; s < ids.size(); ++s) {
    const std::string at = field + "[" + std::to_string(s) + "]";
    if (auto why = bad_id(at, ids[s], ctx)) return why;
    if (seen[static_cast<std::size_t>(ids[s])]++) {
      return at + " = " + std::to_string(ids[s]) + ", expected each agent once";
    }
  }
  return std::nullopt;
}

/// A round's H_k as its nonzero entries (idl/sparse_weights.h): none at all (side 0), or side n
/// with one value per index, the indices increasing below n * n and each value a weight of a
/// row-stochastic matrix, 0 < h <= 1 (zeros are not sent).
Rejection bad_weights(const std::string& type, const SparseWeights& h, const ReceiveContext& ctx) {
  const auto n = static_cast<std::uint64_t>(std::max(ctx.swarm_size, 0));
  if (h.side == 0 && h.index.empty() && h.value.empty()) return std::nullopt;
  if (h.side != n) {
    return type + ".h_side = " + std::to_string(h.side) + ", expected n = " + std::to_string(n) +
           " (or 0 with no entries: no H_k sent)";
  }
  if (h.value.size() != h.index.size()) {
    return type + ".h_value has " + std::to_string(h.value.size()) +
           " entries, expected one per h_index entry (" + std::to_string(h.index.size()) + ")";
  }
  // Named only on a rejection: a valid H_k at n = 1000 has about 15 000 entries a round.
  const auto at = [](std::size_t s) { return "[" + std::to_string(s) + "]"; };
  for (std::size_t s = 0; s < h.index.size(); ++s) {
    if (h.index[s] >= n * n) {
      return type + ".h_index" + at(s) + " = " + std::to_string(h.index[s]) +
             ", expected < n * n = " + std::to_string(n * n);
    }
    if (s > 0 && h.index[s] <= h.index[s - 1]) {
      return type + ".h_index" + at(s) + " = " + std::to_string(h.index[s]) +
             ", expected > h_index[" + std::to_string(s - 1) +
             "] = " + std::to_string(h.index[s - 1]) + " (row-major order, each entry once)";
    }
    if (!std::isfinite(h.value[s])) return not_finite(type + ".h_value" + at(s), h.value[s]);
    if (!(h.value[s] > 0.0 && h.value[s] <= 1.0)) {
      std::ostringstream out;
      out << type << ".h_value" << at(s) << " = " << h.value[s]
          << ", expected 0 < h <= 1 (a nonzero weight of a row-stochastic H_k)";
      return out.str();
    }
  }
  return std::nullopt;
}

/// The first rejection of a list of checks, evaluated in order.
template <class... Checks>
Rejection first_of(Checks&&... checks) {
  Rejection why;
  ((why = why ? why : checks()), ...);
  return why;
}

Rejection not_finite(const std::string& field, const ros2::Vector3& v) {
  return first_of([&] { return not_finite(field + ".x", v.x); },
                  [&] { return not_finite(field + ".y", v.y); },
                  [&] { return not_finite(field + ".z", v.z); });
}

template <std::size_t N>
Rejection not_finite(const std::string& field, const std::array<double, N>& values) {
  return not_finite(field, Eigen::Map<const Eigen::Matrix<double, N, 1>>(values.data()));
}

Rejection wrong_frame(const std::string& field, const std::string& frame,
                      const std::string& expected, const char* what) {
  if (frame == expected) return std::nullopt;
  return field + " = '" + frame + "', expected '" + expected + "' (" + what + ")";
}

Rejection beyond(const std::string& field, double value, double bound) {
  if (std::abs(value) <= bound) return std::nullopt;
  std::ostringstream out;
  out << field << " = " << value << ", expected within +-" << bound;
  return out.str();
}

}  // namespace

Rejection reject_reason(const TickMsg& msg, const ReceiveContext& ctx) {
  return first_of([&] { return stale("Tick", round_of(msg), ctx); },
                  [&] { return bad_interval("Tick", msg.t, msg.t_next); },
                  [&] { return bad_seconds("Tick.slot_deadline", msg.slot_deadline, "lockstep"); },
                  [&] { return bad_seconds("Tick.agent_lease", msg.agent_lease, "abort"); });
}

Rejection reject_reason(const BroadcastMsg& msg, const ReceiveContext& ctx) {
  return first_of([&] { return bad_id("Broadcast.agent", msg.agent, ctx); },
                  [&] { return stale("Broadcast", round_of(msg), ctx); },
                  [&] { return not_finite("Broadcast.slots", msg.slots); },
                  [&] { return not_finite("Broadcast.position", msg.position); },
                  [&] { return not_finite("Broadcast.heading", msg.heading); },
                  [&] { return not_finite("Broadcast.reference", msg.reference); },
                  [&] { return not_finite("Broadcast.state", msg.state); },
                  [&]() -> Rejection {
                    const double expected = ctx.power > 0.0 ? ctx.power : 1.0;
                    const double one = msg.slots(core::kNormalizationSlot);
                    if (one == expected) return std::nullopt;
                    std::ostringstream out;
                    out.precision(15);
                    out << "Broadcast.slots[" << core::kNormalizationSlot << "] = " << one
                        << ", expected " << expected
                        << (ctx.power > 0.0 ? " (normalization slot: the radio's power P)"
                                            : " (normalization slot)");
                    return out.str();
                  },
                  [&]() -> Rejection {
                    if (ctx.power <= 0.0) return std::nullopt;
                    for (int c = 0; c < core::kDim; ++c) {
                      const double q = msg.slots(c);
                      if (q >= 0.0 && q <= ctx.power) continue;
                      std::ostringstream out;
                      out.precision(15);
                      out << "Broadcast.slots[" << c << "] = " << q
                          << ", expected a power 0 <= q <= P = " << ctx.power << " (channel.radio)";
                      return out.str();
                    }
                    return std::nullopt;
                  });
}

Rejection reject_reason(const AgentReportMsg& msg, const ReceiveContext& ctx) {
  return first_of([&] { return bad_id("AgentReport.agent", msg.agent, ctx); },
                  [&] { return stale("AgentReport", round_of(msg), ctx); },
                  [&] { return not_finite("AgentReport.t", msg.t); },
                  [&] { return not_finite("AgentReport.position", msg.position); },
                  [&] { return not_finite("AgentReport.heading", msg.heading); },
                  [&] { return not_finite("AgentReport.reference", msg.reference); },
                  [&] { return not_finite("AgentReport.state", msg.state); },
                  [&] { return not_finite("AgentReport.flow_us", msg.flow_us); });
}

Rejection reject_reason(const AggregateMsg& msg, const ReceiveContext& ctx) {
  // One receiver's value; `field` names where it sits ("Aggregate" or "Aggregate.next[i]").
  const auto bad_value = [&](const std::string& field, const AggregateValue& v) {
    return first_of(
        [&] { return not_finite(field + ".nu", v.nu); },
        [&] { return not_finite(field + ".zeta", v.zeta); },
        [&] { return out_of_range(field + ".contributors", v.contributors, 0, ctx.swarm_size); },
        [&]() -> Rejection {
          if (v.valid || v.zeta.isZero(0.0)) return std::nullopt;
          return field + ".zeta is nonzero, expected 0 when valid = false";
        });
  };
  return first_of(
      [&] { return bad_id("Aggregate.receiver", msg.receiver, ctx); },
      [&]() -> Rejection {
        if (msg.next.empty()) return std::nullopt;
        return bad_id(
            "Aggregate.last (receiver + " + std::to_string(msg.next.size()) + " next values)",
            msg.last(), ctx);
      },
      [&] { return wrong_receiver("Aggregate", msg.receiver, ctx); },
      [&] { return stale("Aggregate", round_of(msg), ctx); },
      [&] { return bad_interval("Aggregate", msg.t, msg.t_next); },
      [&] {
        return bad_value("Aggregate", {msg.nu, msg.zeta, msg.contributors, msg.valid});
      },
      [&]() -> Rejection {
        for (std::size_t i = 0; i < msg.next.size(); ++i) {
          if (auto why = bad_value("Aggregate.next[" + std::to_string(i) + "]", msg.next[i])) {
            return why;
          }
        }
        return std::nullopt;
      });
}

Rejection reject_reason(const LinkMsg& msg, const ReceiveContext& ctx) {
  return first_of(
      [&] { return bad_id("LinkMessage.receiver", msg.receiver, ctx); },
      [&] { return bad_id("LinkMessage.transmitter", msg.transmitter, ctx); },
      [&] { return wrong_receiver("LinkMessage", msg.receiver, ctx); },
      [&] { return stale("LinkMessage", round_of(msg), ctx); },
      [&] { return bad_interval("LinkMessage", msg.t, msg.t_next); },
      [&] { return not_finite("LinkMessage.value", msg.value); },
      [&] { return not_finite("LinkMessage.weight", msg.weight); },
      [&]() -> Rejection {
        if (msg.weight >= 0.0) return std::nullopt;
        std::ostringstream out;
        out << "LinkMessage.weight = " << msg.weight << ", expected >= 0";
        return out.str();
      },
      [&] { return out_of_range("LinkMessage.link_count", msg.link_count, 1, ctx.swarm_size); });
}

Rejection reject_reason(const ChannelReportMsg& msg, const ReceiveContext& ctx) {
  const long long n = ctx.swarm_size;
  return first_of(
      [&] { return stale("ChannelReport", round_of(msg), ctx); },
      [&] { return bad_weights("ChannelReport", msg.h, ctx); },
      [&] {
        return out_of_range("ChannelReport.contributors_total", msg.contributors_total, 0, n * n);
      },
      [&]() -> Rejection {
        if (std::isfinite(msg.hull_excess) && msg.hull_excess >= 0.0) return std::nullopt;
        return "ChannelReport.hull_excess = " + std::to_string(msg.hull_excess) +
               ", expected a finite distance >= 0";
      },
      [&] { return out_of_range("ChannelReport.transmitters", msg.transmitters, 0, n); },
      [&] { return bad_ids("ChannelReport.late", msg.late, ctx); },
      [&] { return bad_ids("ChannelReport.held", msg.held, ctx); },
      [&]() -> Rejection {
        if (msg.clipped.empty() || static_cast<long long>(msg.clipped.size()) == n) {
          return std::nullopt;
        }
        return "ChannelReport.clipped has " + std::to_string(msg.clipped.size()) +
               " entries, expected 0 or n = " + std::to_string(n);
      },
      [&]() -> Rejection {
        for (std::size_t j = 0; j < msg.clipped.size(); ++j) {
          const std::string at = "ChannelReport.clipped[" + std::to_string(j) + "]";
          if (auto why = out_of_range(at, msg.clipped[j], 0, core::kDim)) return why;
        }
        return std::nullopt;
      },
      [&] { return bad_ids("ChannelReport.unnormalized", msg.unnormalized, ctx); });
}

Rejection reject_reason(const AgentRestoreMsg& msg, const ReceiveContext& ctx) {
  return first_of([&] { return bad_id("AgentRestore.agent", msg.agent, ctx); },
                  [&] { return not_finite("AgentRestore.t", msg.t); },
                  [&] { return not_finite("AgentRestore.state", msg.state); },
                  [&] { return not_finite("AgentRestore.reference", msg.reference); });
}

Rejection reject_reason(const ros2::OdometryMsg& msg, int agent) {
  const ros2::Quaternion& q = msg.pose.orientation;
  const ros2::Vector3& p = msg.pose.position;
  return first_of(
      [&] {
        return wrong_frame("Odometry.header.frame_id", msg.header.frame_id, ros2::kWorldFrame,
                           "the formation's frame");
      },
      [&] {
        return wrong_frame("Odometry.child_frame_id", msg.child_frame_id, ros2::body_frame(agent),
                           "this agent's body frame");
      },
      [&] {
        return out_of_range("Odometry.header.stamp.nanosec", msg.header.stamp.nanosec, 0,
                            999'999'999);
      },
      [&] { return not_finite("Odometry.pose.pose.position", p); },
      [&] { return not_finite("Odometry.pose.pose.orientation.x", q.x); },
      [&] { return not_finite("Odometry.pose.pose.orientation.y", q.y); },
      [&] { return not_finite("Odometry.pose.pose.orientation.z", q.z); },
      [&] { return not_finite("Odometry.pose.pose.orientation.w", q.w); },
      [&] { return not_finite("Odometry.pose.covariance", msg.pose_covariance); },
      [&] { return not_finite("Odometry.twist.twist.linear", msg.twist.linear); },
      [&] { return not_finite("Odometry.twist.twist.angular", msg.twist.angular); },
      [&] { return not_finite("Odometry.twist.covariance", msg.twist_covariance); },
      [&] { return beyond("Odometry.pose.pose.position.x", p.x, kMaxOdometryCoordinate); },
      [&] { return beyond("Odometry.pose.pose.position.y", p.y, kMaxOdometryCoordinate); },
      [&]() -> Rejection {
        const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
        if (std::abs(norm - 1.0) <= kUnitQuaternionTolerance) return std::nullopt;
        std::ostringstream out;
        out << "Odometry.pose.pose.orientation has norm " << norm
            << ", expected a unit quaternion (within " << kUnitQuaternionTolerance << " of 1)";
        return out.str();
      });
}

}  // namespace otaform::idl
