#pragma once
/// The content filters "receiver = %0" and "receiver >= %0 AND receiver <= %1" of the Aggregate
/// and Link topics, and the agents' filter of the Tick topic, evaluated straight on the
/// serialized sample. Internal to otaform_idl (Participant registers it and uses it for every
/// ReaderOptions::receiver).
///
/// Why not Fast DDS's built-in DDSSQL filter: it deserializes every sample into a DynamicData
/// once per filtered reader, n^2 deserializations per round for n agents. Measured with
/// bench/dds_roundtrip --fanout (one Broadcast answered by n Aggregates, n filtered readers):
/// n = 12: 5-12 ms per round with DDSSQL, 1.8-2 ms with this filter; n = 33: 54 ms against
/// 15-27 ms (a loaded 2-core machine). The receiver is the first member of both types, so it
/// sits right after the 4-byte encapsulation header: two bytes are all the filter reads (four
/// for an Aggregate, whose `last` follows: a sample for receivers receiver..last passes a reader
/// of receivers [%0, %1] when the two overlap). Fast DDS evaluates it on the writer side (the
/// channel), so each agent process is sent only what it hosts.

#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>

namespace otaform::idl {

/// Registered under this class name on every Participant (writer-side filtering needs the
/// writer's participant to know the class too).
inline constexpr const char* kReceiverFilterClass = "OTAFORM_RECEIVER";
/// The expressions the class accepts: one receiver (%0 = its id), or the receivers of a process
/// that hosts several agents (%0 <= receiver <= %1).
inline constexpr const char* kReceiverFilterExpression = "receiver = %0";
inline constexpr const char* kReceiverRangeFilterExpression = "receiver >= %0 AND receiver <= %1";
/// On the Tick topic, without parameters: the Ticks an agent acts on when it integrates its own
/// model (a run's start, its end, and every Tick of the deadline clock, which closes slots). In a
/// lockstep or paced run an agent's rounds go on Aggregates alone, so it is not woken for the
/// others (ReaderOptions::agent_ticks).
inline constexpr const char* kAgentTickFilterExpression =
    "round = 0 OR final = TRUE OR slot_deadline > 0";

class ReceiverFilterFactory : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  /// Accepts exactly kReceiverFilterExpression with one integer parameter 0..65535, or
  /// kReceiverRangeFilterExpression with two (FIRST <= LAST), on the Aggregate and LinkMessage
  /// types, and kAgentTickFilterExpression without parameters on the Tick type;
  /// RETCODE_BAD_PARAMETER otherwise.
  ReturnCode_t create_content_filter(
      const char* filter_class_name, const char* type_name,
      const eprosima::fastdds::dds::TopicDataType* data_type, const char* filter_expression,
      const ParameterSeq& filter_parameters,
      eprosima::fastdds::dds::IContentFilter*& filter_instance) override;

  ReturnCode_t delete_content_filter(
      const char* filter_class_name,
      eprosima::fastdds::dds::IContentFilter* filter_instance) override;

  /// One factory serves every participant of the process.
  static ReceiverFilterFactory& instance();
};

}  // namespace otaform::idl
