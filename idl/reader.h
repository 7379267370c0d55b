#pragma once
/// Typed reader of one otaform topic (the topic is Msg::kTopic) that hands every received sample
/// to a callback. Made and owned by Participant:
///   node.create_reader<TickMsg>([&](const TickMsg& tick) { inbox.push(tick); });
///
/// The callback runs on a Fast DDS thread, possibly concurrently with other readers' callbacks:
/// keep it short (validate, enqueue, notify) and guard what it shares. Exceptions it throws are
/// caught, counted (TrafficCounter callback_errors) and logged; they never reach DDS. Callbacks
/// stop when the Participant is destroyed: declare the Participant after what they capture.

#include <chrono>
#include <functional>
#include <memory>

#include "idl/messages.h"

namespace eprosima::fastdds::dds {
class DataReader;
class DataReaderListener;
}  // namespace eprosima::fastdds::dds

namespace otaform::idl {

class TrafficCounter;

template <class Msg>
class Reader {
 public:
  using Callback = std::function<void(const Msg&)>;

  /// Used by Participant: the listener is handed to create_datareader, then attach() is called.
  Reader(Callback on_sample, TrafficCounter& traffic);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  eprosima::fastdds::dds::DataReaderListener* listener();
  void attach(eprosima::fastdds::dds::DataReader* reader);

  /// Writers currently matched.
  int matched_writers() const;
  /// Waits until at least `count` writers are matched; false on timeout.
  bool wait_for_writers(int count, std::chrono::milliseconds timeout) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

#define OTAFORM_EXTERN_READER(Msg, Wire, topic, name) extern template class Reader<Msg>;
OTAFORM_MESSAGE_TYPES(OTAFORM_EXTERN_READER)
#undef OTAFORM_EXTERN_READER

}  // namespace otaform::idl
