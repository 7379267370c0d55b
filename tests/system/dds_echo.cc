/// dds_echo: a tiny two-role process for the wire-layer system test (dds_wire_test.cc).
///
///   dds_echo channel --n 12       echoes every Broadcast(agent i, round k) back as
///                                 Aggregate(receiver i, round k), until Control "shutdown"
///   dds_echo agents --n 12 --receiver 2 --rounds 3
///                                 waits for the channel's Status, publishes n Broadcasts per
///                                 round from one writer (n keyed instances), and reads the
///                                 Aggregates twice: filtered on `receiver` and unfiltered
///
/// Both print `key=value` lines for the test to check; the exit code says whether it worked
/// (0 ok, 2 a peer is missing, 3 a timeout or invalid sample).

#include <CLI/CLI.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "idl/participant.h"
#include "idl/validate.h"

namespace idl = otaform::idl;
using std::chrono::milliseconds;

namespace {

struct Args {
  std::string role;
  int n = 12;
  int receiver = 2;
  int rounds = 3;
  int wait_ms = 20000;
  std::string peer = "echo-channel";
};

idl::ParticipantOptions options_for(const Args& args, const std::string& name) {
  idl::ParticipantOptions opt;
  opt.name = name;
  opt.role = args.role == "channel" ? idl::kRoleChannel : idl::kRoleAgent;
  opt.swarm_size = args.n;
  opt.scenario_hash = "dds-echo";
  return opt;  // domain and transport from $OTAFORM_DOMAIN / $OTAFORM_TRANSPORT
}

void print_traffic(const idl::Participant& node, idl::Topic topic) {
  const idl::TopicTraffic t = node.traffic().snapshot(topic);
  std::printf(
      "traffic %s sent=%llu bytes_sent=%llu received=%llu bytes_received=%llu lost=%llu "
      "rejected=%llu\n",
      std::string(idl::topic_name(topic)).c_str(), static_cast<unsigned long long>(t.samples_sent),
      static_cast<unsigned long long>(t.bytes_sent),
      static_cast<unsigned long long>(t.samples_received),
      static_cast<unsigned long long>(t.bytes_received),
      static_cast<unsigned long long>(t.samples_lost),
      static_cast<unsigned long long>(t.samples_rejected));
}

int run_channel(const Args& args) {
  std::mutex mutex;
  std::condition_variable done;
  bool shutdown = false;
  int echoed = 0;
  int invalid = 0;

  idl::Participant node(options_for(args, "echo-channel"));
  auto& aggregates = node.create_writer<idl::AggregateMsg>();
  const idl::ReceiveContext ctx{args.n, {0, 0}, -1};
  node.create_reader<idl::BroadcastMsg>([&](const idl::BroadcastMsg& b) {
    if (auto why = idl::reject_reason(b, ctx)) {
      std::fprintf(stderr, "channel: rejected: %s\n", why->c_str());
      std::lock_guard<std::mutex> lock(mutex);
      ++invalid;
      return;
    }
    idl::AggregateMsg a;
    a.receiver = b.agent;
    a.run = b.run;
    a.round = b.round;
    a.t = 0.1 * b.round;
    a.t_next = a.t + 0.1;
    a.nu = b.slots;
    a.zeta = b.slots.head<2>() / b.slots(otaform::core::kNormalizationSlot);
    a.contributors = 1;
    a.valid = true;
    aggregates.write(a);
    std::lock_guard<std::mutex> lock(mutex);
    ++echoed;
  });
  node.create_reader<idl::ControlMsg>([&](const idl::ControlMsg& c) {
    if (c.command != "shutdown") return;
    std::lock_guard<std::mutex> lock(mutex);
    shutdown = true;
    done.notify_all();
  });
  node.publish_status("ready");

  std::unique_lock<std::mutex> lock(mutex);
  const bool stopped = done.wait_for(lock, milliseconds(args.wait_ms), [&] { return shutdown; });
  std::printf("echoed=%d invalid=%d\n", echoed, invalid);
  print_traffic(node, idl::Topic::kBroadcast);
  print_traffic(node, idl::Topic::kAggregate);
  std::fflush(stdout);
  return stopped && invalid == 0 ? 0 : 3;
}

int run_agents(const Args& args) {
  std::mutex mutex;
  std::condition_variable arrived;
  int filtered_samples = 0;
  std::set<int> filtered_receivers;
  int all_samples = 0;
  std::set<int> all_receivers;

  idl::Participant node(options_for(args, "echo-agents"));
  auto& broadcasts = node.create_writer<idl::BroadcastMsg>();
  auto& control = node.create_writer<idl::ControlMsg>();
  idl::ReaderOptions own;
  own.receiver = args.receiver;
  node.create_reader<idl::AggregateMsg>(
      [&](const idl::AggregateMsg& a) {
        std::lock_guard<std::mutex> lock(mutex);
        ++filtered_samples;
        filtered_receivers.insert(a.receiver);
      },
      own);
  node.create_reader<idl::AggregateMsg>([&](const idl::AggregateMsg& a) {
    std::lock_guard<std::mutex> lock(mutex);
    ++all_samples;
    all_receivers.insert(a.receiver);
    arrived.notify_all();
  });
  node.publish_status("ready");

  const auto missing =
      node.wait_for_statuses({args.peer}, milliseconds(args.wait_ms),
                             [](const idl::StatusMsg& s) { return s.state == "ready"; });
  if (!missing.empty()) {
    std::printf("missing=%s\n", missing.front().c_str());
    return 2;
  }

  bool complete = true;
  for (int k = 0; k < args.rounds && complete; ++k) {
    for (int i = 0; i < args.n; ++i) {
      idl::BroadcastMsg b;
      b.agent = i;
      b.round = static_cast<std::uint32_t>(k);
      b.slots << i, -i, 1.0;
      broadcasts.write(b);
    }
    std::unique_lock<std::mutex> lock(mutex);
    complete = arrived.wait_for(lock, milliseconds(args.wait_ms),
                                [&] { return all_samples >= (k + 1) * args.n; });
  }
  // Give a wrongly delivered filtered sample the time to show up.
  std::this_thread::sleep_for(milliseconds(200));

  idl::ControlMsg stop;
  stop.seq = 1;
  stop.command = "shutdown";
  control.write(stop);
  control.wait_for_readers(1, milliseconds(2000));
  std::this_thread::sleep_for(milliseconds(200));  // let the reliable Control reach the channel

  std::lock_guard<std::mutex> lock(mutex);
  std::printf("filtered_samples=%d\n", filtered_samples);
  for (int r : filtered_receivers) std::printf("filtered_receiver=%d\n", r);
  std::printf("all_samples=%d\nall_receivers=%zu\n", all_samples, all_receivers.size());
  print_traffic(node, idl::Topic::kBroadcast);
  print_traffic(node, idl::Topic::kAggregate);
  std::fflush(stdout);
  return complete ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  CLI::App app{"dds_echo: wire-layer system test helper"};
  app.add_option("role", args.role, "channel or agents")
      ->required()
      ->check(CLI::IsMember({"channel", "agents"}));
  app.add_option("--n", args.n, "swarm size (keyed instances)");
  app.add_option("--receiver", args.receiver, "the filtered reader's receiver id");
  app.add_option("--rounds", args.rounds, "rounds of n broadcasts");
  app.add_option("--wait-ms", args.wait_ms, "timeout of every wait");
  app.add_option("--peer", args.peer, "the Status name the agents wait for");
  CLI11_PARSE(app, argc, argv);
  try {
    return args.role == "channel" ? run_channel(args) : run_agents(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_echo %s: %s\n", args.role.c_str(), e.what());
    return 1;
  }
}
