#include "idl/writer.h"

#include <spdlog/spdlog.h>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <mutex>

#include "idl/convert.h"
#include "idl/endpoint_util.h"
#include "idl/traffic_counter.h"

namespace otaform::idl {
namespace dds = eprosima::fastdds::dds;

template <class Msg>
struct Writer<Msg>::Impl {
  dds::DataWriter* writer;
  TrafficCounter& traffic;
  std::mutex mutex;                       // guards sample
  typename WireTraits<Msg>::Wire sample;  // reused: fixed-size types never allocate
};

template <class Msg>
const dds::DataWriter* Writer<Msg>::dds_writer() const {
  return impl_->writer;
}

template <class Msg>
Writer<Msg>::Writer(dds::DataWriter* writer, TrafficCounter& traffic)
    : impl_(new Impl{writer, traffic, {}, {}}) {}

template <class Msg>
Writer<Msg>::~Writer() = default;

template <class Msg>
bool Writer<Msg>::write(const Msg& msg) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  to_wire(msg, impl_->sample);
  const std::uint32_t bytes = serialized_size(impl_->sample);
  if (impl_->writer->write(&impl_->sample)) {
    impl_->traffic.count_sent(Msg::kTopic, bytes);
    return true;
  }
  const auto failures = impl_->traffic.count(Msg::kTopic, TrafficCounter::Event::kWriteFailure);
  if (detail::worth_logging(failures)) {
    spdlog::error("dds: write on {} failed ({} failure(s) so far)", topic_name(Msg::kTopic),
                  failures);
  }
  return false;
}

template <class Msg>
int Writer<Msg>::matched_readers() const {
  return detail::matched_readers(*impl_->writer);
}

template <class Msg>
bool Writer<Msg>::wait_for_readers(int count, std::chrono::milliseconds timeout) const {
  return detail::poll_until([&] { return matched_readers() >= count; }, timeout);
}

#define OTAFORM_INSTANTIATE_WRITER(Msg, Wire, topic, name) template class Writer<Msg>;
OTAFORM_MESSAGE_TYPES(OTAFORM_INSTANTIATE_WRITER)
#undef OTAFORM_INSTANTIATE_WRITER

}  // namespace otaform::idl
