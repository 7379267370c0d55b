#include "idl/ros2_node.h"

#include <spdlog/spdlog.h>

#include <exception>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <stdexcept>

#include "idl/checked_type.h"
#include "idl/endpoint_util.h"
#include "idl/qos.h"
#include "ros2_types.h"
#include "ros2_typesPubSubTypes.h"

// The bounds idl/checked_type.h asks of every type it guards: ROS 2's types have none that Fast
// CDR leaves unchecked (unbounded strings and sequences, fixed arrays).
namespace geometry_msgs::msg::dds_ {
template <class Wire>
bool within_bounds(const Wire&) {
  return true;
}
}  // namespace geometry_msgs::msg::dds_
namespace nav_msgs::msg::dds_ {
inline bool within_bounds(const Odometry_&) { return true; }
}  // namespace nav_msgs::msg::dds_

namespace otaform::idl {
namespace dds = eprosima::fastdds::dds;
namespace gm = geometry_msgs::msg::dds_;
namespace nm = nav_msgs::msg::dds_;

namespace {

// Plain <-> generated, field by field (ROS 2's names on both sides).
void to_wire(const ros2::Header& in, std_msgs::msg::dds_::Header_& out) {
  out.stamp().sec(in.stamp.sec);
  out.stamp().nanosec(in.stamp.nanosec);
  out.frame_id(in.frame_id);
}
void from_wire(const std_msgs::msg::dds_::Header_& in, ros2::Header& out) {
  out.stamp = {in.stamp().sec(), in.stamp().nanosec()};
  out.frame_id = in.frame_id();
}
template <class Wire>
void to_wire(const ros2::Vector3& in, Wire& out) {
  out.x(in.x);
  out.y(in.y);
  out.z(in.z);
}
template <class Wire>
void from_wire(const Wire& in, ros2::Vector3& out) {
  out = {in.x(), in.y(), in.z()};
}
void to_wire(const ros2::Pose& in, gm::Pose_& out) {
  to_wire(in.position, out.position());
  out.orientation().x(in.orientation.x);
  out.orientation().y(in.orientation.y);
  out.orientation().z(in.orientation.z);
  out.orientation().w(in.orientation.w);
}
void from_wire(const gm::Pose_& in, ros2::Pose& out) {
  from_wire(in.position(), out.position);
  const auto& q = in.orientation();
  out.orientation = {q.x(), q.y(), q.z(), q.w()};
}
void to_wire(const ros2::TwistMsg& in, gm::Twist_& out) {
  to_wire(in.linear, out.linear());
  to_wire(in.angular, out.angular());
}
void from_wire(const gm::Twist_& in, ros2::TwistMsg& out) {
  from_wire(in.linear(), out.linear);
  from_wire(in.angular(), out.angular);
}
void to_wire(const ros2::PoseStampedMsg& in, gm::PoseStamped_& out) {
  to_wire(in.header, out.header());
  to_wire(in.pose, out.pose());
}
void from_wire(const gm::PoseStamped_& in, ros2::PoseStampedMsg& out) {
  from_wire(in.header(), out.header);
  from_wire(in.pose(), out.pose);
}
void to_wire(const ros2::PoseArrayMsg& in, gm::PoseArray_& out) {
  to_wire(in.header, out.header());
  out.poses().resize(in.poses.size());
  for (std::size_t i = 0; i < in.poses.size(); ++i) to_wire(in.poses[i], out.poses()[i]);
}
void from_wire(const gm::PoseArray_& in, ros2::PoseArrayMsg& out) {
  from_wire(in.header(), out.header);
  out.poses.resize(in.poses().size());
  for (std::size_t i = 0; i < in.poses().size(); ++i) from_wire(in.poses()[i], out.poses[i]);
}
void to_wire(const ros2::OdometryMsg& in, nm::Odometry_& out) {
  to_wire(in.header, out.header());
  out.child_frame_id(in.child_frame_id);
  to_wire(in.pose, out.pose().pose());
  out.pose().covariance(in.pose_covariance);
  to_wire(in.twist, out.twist().twist());
  out.twist().covariance(in.twist_covariance);
}
void from_wire(const nm::Odometry_& in, ros2::OdometryMsg& out) {
  from_wire(in.header(), out.header);
  out.child_frame_id = in.child_frame_id();
  from_wire(in.pose().pose(), out.pose);
  out.pose_covariance = in.pose().covariance();
  from_wire(in.twist().twist(), out.twist);
  out.twist_covariance = in.twist().covariance();
}

template <class Msg>
struct Ros2Wire;
template <>
struct Ros2Wire<ros2::PoseStampedMsg> {
  using Wire = gm::PoseStamped_;
  using PubSub = CheckedType<gm::PoseStamped_PubSubType>;
};
template <>
struct Ros2Wire<ros2::PoseArrayMsg> {
  using Wire = gm::PoseArray_;
  using PubSub = CheckedType<gm::PoseArray_PubSubType>;
};
template <>
struct Ros2Wire<ros2::TwistMsg> {
  using Wire = gm::Twist_;
  using PubSub = CheckedType<gm::Twist_PubSubType>;
};
template <>
struct Ros2Wire<ros2::OdometryMsg> {
  using Wire = nm::Odometry_;
  using PubSub = CheckedType<nm::Odometry_PubSubType>;
};

struct Counters {
  std::atomic<std::uint64_t> sent{0};
  std::atomic<std::uint64_t> received{0};
  std::atomic<std::uint64_t> write_failures{0};
};

Ros2Traffic snapshot(const std::string& topic, const Counters& c) {
  return {topic, c.sent.load(), c.received.load(), c.write_failures.load()};
}

}  // namespace

template <class Msg>
struct Ros2Writer<Msg>::Impl {
  dds::DataWriter* writer = nullptr;
  std::string topic;
  Counters counters;
  std::mutex mutex;  // guards sample
  typename Ros2Wire<Msg>::Wire sample;
};

template <class Msg>
Ros2Writer<Msg>::Ros2Writer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
template <class Msg>
Ros2Writer<Msg>::~Ros2Writer() = default;

template <class Msg>
bool Ros2Writer<Msg>::write(const Msg& msg) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  to_wire(msg, impl_->sample);
  if (impl_->writer->write(&impl_->sample)) {
    ++impl_->counters.sent;
    return true;
  }
  const auto failures = ++impl_->counters.write_failures;
  if (detail::worth_logging(failures)) {
    spdlog::error("ros2: write on {} failed ({} failure(s) so far)", impl_->topic, failures);
  }
  return false;
}

template <class Msg>
int Ros2Writer<Msg>::matched_readers() const {
  return detail::matched_readers(*impl_->writer);
}

template <class Msg>
bool Ros2Writer<Msg>::wait_for_readers(int count, std::chrono::milliseconds timeout) const {
  return detail::poll_until([&] { return matched_readers() >= count; }, timeout);
}

template <class Msg>
bool Ros2Writer<Msg>::wait_for_acknowledgments(std::chrono::milliseconds timeout) const {
  const auto ms = timeout.count();
  return impl_->writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
             static_cast<std::int32_t>(ms / 1000),
             static_cast<std::uint32_t>((ms % 1000) * 1'000'000))) == ReturnCode_t::RETCODE_OK;
}

template <class Msg>
const std::string& Ros2Writer<Msg>::topic() const {
  return impl_->topic;
}

template <class Msg>
Ros2Traffic Ros2Writer<Msg>::traffic() const {
  return snapshot(impl_->topic, impl_->counters);
}

/// Takes every sample, converts it, hands it to the callback. Never throws.
template <class Msg>
struct Ros2Reader<Msg>::Impl : public dds::DataReaderListener {
  void on_data_available(dds::DataReader* from) override {
    std::lock_guard<std::mutex> lock(take_mutex);
    dds::SampleInfo info;
    while (from->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++counters.received;
      from_wire(sample, msg);
      try {
        on_sample(msg);
      } catch (const std::exception& e) {
        spdlog::error("ros2: callback on {} threw: {}", topic, e.what());
      } catch (...) {
        spdlog::error("ros2: callback on {} threw", topic);
      }
    }
  }
  void on_requested_incompatible_qos(dds::DataReader*,
                                     const dds::RequestedIncompatibleQosStatus& status) override {
    spdlog::error("ros2: a writer on {} offers incompatible QoS (policy id {}), not matched", topic,
                  status.last_policy_id);
  }

  Callback on_sample;
  std::string topic;
  dds::DataReader* reader = nullptr;
  Counters counters;
  std::mutex take_mutex;  // guards sample and msg
  typename Ros2Wire<Msg>::Wire sample;
  Msg msg;
};

template <class Msg>
Ros2Reader<Msg>::Ros2Reader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
template <class Msg>
Ros2Reader<Msg>::~Ros2Reader() = default;

template <class Msg>
int Ros2Reader<Msg>::matched_writers() const {
  return detail::matched_writers(*impl_->reader);
}

template <class Msg>
const std::string& Ros2Reader<Msg>::topic() const {
  return impl_->topic;
}

template <class Msg>
Ros2Traffic Ros2Reader<Msg>::traffic() const {
  return snapshot(impl_->topic, impl_->counters);
}

struct Ros2Node::Impl {
  explicit Impl(Participant& p) : owner(p) {}
  Participant& owner;
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::mutex mutex;                           // guards the members below
  std::map<std::string, dds::Topic*> topics;  // by DDS topic name
  std::map<std::string, std::string> types;   // DDS type name by message
  // Type-erased endpoints, and how to read their counts, in the order they were made.
  std::vector<std::shared_ptr<void>> endpoints;
  std::vector<std::function<Ros2Traffic()>> counts;

  template <class Msg>
  dds::Topic* topic(const std::string& name) {
    const std::string type_key = ros2::Ros2Type<Msg>::kName;
    if (types.count(type_key) == 0) {
      dds::TypeSupport type(new typename Ros2Wire<Msg>::PubSub());
      if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("Fast DDS could not register the ROS 2 type " +
                                 type.get_type_name());
      }
      types[type_key] = type.get_type_name();
    }
    dds::Topic*& t = topics[name];
    if (t == nullptr) {
      t = participant->create_topic(name, types[type_key], dds::TOPIC_QOS_DEFAULT);
      if (t == nullptr) throw std::runtime_error("Fast DDS could not create the topic " + name);
    }
    return t;
  }
};

Ros2Node::Ros2Node(Participant& participant, std::string ns)
    : ns_(std::move(ns)), impl_(std::make_unique<Impl>(participant)) {
  Impl& d = *impl_;
  d.participant = participant.dds_participant();
  // ROS 2's endpoints are in DDS's default partition; a profile's partitions are dropped.
  dds::PublisherQos publisher_qos = d.participant->get_default_publisher_qos();
  dds::SubscriberQos subscriber_qos = d.participant->get_default_subscriber_qos();
  publisher_qos.partition().clear();
  subscriber_qos.partition().clear();
  d.publisher = d.participant->create_publisher(publisher_qos);
  d.subscriber = d.participant->create_subscriber(subscriber_qos);
  if (d.publisher == nullptr || d.subscriber == nullptr) {
    throw std::runtime_error("Fast DDS could not create the ROS 2 publisher and subscriber");
  }
}

Ros2Node::~Ros2Node() {
  Impl& d = *impl_;
  // Readers first (their listeners stop), then writers, then the topics they used.
  if (d.subscriber->delete_contained_entities() != ReturnCode_t::RETCODE_OK ||
      d.participant->delete_subscriber(d.subscriber) != ReturnCode_t::RETCODE_OK ||
      d.publisher->delete_contained_entities() != ReturnCode_t::RETCODE_OK ||
      d.participant->delete_publisher(d.publisher) != ReturnCode_t::RETCODE_OK) {
    spdlog::warn("ros2: could not delete every ROS 2 endpoint");
  }
  for (auto& [name, topic] : d.topics) {
    if (d.participant->delete_topic(topic) != ReturnCode_t::RETCODE_OK) {
      spdlog::warn("ros2: could not delete the topic {}", name);
    }
  }
}

template <class Msg>
Ros2Writer<Msg>& Ros2Node::create_writer(const std::string& name) {
  Impl& d = *impl_;
  std::lock_guard<std::mutex> lock(d.mutex);
  const std::string topic_name = ros2::topic_name(ns_, name);
  dds::DataWriter* writer = d.publisher->create_datawriter(
      d.topic<Msg>(topic_name),
      ros2_writer_qos(d.owner.transport(), d.publisher->get_default_datawriter_qos()));
  if (writer == nullptr) {
    throw std::runtime_error("Fast DDS could not create a writer on " + topic_name);
  }
  auto impl = std::make_unique<typename Ros2Writer<Msg>::Impl>();
  impl->writer = writer;
  impl->topic = topic_name;
  auto endpoint = std::make_shared<Ros2Writer<Msg>>(std::move(impl));
  d.endpoints.push_back(endpoint);
  d.counts.emplace_back([e = endpoint.get()] { return e->traffic(); });
  spdlog::debug("ros2: writing {} on {}", ros2::Ros2Type<Msg>::kName, topic_name);
  return *endpoint;
}

template <class Msg>
Ros2Reader<Msg>& Ros2Node::create_reader(const std::string& name,
                                         typename Ros2Reader<Msg>::Callback on_sample) {
  Impl& d = *impl_;
  std::lock_guard<std::mutex> lock(d.mutex);
  const std::string topic_name = ros2::topic_name(ns_, name);
  auto impl = std::make_unique<typename Ros2Reader<Msg>::Impl>();
  impl->on_sample = std::move(on_sample);
  impl->topic = topic_name;
  auto* listener = impl.get();
  impl->reader = d.subscriber->create_datareader(
      d.topic<Msg>(topic_name),
      ros2_reader_qos(d.owner.transport(), d.subscriber->get_default_datareader_qos()), listener);
  if (impl->reader == nullptr) {
    throw std::runtime_error("Fast DDS could not create a reader on " + topic_name);
  }
  auto endpoint = std::make_shared<Ros2Reader<Msg>>(std::move(impl));
  d.endpoints.push_back(endpoint);
  d.counts.emplace_back([e = endpoint.get()] { return e->traffic(); });
  spdlog::debug("ros2: reading {} on {}", ros2::Ros2Type<Msg>::kName, topic_name);
  return *endpoint;
}

std::vector<Ros2Traffic> Ros2Node::traffic() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<Ros2Traffic> all;
  for (const auto& count : impl_->counts) all.push_back(count());
  return all;
}

#define OTAFORM_ROS2_INSTANTIATE(Msg)                                         \
  template class Ros2Writer<Msg>;                                             \
  template class Ros2Reader<Msg>;                                             \
  template Ros2Writer<Msg>& Ros2Node::create_writer<Msg>(const std::string&); \
  template Ros2Reader<Msg>& Ros2Node::create_reader<Msg>(const std::string&,  \
                                                         Ros2Reader<Msg>::Callback);
OTAFORM_ROS2_INSTANTIATE(ros2::PoseStampedMsg)
OTAFORM_ROS2_INSTANTIATE(ros2::PoseArrayMsg)
OTAFORM_ROS2_INSTANTIATE(ros2::TwistMsg)
OTAFORM_ROS2_INSTANTIATE(ros2::OdometryMsg)
#undef OTAFORM_ROS2_INSTANTIATE

}  // namespace otaform::idl
