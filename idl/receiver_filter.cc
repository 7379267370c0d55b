#include "idl/receiver_filter.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

namespace otaform::idl {
namespace dds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

namespace {

/// Encapsulation header of a serialized sample: {0x00, 0x00} big-endian CDR, {0x00, 0x01}
/// little-endian CDR; the members follow it.
constexpr std::uint32_t kHeader = 4;

/// The T at byte `offset` of the members (after the header) of a sample in the byte order its
/// header names, read into this (little-endian) machine's order.
template <class T>
T cdr_value(const dds::IContentFilter::SerializedPayload& payload, std::uint32_t offset) {
  const std::uint8_t* at = payload.data + kHeader + offset;
  const bool little = (payload.data[1] & 1U) != 0;
  std::uint8_t raw[sizeof(T)];
  for (std::size_t b = 0; b < sizeof(T); ++b) raw[b] = at[little ? b : sizeof(T) - 1 - b];
  T value;
  std::memcpy(&value, raw, sizeof(T));
  return value;
}

/// Accepts the samples for a receiver in [first, last]. A LinkMessage is for its leading uint16
/// (the receiver); an Aggregate (`ranged`) for its receiver..last, the two leading uint16s: it is
/// accepted when that overlaps [first, last].
class ReceiverFilter final : public dds::IContentFilter {
 public:
  ReceiverFilter(std::uint16_t first, std::uint16_t last, bool ranged)
      : first_(first), last_(last), ranged_(ranged) {}

  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo& /*sample_info*/,
                const GUID_t& /*reader_guid*/) const override {
    if (payload.data == nullptr || payload.length < kHeader + (ranged_ ? 4 : 2)) return false;
    const auto receiver = cdr_value<std::uint16_t>(payload, 0);
    const auto sample_last = ranged_ ? cdr_value<std::uint16_t>(payload, 2) : receiver;
    return receiver <= last_ && sample_last >= first_;
  }

  void set_receivers(std::uint16_t first, std::uint16_t last) {
    first_ = first;
    last_ = last;
  }

 private:
  std::uint16_t first_;
  std::uint16_t last_;
  bool ranged_;
};

/// Accepts the Ticks an agent acts on (kAgentTickFilterExpression). The Tick's plain CDR layout
/// after the encapsulation header: run (uint32) at 0, round (uint32) at 4, t and t_next (double)
/// at 8 and 16, final (boolean) at 24, slot_deadline (double, aligned to 8) at 32.
class AgentTickFilter final : public dds::IContentFilter {
 public:
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo& /*sample_info*/,
                const GUID_t& /*reader_guid*/) const override {
    constexpr std::uint32_t kRound = 4;
    constexpr std::uint32_t kFinal = 24;
    constexpr std::uint32_t kSlotDeadline = 32;
    // Not a Tick this filter can read: deliver it, the reader validates it.
    if (payload.data == nullptr || payload.length < kHeader + kSlotDeadline + 8) return true;
    return cdr_value<std::uint32_t>(payload, kRound) == 0 ||
           cdr_value<std::uint8_t>(payload, kFinal) != 0 ||
           cdr_value<double>(payload, kSlotDeadline) > 0.0;
  }
};

bool parse_receiver(const char* text, std::uint16_t& out) {
  if (text == nullptr || *text == '\0') return false;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*end != '\0' || value < 0 || value > 65535) return false;
  out = static_cast<std::uint16_t>(value);
  return true;
}

constexpr const char* kAggregateType = "otaform::wire::Aggregate";

bool filterable(const char* type_name) {
  const std::string name = type_name == nullptr ? "" : type_name;
  return name == kAggregateType || name == "otaform::wire::LinkMessage";
}

}  // namespace

ReturnCode_t ReceiverFilterFactory::create_content_filter(const char* /*filter_class_name*/,
                                                          const char* type_name,
                                                          const dds::TopicDataType* /*data_type*/,
                                                          const char* filter_expression,
                                                          const ParameterSeq& filter_parameters,
                                                          dds::IContentFilter*& filter_instance) {
  // filter_expression is nullptr when only the parameters of an existing filter change.
  const bool updating = filter_expression == nullptr;
  if (!updating && std::strcmp(filter_expression, kAgentTickFilterExpression) == 0) {
    if (type_name == nullptr || std::strcmp(type_name, "otaform::wire::Tick") != 0 ||
        filter_parameters.length() != 0 || filter_instance != nullptr) {
      return ReturnCode_t::RETCODE_BAD_PARAMETER;
    }
    filter_instance = new AgentTickFilter();
    return ReturnCode_t::RETCODE_OK;
  }
  const bool one = updating ? filter_parameters.length() == 1
                            : std::strcmp(filter_expression, kReceiverFilterExpression) == 0;
  const bool range =
      !updating && std::strcmp(filter_expression, kReceiverRangeFilterExpression) == 0;
  if (!updating && !one && !range) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  const int parameters = one ? 1 : 2;
  std::uint16_t first = 0;
  std::uint16_t last = 0;
  if (!filterable(type_name) || filter_parameters.length() != parameters ||
      !parse_receiver(filter_parameters[0], first) ||
      !parse_receiver(filter_parameters[parameters - 1], last) || first > last) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  if (updating && filter_instance == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  if (filter_instance != nullptr) {
    auto* receivers = dynamic_cast<ReceiverFilter*>(filter_instance);
    if (receivers == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;  // the Tick filter's
    receivers->set_receivers(first, last);
  } else {
    filter_instance = new ReceiverFilter(first, last, std::strcmp(type_name, kAggregateType) == 0);
  }
  return ReturnCode_t::RETCODE_OK;
}

ReturnCode_t ReceiverFilterFactory::delete_content_filter(const char* /*filter_class_name*/,
                                                          dds::IContentFilter* filter_instance) {
  // IContentFilter has no virtual destructor: delete each as what it was made.
  if (auto* ticks = dynamic_cast<AgentTickFilter*>(filter_instance)) {
    delete ticks;
  } else {
    delete static_cast<ReceiverFilter*>(filter_instance);
  }
  return ReturnCode_t::RETCODE_OK;
}

ReceiverFilterFactory& ReceiverFilterFactory::instance() {
  static ReceiverFilterFactory factory;
  return factory;
}

}  // namespace otaform::idl
