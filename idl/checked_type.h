#pragma once
/// The TopicDataType of a generated wire type with a deserialize that never throws. INTERNAL to
/// otaform_idl (includes the fastddsgen output), used through WireTraits (idl/convert.h).
///
/// Why: the generated deserialize catches only Fast CDR's NotEnoughMemoryException, but Fast CDR
/// also throws BadParamException, e.g. for a boolean byte other than 0 or 1 or an unknown
/// encapsulation. Fast DDS calls deserialize inside DataReader::take_next_sample (in our
/// listeners, on its threads) and, for keyed topics without a key hash, when the sample arrives:
/// one malformed sample from anyone on the domain would end the process (std::terminate). Here
/// such a sample does not deserialize (false), and Fast DDS drops it.
///
/// Nor does a sample beyond its IDL bounds: Fast CDR reads a bounded sequence of any length
/// (`sequence<double, 8>` with 9 values deserializes), so after a successful deserialize the
/// sample must pass within_bounds(), found by argument-dependent lookup in the wire types'
/// namespace (idl/convert.h).

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace otaform::idl {

template <class Generated>
class CheckedType final : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data) &&
             within_bounds(*static_cast<const typename Generated::type*>(data));
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace otaform::idl
