#pragma once
/// Notices that a deployment's orchestrator is gone without a word: its Tick writer was matched
/// and no longer is, while no "shutdown" or "abort" came (it crashed, was killed, or its host
/// dropped off the network; Fast DDS notices a vanished participant when its lease, 20 s by
/// default, expires). Agents and the channel service then stop with kExitOrphaned instead of
/// waiting for ticks forever.

#include "idl/messages.h"
#include "idl/reader.h"

namespace otaform::runtime {

class OrchestratorWatch {
 public:
  explicit OrchestratorWatch(const idl::Reader<idl::TickMsg>& ticks) : ticks_(&ticks) {}

  /// True once a Tick writer has been matched and none is now. Cheap: call it every loop.
  bool lost() {
    const int writers = ticks_->matched_writers();
    if (writers > 0) seen_ = true;
    return seen_ && writers == 0;
  }

 private:
  const idl::Reader<idl::TickMsg>* ticks_;
  bool seen_ = false;
};

}  // namespace otaform::runtime
