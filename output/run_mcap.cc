#include "output/run_mcap.h"

#include <algorithm>
#include <string>

namespace otaform::output {

RunMcap::RunMcap(const std::filesystem::path& path, const RunTopics& topics)
    : writer_(path, std::string("otaform ") + OTAFORM_VERSION) {
  const auto& channels = topics.channels();
  std::vector<std::optional<std::uint16_t>> schema_ids(topics.schemas().size());
  for (std::size_t s = 0; s < topics.schemas().size(); ++s) {
    const bool used = std::any_of(channels.begin(), channels.end(), [s](const TopicChannel& c) {
      return c.recorded && c.schema == s;
    });
    if (used) {
      schema_ids[s] =
          writer_.add_schema(topics.schemas()[s].name, kSchemaEncoding, topics.schemas()[s].data);
    }
  }
  for (const TopicChannel& c : channels) {
    channel_ids_.push_back(c.recorded ? std::optional(writer_.add_channel(
                                            *schema_ids[c.schema], c.topic, kMessageEncoding))
                                      : std::nullopt);
  }
  writer_.flush();
}

void RunMcap::record(const std::vector<TopicMessage>& messages) {
  for (const TopicMessage& m : messages) {
    if (const auto& id = channel_ids_.at(m.channel)) {
      writer_.write_message(*id, m.log_time_ns, m.data);
    }
  }
}

}  // namespace otaform::output
