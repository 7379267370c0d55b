#pragma once
/// How an agent or the channel service ends, in one place: the orchestrator's Control
/// ("shutdown", or "abort" -> kExitAborted), a signal, the orchestrator vanishing without a
/// word (kExitOrphaned): its Tick writer was matched and no longer is (it crashed, was killed, or
/// its host dropped off the network; Fast DDS notices a vanished participant when its lease, 20 s
/// by default, expires; without the watch such a process would wait for ticks forever), or a
/// process of its deployment with its name that joined first (kExitRefused: this one, a stray,
/// steps back; runtime/deployment_check.h).

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <optional>
#include <thread>

#include "idl/messages.h"
#include "idl/participant.h"
#include "idl/reader.h"
#include "runtime/deployment_check.h"
#include "runtime/exit_codes.h"
#include "runtime/inbox.h"
#include "runtime/process_options.h"

namespace otaform::runtime {

class Lifecycle {
 public:
  /// The Control callback: acted on in the DDS thread, not via the inbox, so that it also ends
  /// start-up waits.
  void on_control(const idl::ControlMsg& m) {
    if (m.command == "abort") aborted_.store(true);
    if (m.command == "shutdown" || m.command == "abort") shutdown_.store(true);
  }
  /// Watch the orchestrator through this process's Tick reader.
  void watch(const idl::Reader<idl::TickMsg>& ticks) { ticks_ = &ticks; }
  /// Watch for an older namesake in this process's deployment through its participant.
  void watch_name(const idl::Participant& node) { node_ = &node; }

  /// True (logged once, and exit_code() kExitRefused from now on) when a participant of this
  /// deployment with this process's name joined before it: this one must not take part.
  bool name_taken() {
    if (refused_) return true;
    if (node_ == nullptr) return false;
    auto why = step_back_reason(node_->identity(), node_->peers(), node_->domain());
    if (!why && node_->older_namesake_seen()) {  // seen, and gone again since
      why = "refusing to take part as " + node_->identity().name + ": a process of deployment " +
            idl::deployment_id_hex(node_->deployment()) + " with that name joined first";
    }
    if (!why) return false;
    spdlog::error("{}", *why);
    refused_ = true;
    return true;
  }

  /// This process cannot go on (it logged why): serve() returns, exit_code() is kExitFailed.
  void fail() { failed_ = true; }

  /// A shutdown or abort came, or a signal, or the process failed.
  bool stopping() const { return shut_down() || stop_requested() || failed_; }
  bool shut_down() const { return shutdown_.load(); }

  /// Hands every event of `inbox` to `handle` until stopping() or the orchestrator is lost.
  template <class Event, class Handle>
  void serve(Inbox<Event>& inbox, Handle&& handle) {
    serve(inbox, handle, [] { return std::optional<std::chrono::steady_clock::time_point>(); });
  }
  /// The same, and `on_time()` is called before every wait: it does what has come due and
  /// returns when it next wants to be called (nullopt: not before the next event). The deadline
  /// clock's slot closes and holds run from it.
  template <class Event, class Handle, class OnTime>
  void serve(Inbox<Event>& inbox, Handle&& handle, OnTime&& on_time) {
    using Steady = std::chrono::steady_clock;
    while (!stopping()) {
      // The flag is lock-free; the details are looked up only once it is set.
      if (node_ != nullptr && node_->older_namesake_seen() && name_taken()) return;
      if (orchestrator_lost()) {
        // A shutdown or abort written just before the orchestrator left may still be on its way.
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        if (shut_down()) return;
        spdlog::error(
            "the orchestrator is gone without shutdown or abort (its tick writer unmatched: it "
            "crashed, was killed or its host is unreachable); stopping");
        orphaned_ = true;
        return;
      }
      Steady::duration wait = std::chrono::milliseconds(100);
      if (const std::optional<Steady::time_point> next = on_time()) {
        wait = std::clamp<Steady::duration>(*next - Steady::now(), Steady::duration::zero(), wait);
      }
      auto event = inbox.pop_for(wait);
      if (event) handle(*event);
    }
  }

  /// kExitRefused, kExitOrphaned, kExitFailed, kExitAborted or kExitOk.
  int exit_code() const {
    if (refused_) return kExitRefused;
    if (orphaned_) return kExitOrphaned;
    if (failed_) return kExitFailed;
    return aborted_.load() ? kExitAborted : kExitOk;
  }

 private:
  /// True once a Tick writer has been matched and none is now.
  bool orchestrator_lost() {
    if (ticks_ == nullptr) return false;
    const int writers = ticks_->matched_writers();
    if (writers > 0) seen_ = true;
    return seen_ && writers == 0;
  }

  std::atomic<bool> shutdown_{false};
  std::atomic<bool> aborted_{false};
  const idl::Reader<idl::TickMsg>* ticks_ = nullptr;
  const idl::Participant* node_ = nullptr;
  bool seen_ = false;
  bool refused_ = false;
  bool orphaned_ = false;
  bool failed_ = false;
};

}  // namespace otaform::runtime
