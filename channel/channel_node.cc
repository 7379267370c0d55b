#include "channel/channel_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "config/scenario_document.h"
#include "core/backoff.h"
#include "core/dynamics_factory.h"
#include "core/overloaded.h"
#include "core/schedule.h"
#include "runtime/agent_readers.h"
#include "runtime/rejoin.h"
#include "runtime/secured_join.h"

namespace otaform::channel {
namespace {

/// What it keeps of what came before the answer: the topics' histories (8 rounds of broadcasts
/// per agent, 16 ticks) and then some.
constexpr std::size_t kKeptBeforeRestore = 1 << 16;

/// How long a rejoining channel service waits for every agent's process before it goes on
/// without those it has not found (ChannelNode::run).
constexpr std::chrono::seconds kRejoinAgentsWait{3};

}  // namespace

ChannelNode::ChannelNode(const runtime::ProcessOptions& options, bool rejoin)
    : scenario_(options.load()), base_dir_(std::filesystem::path(options.scenario).parent_path()) {
  participant_options_ = options.participant(scenario_, "channel", idl::kRoleChannel, -1);
  // In place of a killed process: not its participant id, whose ports the others still hold.
  participant_options_.fresh_participant_id = rejoin;
  // The lost service may still be on the domain (its participant lease has not run out): the
  // orchestrator, not the name, decides whether this one takes its place.
  if (rejoin) rejoin_nonce_ = runtime::rejoin_nonce();
  join();
  open_door();
}

void ChannelNode::open_door() {
  const idl::Transport transport = *node_->options().transport;
  if (idl::late_joiner_transport(transport) == transport) return;
  idl::ParticipantOptions door = node_->options();
  door.transport = idl::late_joiner_transport(transport);
  door.fresh_participant_id = false;
  door.announcement_period = idl::kDoorAnnouncement;  // a lost answer is made up for at once
  try {
    door_ = std::make_unique<idl::Participant>(door);
    door_ack_writer_ = &door_->create_writer<idl::ChannelCommandAckMsg>();
    door_->create_reader<idl::ChannelCommandMsg>(
        [this](const idl::ChannelCommandMsg& m) { inbox_.push(m); });
  } catch (const std::exception& e) {
    door_ack_writer_ = nullptr;
    door_.reset();
    spdlog::warn(
        "channel: no door for late joiners on {} ({}): otaform inject cannot reach this "
        "deployment",
        idl::transport_name(*door.transport), e.what());
  }
}

void ChannelNode::join() {
  node_.reset();  // the participant of an attempt that did not match leaves first
  node_ = std::make_unique<idl::Participant>(participant_options_);
  aggregate_writer_ = &node_->create_writer<idl::AggregateMsg>();
  link_writer_ = &node_->create_writer<idl::LinkMsg>();
  report_writer_ = &node_->create_writer<idl::ChannelReportMsg>();
  ack_writer_ = &node_->create_writer<idl::ChannelCommandAckMsg>();
  runtime::follow_clock<idl::ChannelRestoreMsg>(*node_, lifecycle_, rejoin_nonce_.has_value(),
                                                [this](const auto& m) { inbox_.push(m); });
  // A sample of several agents' broadcasts (one agent process's) is taken apart here: each is
  // then checked and counted as a broadcast of one agent.
  runtime::read_agents<idl::BroadcastMsg>(
      *node_, core::max_agents(scenario_),
      [this](const idl::BroadcastMsg& m) { inbox_.push_all(idl::entries_of(m)); }, impostors_);
  node_->create_reader<idl::ChannelCommandMsg>(
      [this](const idl::ChannelCommandMsg& m) { inbox_.push(m); });
  node_->create_reader<idl::ControlMsg>(
      [this](const idl::ControlMsg& m) { lifecycle_.on_control(m); });
  node_->publish_status("starting");
}

int ChannelNode::run() {
  const auto n = static_cast<std::size_t>(core::max_agents(scenario_));
  const bool node_to_node = core::any_node_to_node(scenario_);
  // Ready once every receiver reads its aggregates (or link messages) and the orchestrator the
  // reports; until then a sample could be lost on a volatile topic. An agent process reads the
  // receivers it hosts with one reader per range of them.
  std::optional<int> readers;
  // A channel service that rejoins waits for every agent's process as a first one does, but not
  // for ever: an agent killed while no channel service ran has none (and a replacement of it is
  // not taken back before the channel has taken it out). After kRejoinAgentsWait it goes on with
  // the agent processes there are; the agent lease takes the missing agents out of the run.
  const auto waiting_since = Clock::now();
  auto matched = [&] {
    const bool without_some =
        rejoin_nonce_.has_value() && Clock::now() - waiting_since >= kRejoinAgentsWait;
    const auto ranges = runtime::receiver_ranges(node_->identity(), node_->peers(),
                                                 static_cast<int>(n), !without_some);
    readers = ranges ? std::optional<int>(static_cast<int>(ranges->size())) : std::nullopt;
    if (ranges) aggregate_groups_ = runtime::aggregate_samples(*ranges, static_cast<int>(n));
    // Both sides of each match (idl::Participant::matched_writers says why): the broadcast
    // readers know every agent process's writer, the Tick and Control readers the
    // orchestrator's.
    const auto agent_processes =
        static_cast<int>(runtime::agent_processes(node_->identity(), node_->peers()));
    return readers && aggregate_writer_->matched_readers() >= *readers &&
           (!node_to_node || link_writer_->matched_readers() >= *readers) &&
           report_writer_->matched_readers() >= 1 &&
           node_->matched_writers(idl::Topic::kBroadcast) >= agent_processes &&
           node_->matched_writers(idl::Topic::kTick) >= 1 &&
           node_->matched_writers(idl::Topic::kControl) >= 1;
  };
  // A second channel service of this deployment steps back (as agents do: AgentHost::run).
  runtime::SecuredJoin attempts(node_->secure(), "channel");
  core::Backoff backoff;
  while (!matched()) {
    if (lifecycle_.stopping()) return lifecycle_.exit_code();
    if (lifecycle_.name_taken()) return runtime::kExitRefused;
    if (attempts.due(report_writer_->matched_readers() == 0
                         ? std::string("the orchestrator")
                         : "every agent (" + std::to_string(aggregate_writer_->matched_readers()) +
                               " of " + std::to_string(readers.value_or(static_cast<int>(n))) +
                               (readers.value_or(static_cast<int>(n)) == static_cast<int>(n)
                                    ? " are)"
                                    : " receiver readers are)"))) {
      join();
      backoff.reset();
    }
    backoff.pause();
  }
  if (lifecycle_.name_taken()) return runtime::kExitRefused;
  if (rejoin_nonce_ &&
      !runtime::receiver_ranges(node_->identity(), node_->peers(), static_cast<int>(n))) {
    spdlog::warn(
        "channel: some agents have no process after {} s; rejoining without them (the agent "
        "lease takes them out of the run)",
        std::chrono::duration<double>(kRejoinAgentsWait).count());
  }
  const auto handle = [this](const Event& event) {
    std::visit(core::Overloaded{
                   [this](const idl::TickMsg& m) { on_tick(m); },
                   [this](const idl::BroadcastMsg& m) { on_broadcast(m); },
                   [this](const idl::ChannelCommandMsg& m) { on_command(m); },
                   [](const idl::ChannelRestoreMsg&) {},  // answered already (or not ours)
               },
               event);
  };
  if (rejoin_nonce_) {
    bool took_over = false;
    const auto take = [&](Event event) {
      if (const auto* restore = std::get_if<idl::ChannelRestoreMsg>(&event)) {
        if (restore->nonce == *rejoin_nonce_) took_over = on_restore(*restore);
      } else if (before_restore_.size() < kKeptBeforeRestore) {
        before_restore_.push_back(std::move(event));
      }
    };
    const std::string detail = runtime::rejoin_detail(*rejoin_nonce_);
    if (const auto code = runtime::await_rejoin_answer(
            *node_, lifecycle_, inbox_, "channel",
            [&] { node_->publish_status("rejoining", detail); }, take,
            [this] { return !rejoin_nonce_; })) {
      return *code;
    }
    if (!took_over) return runtime::kExitRefused;
    node_->publish_status("ready", nlohmann::json{{"rejoined", current_.round}}.dump());
    // The histories of the topics: what is of the round taken over or later, in order.
    std::vector<Event> kept;
    kept.swap(before_restore_);
    for (const Event& event : kept) {
      const auto* tick = std::get_if<idl::TickMsg>(&event);
      const auto* broadcast = std::get_if<idl::BroadcastMsg>(&event);
      if ((tick && idl::round_of(*tick) < current_) ||
          (broadcast && idl::round_of(*broadcast) < current_)) {
        continue;
      }
      handle(event);
    }
  } else {
    node_->publish_status("ready");
    spdlog::info("channel ready on domain {}", node_->domain());
  }
  lifecycle_.serve(inbox_, handle, [this] {
    // The loop comes by at least every 100 ms; a longer gap means this process was stopped
    // or starved, and the agents' silence over it is not theirs (the agent lease).
    const auto now = Clock::now();
    if (now - last_wake_ > std::chrono::milliseconds(250)) {
      leases_.forgive_gap(last_wake_, now);
    }
    last_wake_ = now;
    advance();  // a slot whose deadline has passed closes
    return next_close();
  });
  if (lifecycle_.exit_code() == runtime::kExitRefused) return runtime::kExitRefused;
  node_->publish_status("done", runtime::sent_traffic_json(node_->traffic()).dump());
  spdlog::info("channel exits ({} messages rejected); {} broadcasts came after their slot closed",
               rejected_ + impostors_.load(), late_arrivals_);
  if (lifecycle_.exit_code() == runtime::kExitOk) {
    runtime::arm_teardown_guard();
    node_->await_acknowledgments(runtime::kLeaveAcknowledgmentBudget);
  }
  return lifecycle_.exit_code();
}

const core::Schedule& ChannelNode::schedule_of(std::uint32_t run) {
  if (!schedule_ || schedule_run_ != run) {
    const core::RunSpec& spec = scenario_.runs[run];
    schedule_ = std::make_unique<core::Schedule>(spec.timing, spec.seed);
    schedule_run_ = run;
  }
  return *schedule_;
}

ChannelNode::PendingRound& ChannelNode::pending(idl::RoundId id) {
  auto [it, fresh] = pending_.try_emplace({id.run, id.round});
  if (fresh) it->second.broadcasts.resize(scenario_.runs[id.run].agents.size());
  return it->second;
}

void ChannelNode::on_tick(const idl::TickMsg& tick) {
  if (auto why = idl::reject_reason(tick, {1, current_, -1})) {
    ++rejected_;
    spdlog::warn("channel: rejected tick: {}", *why);
    return;
  }
  if (tick.run >= scenario_.runs.size()) {
    ++rejected_;
    spdlog::warn("channel: tick of run {}, the scenario has {} runs", tick.run,
                 scenario_.runs.size());
    return;
  }
  if (const int rounds = schedule_of(tick.run).rounds();
      tick.round > static_cast<std::uint32_t>(rounds)) {
    ++rejected_;
    spdlog::warn("channel: tick of run {} round {}, the run has {} rounds", tick.run, tick.round,
                 rounds);
    return;
  }
  if (tick.slot_deadline > 0.0) {
    close_skipped(idl::round_of(tick), tick.slot_deadline);
    advance();
  }
  if (tick.round == 0 && current_ < idl::RoundId{tick.run, 0}) current_ = {tick.run, 0};
  if (tick.slot_deadline <= 0.0 && too_far_ahead(idl::round_of(tick), "tick")) return;
  PendingRound& round = pending(idl::round_of(tick));
  if (round.tick) {
    ++rejected_;
    spdlog::warn("channel: duplicate tick of run {} round {}", tick.run, tick.round);
    return;
  }
  round.tick = tick;
  deadline_ = tick.slot_deadline > 0.0;
  if (deadline_) {
    round.closes_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(tick.slot_deadline));
  }
  if (!latest_tick_ || *latest_tick_ < idl::round_of(tick)) latest_tick_ = idl::round_of(tick);
  advance();
}

void ChannelNode::on_broadcast(const idl::BroadcastMsg& msg) {
  if (msg.run >= scenario_.runs.size()) {
    ++rejected_;
    spdlog::warn("channel: broadcast of run {}, the scenario has {} runs", msg.run,
                 scenario_.runs.size());
    return;
  }
  const core::RunSpec& run = scenario_.runs[msg.run];
  const int n = static_cast<int>(run.agents.size());
  // With a radio the slots carry powers within its budget P.
  const double power = run.channel.radio ? run.channel.radio->power : 0.0;
  if (auto why = idl::reject_reason(msg, {n, {}, -1, power})) {
    ++rejected_;
    spdlog::warn("channel: rejected broadcast: {}", *why);
    return;
  }
  if (idl::round_of(msg) < current_) {
    // Its round has been run: after its slot closed (deadline clock), or a stale sample.
    if (deadline_) {
      ++late_arrivals_;
      if (round_run_ && *round_run_ == msg.run) {
        leases_.heard(static_cast<std::size_t>(msg.agent), Clock::now());  // late, not gone
      }
      spdlog::debug("channel: broadcast of agent {} in run {} round {} came after its slot closed",
                    msg.agent, msg.run, msg.round);
      return;
    }
    ++rejected_;
    spdlog::warn("channel: rejected broadcast: {}",
                 *idl::reject_reason(msg, {n, current_, -1, power}));
    return;
  }
  if (too_far_ahead(idl::round_of(msg), "broadcast")) return;
  const auto agent = static_cast<std::size_t>(msg.agent);
  if (round_run_ && *round_run_ == msg.run && leases_.away(agent)) {
    if (static_cast<int>(msg.round) < leases_.departed_from(agent)) return;  // before it left
    take_back(msg);
    if (leases_.away(agent)) return;
  }
  PendingRound& round = pending(idl::round_of(msg));
  auto& slot = round.broadcasts[agent];
  if (slot && slot->slots == msg.slots && slot->state.size() == msg.state.size() &&
      slot->state == msg.state) {
    // The same broadcast again: a rejoining process resends what its lost one had sent.
    spdlog::debug("channel: broadcast of agent {} in run {} round {} again", msg.agent, msg.run,
                  msg.round);
    return;
  }
  if (slot) {
    ++rejected_;
    spdlog::warn("channel: duplicate broadcast of agent {} in run {} round {}", msg.agent, msg.run,
                 msg.round);
    return;
  }
  slot = msg;
  ++round.received;
  if (round_run_ && *round_run_ == msg.run) leases_.heard(agent, Clock::now());
  advance();
}

void ChannelNode::close_skipped(idl::RoundId next, double slot_deadline) {
  if (!(current_ < next) || current_.run >= scenario_.runs.size()) return;
  const std::uint32_t run = current_.run;
  const core::Schedule& schedule = schedule_of(run);
  const auto rounds = static_cast<std::uint32_t>(schedule.rounds());
  // This run's rounds before `next`; when `next` is of a later run, all of them, the final too.
  const std::uint32_t end = next.run == run ? next.round : rounds + 1;
  for (std::uint32_t r = current_.round; r < end; ++r) {
    PendingRound& skipped = pending({run, r});
    if (skipped.tick) continue;
    skipped.tick = idl::scheduled_tick(run, r, schedule, slot_deadline);
    skipped.closes_at = Clock::now();
  }
}

bool ChannelNode::too_far_ahead(idl::RoundId id, const char* what) {
  const std::uint32_t lookahead = deadline_ ? kDeadlineLookahead : kLookahead;
  if (!beyond_lookahead(id, current_, lookahead)) return false;
  ++rejected_;
  spdlog::warn("channel: rejected {} of run {} round {}: expected run {} round {}..{}", what,
               id.run, id.round, current_.run, current_.round, current_.round + lookahead);
  return true;
}

void ChannelNode::on_command(const idl::ChannelCommandMsg& msg) {
  const CommandAnswers::Key key{msg.issuer, msg.seq};
  const idl::ChannelCommandAckMsg* answer = answers_.find(key);
  if (answer == nullptr) {
    answer = &answers_.remember(key, apply_command(msg));
  } else {
    spdlog::info("channel: command {} #{} again: answered as before", msg.issuer, msg.seq);
  }
  ack_writer_->write(*answer);
  if (door_ack_writer_ != nullptr) door_ack_writer_->write(*answer);
}

idl::ChannelCommandAckMsg ChannelNode::apply_command(const idl::ChannelCommandMsg& msg) {
  const std::size_t accepted =
      current_.run < scenario_.runs.size() ? injections_[current_.run].size() : 0;
  CommandDecision decision = decide_command(msg, scenario_, current_, accepted, base_dir_);
  const idl::ChannelCommandAckMsg& ack = decision.ack;
  if (!decision.injection) {
    spdlog::warn("channel: refused command {} #{}: {}", msg.issuer, msg.seq, ack.reason);
    return ack;
  }
  injections_[current_.run].push_back(std::move(*decision.injection));
  // The model of the run in progress is rebuilt with the event in its timeline; the rounds
  // before event.round draw exactly what they drew (the model is a function of the round).
  if (round_run_ && *round_run_ == current_.run) start_run(current_.run);
  spdlog::info("channel: command {} #{} accepted: {} from run {} round {} (t = {})", msg.issuer,
               msg.seq, ack.event, ack.run, ack.applied_round, ack.applied_t);
  return ack;
}

bool ChannelNode::on_restore(const idl::ChannelRestoreMsg& msg) {
  rejoin_nonce_.reset();
  if (!msg.accepted) {
    spdlog::error("channel: the orchestrator refused the rejoin: {}", msg.reason);
    return false;
  }
  Takeover takeover = take_over(msg, scenario_, base_dir_);
  if (!takeover.error.empty()) {
    spdlog::error("channel: rejected the orchestrator's restore: {}", takeover.error);
    return false;
  }
  const core::RunSpec& spec = scenario_.runs[msg.run];
  injections_[msg.run] = std::move(takeover.injections);
  current_ = {msg.run, msg.round};
  start_run(msg.run);
  // The channel's own events say who is out of the run and who came back; the injections'
  // (issuer, seq) are answered as before if their command comes again.
  own_events_ += takeover.own_events;
  for (const auto& [agent, from] : takeover.departures) leases_.restore_departure(agent, from);
  for (const auto& [agent, from] : takeover.returns) leases_.restore_return(agent, from);
  for (const idl::ChannelCommandAckMsg& ack : takeover.answers) {
    answers_.remember({ack.issuer, ack.seq}, ack);
  }
  spdlog::warn(
      "channel takes over run {} ({}) at round {} with {} timeline events of the lost "
      "channel service",
      msg.run, spec.slug, msg.round, injections_[msg.run].size());
  return true;
}

void ChannelNode::start_run(std::uint32_t run) {
  const core::RunSpec& spec = scenario_.runs[run];
  if (!round_run_ || *round_run_ != run) {
    round_ = std::make_unique<core::ChannelRound>(spec);
    round_run_ = run;
    leases_.reset(spec.agents.size(), Clock::now());
    spdlog::debug("channel: run {} ({}) starts", run, spec.slug);
  }
  if (injections_[run].empty()) return;
  core::ChannelSpec channel = spec.channel;  // the run's timeline, every injection added
  for (const Injection& injection : injections_[run]) channel.timeline.push_back(injection.event);
  round_->reset(channel);
}

void ChannelNode::record_own_event(std::uint32_t run, const core::ChannelEvent& event,
                                   std::size_t agent, const std::string& cause) {
  injections_[run].push_back({event,
                              {{"issuer", "channel"},
                               {"seq", ++own_events_},
                               {"cause", cause},
                               {"agent", agent},
                               {"event", config::event_document(event)}}});
}

void ChannelNode::depart_silent(const idl::TickMsg& tick) {
  const core::RunSpec& spec = scenario_.runs[tick.run];
  const auto next = static_cast<int>(tick.round) + 1;
  if (next >= schedule_of(tick.run).rounds()) return;  // no round left to leave from
  const auto departures = leases_.expire(tick.agent_lease, next, Clock::now());
  for (const AgentLeases::Departure& departure : departures) {
    const LeaseEvent left = departure_event(departure, tick.agent_lease);
    record_own_event(tick.run, left.event, departure.agent, left.cause);
    spdlog::warn("channel: agent {} leaves run {} ({}) from round {}: {}", departure.agent,
                 tick.run, spec.slug, departure.from, left.cause);
  }
  if (!departures.empty()) start_run(tick.run);  // its model, with the departures in its timeline
}

void ChannelNode::take_back(const idl::BroadcastMsg& msg) {
  const core::RunSpec& spec = scenario_.runs[msg.run];
  const auto agent = static_cast<std::size_t>(msg.agent);
  const int dim = core::make_tracking_system(spec.agents[agent].dynamics)->state_dim();
  if (msg.state.size() != dim) {
    ++rejected_;
    spdlog::warn(
        "channel: agent {} stays out of run {}: its broadcast of round {} carries {} "
        "state values, expected {}",
        msg.agent, msg.run, msg.round, msg.state.size(), dim);
    return;
  }
  const int departed_from = leases_.departed_from(agent);
  const double away_s = leases_.take_back(agent, static_cast<int>(msg.round), Clock::now());
  const LeaseEvent back =
      return_event(msg.agent, msg.round, msg.state, msg.reference, away_s, departed_from);
  record_own_event(msg.run, back.event, agent, back.cause);
  spdlog::warn("channel: agent {} is back in run {} ({}) from round {}", msg.agent, msg.run,
               spec.slug, msg.round);
  start_run(msg.run);  // its model, with the return in its timeline
}

bool ChannelNode::closed(const PendingRound& round, Clock::time_point now) const {
  if (!round.tick) return false;
  const bool leased = round_run_ && *round_run_ == round.tick->run;  // else no one has left yet
  const int awaited =
      leased ? leases_.awaited(static_cast<int>(round.tick->round),
                               [&round](std::size_t j) { return round.broadcasts[j].has_value(); })
             : static_cast<int>(round.broadcasts.size());
  const bool later_tick = latest_tick_ && idl::round_of(*round.tick) < *latest_tick_;
  return slot_closed(round.received, awaited, round.closes_at, later_tick, now);
}

std::optional<ChannelNode::Clock::time_point> ChannelNode::next_close() const {
  const auto it = pending_.find({current_.run, current_.round});
  if (it == pending_.end() || !it->second.tick) return std::nullopt;
  return it->second.closes_at;
}

void ChannelNode::advance() {
  for (;;) {
    auto it = pending_.find({current_.run, current_.round});
    if (it == pending_.end()) return;
    PendingRound& round = it->second;
    if (!closed(round, Clock::now())) return;
    const idl::TickMsg tick = *round.tick;
    if (!round_run_ || *round_run_ != tick.run) start_run(tick.run);
    if (tick.final) {
      nlohmann::json detail = {{"run", tick.run},
                               {"traffic", runtime::sent_traffic_json(node_->traffic())}};
      node_->publish_status("run-done", detail.dump());
      pending_.erase(it);
      current_ = {tick.run + 1, 0};
      continue;
    }
    if (tick.agent_lease > 0.0) depart_silent(tick);
    superpose_round(tick, round);
    pending_.erase(it);
    current_ = {tick.run, tick.round + 1};
  }
}

void ChannelNode::superpose_round(const idl::TickMsg& tick, const PendingRound& round) {
  const int n = static_cast<int>(round.broadcasts.size());
  round_->run(static_cast<int>(tick.round), round_input(round.broadcasts), outcome_);
  if (round_->spec().protocol == core::Protocol::kNodeToNode) {
    for (const idl::LinkMsg& m : link_messages(tick, outcome_, n)) link_writer_->write(m);
  } else {
    // One sample for every receiver while the readers are few enough to take it whole
    // (runtime::aggregate_samples), else one per group of receivers that one agent process
    // hosts: a round of n = 25 or 50 with one agent a process took a third less than with a
    // sample per receiver (bench/README.md).
    for (const idl::AggregateMsg& m : aggregate_samples(tick, outcome_, aggregate_groups_, n)) {
      aggregate_writer_->write(m);
    }
  }
  if (round.received < n) {
    spdlog::debug("channel: run {} round {} closed with {} of {} broadcasts", tick.run, tick.round,
                  round.received, n);
  }
  report_writer_->write(channel_report(tick, outcome_, n, injections_[tick.run]));
}

}  // namespace otaform::channel
