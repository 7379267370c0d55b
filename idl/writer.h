#pragma once
/// Typed writer of one otaform topic (the topic is Msg::kTopic). Made and owned by Participant:
/// `Writer<BroadcastMsg>& w = node.create_writer<BroadcastMsg>();` stays valid while the
/// Participant lives. Explicitly instantiated for the message types of idl/message_types.h only.

#include <chrono>
#include <memory>

#include "idl/messages.h"

namespace eprosima::fastdds::dds {
class DataWriter;
}

namespace otaform::idl {

class TrafficCounter;

template <class Msg>
class Writer {
 public:
  /// Used by Participant; `writer` stays owned by the participant.
  Writer(eprosima::fastdds::dds::DataWriter* writer, TrafficCounter& traffic);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Converts, serializes and sends `msg`; counts the sample and its payload bytes. Thread-safe.
  /// Never throws: returns false (counted as a write failure, logged) when DDS refuses it.
  bool write(const Msg& msg);

  /// Readers currently matched (a content-filtered reader counts even if it filters all out).
  int matched_readers() const;
  /// Waits until at least `count` readers are matched; false on timeout.
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const;

  /// The DDS writer behind it (its QoS, for tests and diagnostics).
  const eprosima::fastdds::dds::DataWriter* dds_writer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

#define OTAFORM_EXTERN_WRITER(Msg, Wire, topic, name) extern template class Writer<Msg>;
OTAFORM_MESSAGE_TYPES(OTAFORM_EXTERN_WRITER)
#undef OTAFORM_EXTERN_WRITER

}  // namespace otaform::idl
