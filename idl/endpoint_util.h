#pragma once
/// Small helpers shared by the writer, reader and participant implementations. Internal.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>

#include "core/backoff.h"

namespace otaform::idl::detail {

/// Polls `done` until it holds or `timeout` passes; returns its last value. The first polls are
/// a millisecond apart, then twice as far each time, up to 20 ms: a match that comes at once is
/// seen at once, and a process that waits long (discovery) wakes 50 times a second, not 1000.
/// With 1 ms polls, 100 agent processes waiting for their matches kept both cores of this
/// machine busy sleeping (perf: 84 % of the samples in otaform-agent, most in clock_nanosleep)
/// and slowed the discovery they were waiting for.
template <class Predicate>
bool poll_until(Predicate done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  core::Backoff backoff(std::chrono::milliseconds(20));
  while (!done()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    backoff.pause_at_most(deadline - now);
  }
  return true;
}

/// Rate limit for logging repeated events from DDS callbacks: the first 10, then every 1000th.
inline bool worth_logging(std::uint64_t total) { return total <= 10 || total % 1000 == 0; }

/// Readers matched by `writer` now.
inline int matched_readers(const eprosima::fastdds::dds::DataWriter& writer) {
  eprosima::fastdds::dds::PublicationMatchedStatus status;
  writer.get_publication_matched_status(status);
  return status.current_count;
}
/// Writers matched by `reader` now.
inline int matched_writers(const eprosima::fastdds::dds::DataReader& reader) {
  eprosima::fastdds::dds::SubscriptionMatchedStatus status;
  reader.get_subscription_matched_status(status);
  return status.current_count;
}

}  // namespace otaform::idl::detail
