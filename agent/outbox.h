#pragma once
/// What the agents of one process write on the round-loop topics, one sample for several of
/// them. While the process hands one event of its inbox to its agents (AgentHost::dispatch),
/// their broadcasts and reports are held; flush() then writes one Broadcast and one AgentReport
/// sample per run and round for all of them (idl::BroadcastMsg::next), the broadcasts first:
/// they are on the round's critical path. Outside a hold every message goes out at once.
///
/// In lockstep the Aggregate sample of a process's receivers (or the Tick of a run's start)
/// makes each of its agents broadcast and report the same round, so a process of K agents
/// writes 2 samples a round instead of 2 K: at n = 100 and K = 25, 8 instead of 200
/// (bench/README.md).

#include <vector>

#include "idl/messages.h"
#include "idl/writer.h"

namespace otaform::agent {

class Outbox {
 public:
  /// The process's writers; they must outlive the outbox (AgentHost makes a new one each time
  /// it joins as a new participant).
  Outbox(idl::Writer<idl::BroadcastMsg>& broadcasts, idl::Writer<idl::AgentReportMsg>& reports)
      : broadcasts_(broadcasts), reports_(reports) {}

  void send(idl::BroadcastMsg msg);
  void send(idl::AgentReportMsg msg);

  /// Holds what is sent until flush().
  void hold() { held_ = true; }
  /// Writes what was held (a failed write is logged, naming the agents) and stops holding.
  void flush();

 private:
  template <class Msg>
  void write(idl::Writer<Msg>& writer, std::vector<Msg>& pending, const char* what);

  idl::Writer<idl::BroadcastMsg>& broadcasts_;
  idl::Writer<idl::AgentReportMsg>& reports_;
  bool held_ = false;
  std::vector<idl::BroadcastMsg> pending_broadcasts_;
  std::vector<idl::AgentReportMsg> pending_reports_;
};

}  // namespace otaform::agent
