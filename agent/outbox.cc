#include "agent/outbox.h"

#include <spdlog/spdlog.h>

#include <utility>

namespace otaform::agent {

void Outbox::send(idl::BroadcastMsg msg) {
  pending_broadcasts_.push_back(std::move(msg));
  if (!held_) write(broadcasts_, pending_broadcasts_, "broadcast");
}

void Outbox::send(idl::AgentReportMsg msg) {
  pending_reports_.push_back(std::move(msg));
  if (!held_) write(reports_, pending_reports_, "report");
}

void Outbox::flush() {
  held_ = false;
  write(broadcasts_, pending_broadcasts_, "broadcast");
  write(reports_, pending_reports_, "report");
}

template <class Msg>
void Outbox::write(idl::Writer<Msg>& writer, std::vector<Msg>& pending, const char* what) {
  for (const Msg& sample : idl::batched(std::move(pending))) {
    if (!writer.write(sample)) {
      spdlog::warn("agent {}{}: {} of run {} round {} failed", sample.agent,
                   sample.next.empty() ? "" : fmt::format(" and {} more", sample.next.size()), what,
                   sample.run, sample.round);
    }
  }
  pending.clear();
}

}  // namespace otaform::agent
