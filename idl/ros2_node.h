#pragma once
/// A process's ROS 2 endpoints (--ros2 NAMESPACE, docs/ros2.md): topics "rt/<ns>/<name>" of the
/// ROS 2 types of idl/ros2_messages.h on the domain of the process's Participant, as a ROS 2
/// node would make them: DDS's default partition (not the deployment's), ROS 2's default QoS
/// (reliable, volatile, keep-last 10), the type names ROS 2 puts on the wire. Their traffic is
/// not the deployment's: TrafficCounter and summary.json's dds_traffic do not count it.
///
///   idl::Ros2Node ros(node, "swarm");
///   auto& pose = ros.create_writer<idl::ros2::PoseStampedMsg>(idl::ros2::agent_name(3, "pose"));
///   pose.write(msg);  // rt/swarm/agent_3/pose
///
/// Declare (and destroy) it after the Participant it lives on: its endpoints go first.
/// Start-up errors throw std::runtime_error naming the topic; afterwards nothing throws.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "idl/participant.h"
#include "idl/ros2_messages.h"

namespace otaform::idl {

/// Counts of one ROS 2 endpoint.
struct Ros2Traffic {
  std::string topic;
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  std::uint64_t write_failures = 0;
};

template <class Msg>
class Ros2Writer {
 public:
  struct Impl;
  explicit Ros2Writer(std::unique_ptr<Impl> impl);
  ~Ros2Writer();
  Ros2Writer(const Ros2Writer&) = delete;
  Ros2Writer& operator=(const Ros2Writer&) = delete;

  /// Sends `msg`; false (counted, logged) when DDS refuses it. Thread-safe, never throws.
  bool write(const Msg& msg);
  int matched_readers() const;
  /// Waits until at least `count` readers are matched; false on timeout.
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const;
  /// Waits until every matched reader has acknowledged what was written (a reliable writer; at
  /// once for a best-effort one); false on timeout. What a process that is about to leave the
  /// domain calls after its last word (an agent's stop command to its robot).
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) const;
  const std::string& topic() const;
  Ros2Traffic traffic() const;

 private:
  std::unique_ptr<Impl> impl_;
};

template <class Msg>
class Ros2Reader {
 public:
  using Callback = std::function<void(const Msg&)>;
  struct Impl;
  explicit Ros2Reader(std::unique_ptr<Impl> impl);
  ~Ros2Reader();
  Ros2Reader(const Ros2Reader&) = delete;
  Ros2Reader& operator=(const Ros2Reader&) = delete;

  int matched_writers() const;
  const std::string& topic() const;
  Ros2Traffic traffic() const;

 private:
  std::unique_ptr<Impl> impl_;
};

class Ros2Node {
 public:
  /// ns as ros2::parse_namespace returns it (no leading '/'). Registers the ROS 2 types on
  /// `participant` (throws std::runtime_error if Fast DDS refuses).
  Ros2Node(Participant& participant, std::string ns);
  /// Deletes its readers (their callbacks stop), writers and topics.
  ~Ros2Node();
  Ros2Node(const Ros2Node&) = delete;
  Ros2Node& operator=(const Ros2Node&) = delete;

  /// A writer on rt/<ns>/<name>.
  template <class Msg>
  Ros2Writer<Msg>& create_writer(const std::string& name);
  /// A reader on rt/<ns>/<name>, calling `on_sample` on a Fast DDS thread for every sample (the
  /// rules of idl/reader.h: short, guarded; exceptions are caught and logged).
  template <class Msg>
  Ros2Reader<Msg>& create_reader(const std::string& name,
                                 typename Ros2Reader<Msg>::Callback on_sample);

  const std::string& ns() const { return ns_; }
  /// The counts of every endpoint made so far, in the order they were made.
  std::vector<Ros2Traffic> traffic() const;

 private:
  struct Impl;
  std::string ns_;
  std::unique_ptr<Impl> impl_;
};

extern template class Ros2Writer<ros2::PoseStampedMsg>;
extern template class Ros2Writer<ros2::PoseArrayMsg>;
extern template class Ros2Writer<ros2::TwistMsg>;
extern template class Ros2Writer<ros2::OdometryMsg>;
extern template class Ros2Reader<ros2::PoseStampedMsg>;
extern template class Ros2Reader<ros2::PoseArrayMsg>;
extern template class Ros2Reader<ros2::TwistMsg>;
extern template class Ros2Reader<ros2::OdometryMsg>;
extern template Ros2Writer<ros2::PoseStampedMsg>& Ros2Node::create_writer(const std::string&);
extern template Ros2Writer<ros2::PoseArrayMsg>& Ros2Node::create_writer(const std::string&);
extern template Ros2Writer<ros2::TwistMsg>& Ros2Node::create_writer(const std::string&);
extern template Ros2Writer<ros2::OdometryMsg>& Ros2Node::create_writer(const std::string&);
extern template Ros2Reader<ros2::PoseStampedMsg>& Ros2Node::create_reader(
    const std::string&, Ros2Reader<ros2::PoseStampedMsg>::Callback);
extern template Ros2Reader<ros2::PoseArrayMsg>& Ros2Node::create_reader(
    const std::string&, Ros2Reader<ros2::PoseArrayMsg>::Callback);
extern template Ros2Reader<ros2::TwistMsg>& Ros2Node::create_reader(
    const std::string&, Ros2Reader<ros2::TwistMsg>::Callback);
extern template Ros2Reader<ros2::OdometryMsg>& Ros2Node::create_reader(
    const std::string&, Ros2Reader<ros2::OdometryMsg>::Callback);

}  // namespace otaform::idl
