#pragma once
/// Turns the reports of one run into output::InstantRecords, in order of k, apart from DDS: the
/// orchestrator's round loop hands it every report that passed idl/validate.h and records what
/// it gives back.
///
/// Instant k < K is complete with AgentReport(k) of every agent (p_i,k, th_i,k), ChannelReport(k)
/// (H_k, active links, hull excess, channel events, injections) and AgentReport(k+1) of every
/// agent, which carries r_i,k+, the reference held over (t_k, t_{k+1}]. The final instant K is
/// complete with AgentReport(K) of every agent (no round follows it).
///
/// Slot outcomes: ChannelReport(k) names the transmitters that missed round k's slot and the
/// receivers the timeline holds; AgentReport(k+1).held says that agent held its reference because
/// round k's aggregate came too late (deadline clock). The record counts them, and those the
/// run's own timeline did not already hold come out as a ChannelEvent {round k, late, held}:
/// with it in the timeline, the simulator replays the round (DIR/scenario.json).
///
/// Departures (--on-fault continue): a ChannelReport that names an agent the channel took out of
/// the run (no broadcast for the agent lease) makes every later instant complete without that
/// agent's reports: what it did report is recorded, else its last recorded sample. One that names
/// it back (its broadcast came in time again: a join with the state it rejoined with) makes the
/// instants from that round on wait for its reports again.

#include <chrono>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "core/schedule.h"
#include "idl/messages.h"
#include "idl/validate.h"
#include "output/run_record.h"

namespace otaform::orchestrator {

/// An instant ready to record, with the injections (otaform inject) that took effect in it.
struct AssembledInstant {
  output::InstantRecord record;
  /// ChannelReport(k).injected, each entry with applied_round = k and applied_t = t_k added.
  nlohmann::json injections = nlohmann::json::array();
  /// ChannelReport(k).injected when it is not a JSON array (then left out), else empty.
  std::string unreadable_injections;
  /// The slot outcomes of round k that the run's timeline does not hold (late, held).
  std::optional<core::ChannelEvent> observed;
};

class InstantAssembler {
 public:
  using Clock = std::chrono::steady_clock;

  /// What add() did with a report.
  enum class Added {
    kNew,        ///< kept for its instant
    kDuplicate,  ///< that agent's (or the channel's) report of that round is already in
    kIgnored,    ///< another run, a round out of 0..K (0..K-1 for the channel), one already
                 ///< recorded, or an agent id out of 0..n-1
  };

  /// Run `run` of a scenario; `spec` and `schedule` (K = schedule.rounds()) must outlive this.
  InstantAssembler(const core::RunSpec& spec, std::uint32_t run, const core::Schedule& schedule);

  /// Tick(k) went out at `at`: round k's latency runs from there to ChannelReport(k).
  void tick_sent(int k, Clock::time_point at);
  Added add(const idl::AgentReportMsg& report);
  /// `at`: when it arrived (InstantRecord::latency_ms = at - tick_sent(k)).
  Added add(const idl::ChannelReportMsg& report, Clock::time_point at);

  /// The next complete instant, once: instants come out in order of k, 0..K.
  std::optional<AssembledInstant> pop_ready();

  /// The instant to record next (K + 1 once done()).
  int next_instant() const { return next_; }
  bool done() const { return next_ > rounds_; }
  /// What next_instant() waits for, first things first: "no AgentReport(5) from agent-1,
  /// agent-3"; when every AgentReport(5) is in, "no ChannelReport(5) (...)"; then "no
  /// AgentReport(6) from agent-2 (...)". Empty once done().
  std::string missing() const;
  /// Every injection of the instants popped so far (summary.json `injections` of the run).
  const nlohmann::json& injections() const { return injections_; }
  /// Every AssembledInstant::observed so far, in order of round.
  const std::vector<core::ChannelEvent>& observed() const { return observed_; }
  /// The agents that left the run (the channel's lease, --on-fault continue), as the
  /// ChannelReports named them: [{round, t, agent, cause}] (summary.json `departures`).
  const nlohmann::json& departures() const { return departures_; }
  /// The agents the channel took back into the run, as the ChannelReports named them: [{round,
  /// t, agent, cause}] (summary.json `returns`).
  const nlohmann::json& returns() const { return returns_; }
  /// Every entry of every ChannelReport(k).injected taken in so far, in order of k: the timeline
  /// events of the channel service (what a channel service that takes over needs).
  const nlohmann::json& reported_events() const { return reported_events_; }
  /// The first round whose ChannelReport has not come (rounds() once all have).
  int first_unreported_round() const;
  /// Whether agent i has left the run and is not back (as of the latest ChannelReport).
  bool departed(int i) const {
    const auto a = static_cast<std::size_t>(i);
    return departed_at_.at(a) >= 0 && back_from_.at(a) < departed_at_.at(a);
  }

 private:
  struct Pending {
    std::vector<std::optional<idl::AgentReportMsg>> reports;  ///< AgentReport(k) per agent
    int received = 0;
    std::optional<idl::ChannelReportMsg> channel;  ///< ChannelReport(k)
    std::optional<Clock::time_point> tick_sent;
    double latency_ms = -1.0;
  };

  Pending& pending(int k);
  bool agents_complete(int k) const;
  /// "agent-1, agent-3" for the agents whose AgentReport(k) is not in.
  std::string agents_missing(int k) const;
  AssembledInstant assemble(int k);
  /// The departures and returns a ChannelReport names (injected entries of issuer "channel" with
  /// a leave or a join).
  void note_departures(const idl::ChannelReportMsg& report);
  /// Whether instant k goes without agent i's reports: it left before and is not back by k.
  bool away(std::size_t i, int k) const {
    return departed_at_[i] >= 0 && !(back_from_[i] >= departed_at_[i] && k >= back_from_[i]);
  }
  /// The late and held agents of round k into out.record, and what of them is new into
  /// out.observed (and observed_).
  void add_slot_outcomes(int k, const idl::ChannelReportMsg& channel, const Pending& next,
                         AssembledInstant& out);

  const core::RunSpec& spec_;
  std::uint32_t run_;
  const core::Schedule& schedule_;
  int n_;
  int rounds_;
  int next_ = 0;
  std::map<int, Pending> pending_;
  nlohmann::json injections_ = nlohmann::json::array();
  std::vector<core::ChannelEvent> observed_;
  /// Per agent: the round from which it left the run (-1: it has not).
  std::vector<int> departed_at_;
  /// Per agent: the round from which it is back after its latest departure (-1: it is not).
  std::vector<int> back_from_;
  nlohmann::json departures_ = nlohmann::json::array();
  nlohmann::json returns_ = nlohmann::json::array();
  nlohmann::json reported_events_ = nlohmann::json::array();
  /// Per agent, its sample of the last instant recorded (its initial state before the first):
  /// what an agent that left and sends no more reports keeps.
  std::vector<output::AgentSample> last_sample_;
};

/// A report as the round loop takes it in: validated (idl/validate.h), then added.
struct ReportIntake {
  std::optional<std::string> rejected;  ///< why it was rejected (then not added)
  std::optional<int> completes;         ///< k, when it is a new ChannelReport(k)
};
ReportIntake take_report(const idl::AgentReportMsg& m, InstantAssembler& assembler,
                         const idl::ReceiveContext& context, InstantAssembler::Clock::time_point);
ReportIntake take_report(const idl::ChannelReportMsg& m, InstantAssembler& assembler,
                         const idl::ReceiveContext& context,
                         InstantAssembler::Clock::time_point now);

}  // namespace otaform::orchestrator
