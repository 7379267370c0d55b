#include "idl/receiver_filter.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

namespace otaform::idl {
namespace dds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

namespace {

/// Accepts the samples whose leading uint16 (the receiver) is in [first, last].
class ReceiverFilter final : public dds::IContentFilter {
 public:
  ReceiverFilter(std::uint16_t first, std::uint16_t last) : first_(first), last_(last) {}

  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo& /*sample_info*/,
                const GUID_t& /*reader_guid*/) const override {
    // Encapsulation header: {0x00, 0x00} big-endian CDR, {0x00, 0x01} little-endian CDR.
    constexpr std::uint32_t kHeader = 4;
    if (payload.data == nullptr || payload.length < kHeader + 2) return false;
    const std::uint8_t* at = payload.data + kHeader;
    const bool little = (payload.data[1] & 1U) != 0;
    const auto receiver =
        static_cast<std::uint16_t>(little ? at[0] | (at[1] << 8) : (at[0] << 8) | at[1]);
    return receiver >= first_ && receiver <= last_;
  }

  void set_receivers(std::uint16_t first, std::uint16_t last) {
    first_ = first;
    last_ = last;
  }

 private:
  std::uint16_t first_;
  std::uint16_t last_;
};

bool parse_receiver(const char* text, std::uint16_t& out) {
  if (text == nullptr || *text == '\0') return false;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*end != '\0' || value < 0 || value > 65535) return false;
  out = static_cast<std::uint16_t>(value);
  return true;
}

bool filterable(const char* type_name) {
  const std::string name = type_name == nullptr ? "" : type_name;
  return name == "otaform::wire::Aggregate" || name == "otaform::wire::LinkMessage";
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
    static_cast<ReceiverFilter*>(filter_instance)->set_receivers(first, last);
  } else {
    filter_instance = new ReceiverFilter(first, last);
  }
  return ReturnCode_t::RETCODE_OK;
}

ReturnCode_t ReceiverFilterFactory::delete_content_filter(const char* /*filter_class_name*/,
                                                          dds::IContentFilter* filter_instance) {
  delete static_cast<ReceiverFilter*>(filter_instance);
  return ReturnCode_t::RETCODE_OK;
}

ReceiverFilterFactory& ReceiverFilterFactory::instance() {
  static ReceiverFilterFactory factory;
  return factory;
}

}  // namespace otaform::idl
