#pragma once
/// Small helpers shared by the writer, reader and participant implementations. Internal.

#include <chrono>
#include <cstdint>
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

}  // namespace otaform::idl::detail
