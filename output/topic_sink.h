#pragma once
/// Where a run's topics go live (output/live_server.h: the Foxglove WebSocket protocol). The run
/// loop calls it, instant by instant: an implementation never blocks on its readers and never
/// throws.

#include <string>
#include <vector>

#include "output/run_topics.h"

namespace otaform::output {

class TopicSink {
 public:
  virtual ~TopicSink() = default;
  /// Run `slug` begins: from now on messages are on `topics`' channels.
  virtual void begin_run(const std::string& slug, const RunTopics& topics) = 0;
  /// One instant's messages (RunTopics::encode).
  virtual void publish(std::vector<TopicMessage> messages) = 0;
};

}  // namespace otaform::output
