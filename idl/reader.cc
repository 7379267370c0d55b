#include "idl/reader.h"

#include <spdlog/spdlog.h>

#include <exception>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <mutex>

#include "idl/convert.h"
#include "idl/endpoint_util.h"
#include "idl/qos.h"
#include "idl/traffic_counter.h"

namespace otaform::idl {
namespace dds = eprosima::fastdds::dds;

namespace {

const char* rejected_reason(dds::SampleRejectedStatusKind kind) {
  switch (kind) {
    case dds::REJECTED_BY_INSTANCES_LIMIT:
      return "instances limit";
    case dds::REJECTED_BY_SAMPLES_LIMIT:
      return "samples limit";
    case dds::REJECTED_BY_SAMPLES_PER_INSTANCE_LIMIT:
      return "samples-per-instance limit";
    case dds::NOT_REJECTED:
      break;
  }
  return "no reason given";
}

}  // namespace

/// Takes every available sample, converts it and hands it to the callback. Never throws.
template <class Msg>
struct Reader<Msg>::Impl : public dds::DataReaderListener {
  Impl(Callback callback, TrafficCounter& counter)
      : on_sample(std::move(callback)), traffic(counter) {}

  void on_data_available(dds::DataReader* reader) override {
    // Transports notify from their own threads (shared memory, UDP, data-sharing): one at a time.
    std::lock_guard<std::mutex> lock(take_mutex);
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;  // an instance was disposed or lost its writer
      traffic.count_received(Msg::kTopic, serialized_size(sample));
      from_wire(sample, msg);
      deliver();
    }
  }

  void deliver() {
    const char* what = nullptr;
    try {
      on_sample(msg);
      return;
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
      what = "unknown exception";
    }
    const auto errors = traffic.count(Msg::kTopic, TrafficCounter::Event::kCallbackError);
    if (detail::worth_logging(errors)) {
      spdlog::error("dds: callback on {} threw: {} ({} so far)", topic_name(Msg::kTopic), what,
                    errors);
    }
  }

  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& status) override {
    const auto lost = traffic.count(Msg::kTopic, TrafficCounter::Event::kSampleLost,
                                    static_cast<std::uint64_t>(status.total_count_change));
    if (detail::worth_logging(lost)) {
      spdlog::log(
          late_joiners_lose_history(Msg::kTopic) ? spdlog::level::debug : spdlog::level::warn,
          "dds: {} sample(s) lost on {} ({} so far)", status.total_count_change,
          topic_name(Msg::kTopic), lost);
    }
  }

  void on_sample_rejected(dds::DataReader*, const dds::SampleRejectedStatus& status) override {
    const auto rejected = traffic.count(Msg::kTopic, TrafficCounter::Event::kSampleRejected,
                                        static_cast<std::uint64_t>(status.total_count_change));
    if (detail::worth_logging(rejected)) {
      // A late joiner of the command topics (every `otaform inject`) gets the writer's history
      // and the live samples in either order: a history sample older than all it holds is
      // turned away, and is nothing it asked for (its own answer is the newest).
      const bool old_history = late_joiners_lose_history(Msg::kTopic) &&
                               status.last_reason == dds::REJECTED_BY_SAMPLES_LIMIT;
      spdlog::log(old_history ? spdlog::level::debug : spdlog::level::err,
                  "dds: {} sample(s) rejected on {} by the {} ({} so far)",
                  status.total_count_change, topic_name(Msg::kTopic),
                  rejected_reason(status.last_reason), rejected);
    }
  }

  void on_requested_incompatible_qos(dds::DataReader*,
                                     const dds::RequestedIncompatibleQosStatus& status) override {
    spdlog::error("dds: a writer on {} offers incompatible QoS (policy id {}), not matched",
                  topic_name(Msg::kTopic), status.last_policy_id);
  }

  Callback on_sample;
  TrafficCounter& traffic;
  dds::DataReader* attached = nullptr;
  std::mutex take_mutex;                  // guards sample and msg
  typename WireTraits<Msg>::Wire sample;  // reused: fixed-size types never allocate
  Msg msg;
};

template <class Msg>
Reader<Msg>::Reader(Callback on_sample, TrafficCounter& traffic)
    : impl_(std::make_unique<Impl>(std::move(on_sample), traffic)) {}

template <class Msg>
Reader<Msg>::~Reader() = default;

template <class Msg>
dds::DataReaderListener* Reader<Msg>::listener() {
  return impl_.get();
}

template <class Msg>
void Reader<Msg>::attach(dds::DataReader* reader) {
  impl_->attached = reader;
}

template <class Msg>
int Reader<Msg>::matched_writers() const {
  return detail::matched_writers(*impl_->attached);
}

template <class Msg>
bool Reader<Msg>::wait_for_writers(int count, std::chrono::milliseconds timeout) const {
  return detail::poll_until([&] { return matched_writers() >= count; }, timeout);
}

#define OTAFORM_INSTANTIATE_READER(Msg, Wire, topic, name) template class Reader<Msg>;
OTAFORM_MESSAGE_TYPES(OTAFORM_INSTANTIATE_READER)
#undef OTAFORM_INSTANTIATE_READER

}  // namespace otaform::idl
