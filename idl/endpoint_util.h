#pragma once
/// Small helpers shared by the writer, reader and participant implementations. Internal.

#include <chrono>
#include <cstdint>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <thread>

namespace otaform::idl::detail {

/// Polls `done` every millisecond until it holds or `timeout` passes; returns its last value.
template <class Predicate>
bool poll_until(Predicate done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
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
