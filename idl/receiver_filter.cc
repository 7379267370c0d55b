#include "idl/receiver_filter.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

namespace otaform::idl {
namespace dds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

namespace {

/// Accepts the samples whose leading uint16 (the receiver) equals `receiver`.
class ReceiverFilter final : public dds::IContentFilter {
 public:
  explicit ReceiverFilter(std::uint16_t receiver) : receiver_(receiver) {}

  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo& /*sample_info*/,
                const GUID_t& /*reader_guid*/) const override {
    // Encapsulation header: {0x00, 0x00} big-endian CDR, {0x00, 0x01} little-endian CDR.
    constexpr std::uint32_t kHeader = 4;
    if (payload.data == nullptr || payload.length < kHeader + 2) return false;
    const std::uint8_t* at = payload.data + kHeader;
    const bool little = (payload.data[1] & 1U) != 0;
    const auto receiver =
        static_cast<std::uint16_t>(little ? at[0] | (at[1] << 8) : (at[0] << 8) | at[1]);
    return receiver == receiver_;
  }

  void set_receiver(std::uint16_t receiver) { receiver_ = receiver; }

 private:
  std::uint16_t receiver_;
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
  if (!updating && std::strcmp(filter_expression, kReceiverFilterExpression) != 0) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  std::uint16_t receiver = 0;
  if (!filterable(type_name) || filter_parameters.length() != 1 ||
      !parse_receiver(filter_parameters[0], receiver)) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  if (updating && filter_instance == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  if (filter_instance != nullptr) {
    static_cast<ReceiverFilter*>(filter_instance)->set_receiver(receiver);
  } else {
    filter_instance = new ReceiverFilter(receiver);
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
