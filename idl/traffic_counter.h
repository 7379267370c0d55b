#pragma once
/// Per-topic counts of what this process put on the wire and took off it, plus the DDS health
/// events that would otherwise go unnoticed (samples lost or rejected, failed writes, exceptions
/// thrown by callbacks). Lock-free: updated from DDS threads and the round loop alike.
///
/// bytes = serialized payload (CDR with its 4-byte encapsulation header) of each sample written
/// or taken, once per write: RTPS headers and per-reader repeats are not included, so the figure
/// is the same whatever transport or discovery the deployment uses.

#include <array>
#include <atomic>
#include <cstdint>

#include "idl/topics.h"

namespace otaform::idl {

/// A snapshot of one topic's counters.
struct TopicTraffic {
  std::uint64_t samples_sent = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t samples_received = 0;
  std::uint64_t bytes_received = 0;
  std::uint64_t write_failures = 0;    ///< write() returned an error
  std::uint64_t samples_lost = 0;      ///< reported by the reader (on_sample_lost)
  std::uint64_t samples_rejected = 0;  ///< resource limits hit (on_sample_rejected)
  std::uint64_t callback_errors = 0;   ///< exceptions caught around the process's callback
};

class TrafficCounter {
 public:
  enum class Event { kWriteFailure, kSampleLost, kSampleRejected, kCallbackError };

  void count_sent(Topic topic, std::uint64_t bytes);
  void count_received(Topic topic, std::uint64_t bytes);
  /// Adds `count` events and returns the new total (for rate-limited logging).
  std::uint64_t count(Topic topic, Event event, std::uint64_t count = 1);

  TopicTraffic snapshot(Topic topic) const;
  /// Sum over all topics.
  TopicTraffic total() const;

 private:
  struct Counters {
    std::atomic<std::uint64_t> samples_sent{0};
    std::atomic<std::uint64_t> bytes_sent{0};
    std::atomic<std::uint64_t> samples_received{0};
    std::atomic<std::uint64_t> bytes_received{0};
    std::array<std::atomic<std::uint64_t>, 4> events{};
  };
  std::array<Counters, kTopicCount> topics_;
};

}  // namespace otaform::idl
