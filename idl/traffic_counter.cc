#include "idl/traffic_counter.h"

namespace otaform::idl {
namespace {
constexpr auto kRelaxed = std::memory_order_relaxed;
}

void TrafficCounter::count_sent(Topic topic, std::uint64_t bytes) {
  Counters& c = topics_[topic_index(topic)];
  c.samples_sent.fetch_add(1, kRelaxed);
  c.bytes_sent.fetch_add(bytes, kRelaxed);
}

void TrafficCounter::count_received(Topic topic, std::uint64_t bytes) {
  Counters& c = topics_[topic_index(topic)];
  c.samples_received.fetch_add(1, kRelaxed);
  c.bytes_received.fetch_add(bytes, kRelaxed);
}

std::uint64_t TrafficCounter::count(Topic topic, Event event, std::uint64_t count) {
  auto& counter = topics_[topic_index(topic)].events[static_cast<std::size_t>(event)];
  return counter.fetch_add(count, kRelaxed) + count;
}

TopicTraffic TrafficCounter::snapshot(Topic topic) const {
  const Counters& c = topics_[topic_index(topic)];
  auto event = [&c](Event e) { return c.events[static_cast<std::size_t>(e)].load(kRelaxed); };
  TopicTraffic s;
  s.samples_sent = c.samples_sent.load(kRelaxed);
  s.bytes_sent = c.bytes_sent.load(kRelaxed);
  s.samples_received = c.samples_received.load(kRelaxed);
  s.bytes_received = c.bytes_received.load(kRelaxed);
  s.write_failures = event(Event::kWriteFailure);
  s.samples_lost = event(Event::kSampleLost);
  s.samples_rejected = event(Event::kSampleRejected);
  s.callback_errors = event(Event::kCallbackError);
  return s;
}

TopicTraffic TrafficCounter::total() const {
  TopicTraffic sum;
  for (Topic topic : kAllTopics) {
    const TopicTraffic s = snapshot(topic);
    sum.samples_sent += s.samples_sent;
    sum.bytes_sent += s.bytes_sent;
    sum.samples_received += s.samples_received;
    sum.bytes_received += s.bytes_received;
    sum.write_failures += s.write_failures;
    sum.samples_lost += s.samples_lost;
    sum.samples_rejected += s.samples_rejected;
    sum.callback_errors += s.callback_errors;
  }
  return sum;
}

}  // namespace otaform::idl
