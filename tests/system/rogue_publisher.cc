// rogue_publisher: a faulty or hostile participant for the system tests. It joins a deployment's
// DDS domain and deployment (--deployment-id: the id is no secret, every participant announces
// it), follows its ticks, and floods every topic the agents, the channel and the
// orchestrator read with samples that must be rejected: unknown ids, NaN/Inf, a normalization
// slot other than 1, stale rounds, rounds far ahead, impossible counts. (A rogue that publishes
// well-formed samples under another agent's key is an authentication problem: DDS Security's
// permissions, not validation, stop it.)
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <limits>
#include <memory>
#include <thread>

#include "idl/participant.h"
#include "runtime/secured_join.h"

namespace idl = otaform::idl;

namespace {
/// SIGTERM or SIGINT: stop flooding, say what was sent and seen, exit 0. The tests stop the rogue
/// once the run is over, so that it floods the whole run however long a loaded machine makes it.
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rogue_publisher: hostile samples for the runtime's system tests"};
  int domain = 0, agents = 4;
  double seconds = 5;
  std::string transport = "shm";
  std::string security, identity;
  int impersonate = -1;
  std::string deployment;
  app.add_option("--domain", domain)->required();
  app.add_option("--deployment-id", deployment,
                 "The deployment to join (hex; default: its own, which reaches no one)");
  app.add_option("--agents", agents)->required();
  app.add_option("--seconds", seconds, "Flood for at most this long (SIGTERM stops it earlier)");
  app.add_option("--transport", transport);
  app.add_option("--security", security, "Join as an authenticated insider (DDS Security)");
  app.add_option("--identity", identity, "Its identity, e.g. agent-1");
  bool fresh_id = false;
  app.add_flag("--fresh-participant-id", fresh_id,
               "Over shm, a participant id whose ports nobody holds (as otaform's replacements "
               "take: idl::ParticipantOptions::fresh_participant_id)");
  app.add_option("--impersonate", impersonate,
                 "Only write well-formed Broadcasts under this agent's id, following the ticks");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGTERM, on_stop);
  std::signal(SIGINT, on_stop);

  idl::ParticipantOptions opt;
  opt.name = "rogue";
  opt.role = "rogue";
  opt.scenario_hash = "0000000000000000";
  opt.swarm_size = agents + 8;  // room for its own out-of-range keys on the writer side
  opt.domain = domain;
  opt.transport = idl::parse_transport(transport);
  opt.fresh_participant_id = fresh_id;
  if (!deployment.empty()) opt.deployment = idl::parse_deployment_id(deployment, "--deployment-id");
  if (!security.empty()) {
    opt.security_dir = security;
    opt.security_identity = identity;
  }
  idl::Participant node(opt);
  std::atomic<std::uint32_t> run{0}, round{0};
  std::atomic<std::uint64_t> ticks{0};
  node.create_reader<idl::TickMsg>([&](const idl::TickMsg& t) {
    run = t.run;
    round = t.round;
    ++ticks;
  });
  if (impersonate >= 0) {
    // A well-formed Broadcast of another agent for every round it sees, at a far-away position:
    // taken by the channel, it would pull the formation there.
    auto* broadcast = &node.create_writer<idl::BroadcastMsg>();
    std::uint64_t sent = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    // Secured, a participant that joins a running deployment can have its PKI-DH handshake stall
    // for good (Fast DDS 2.9, a loaded machine; runtime/secured_join.h): one that has seen no
    // tick, or whose broadcasts the channel has not matched, within its attempt's window leaves,
    // and a new one (new GUID, new handshakes) joins: as the agents do, each window twice the
    // one before (runtime::secured_join_window: 8, 16, then 32 s).
    std::unique_ptr<idl::Participant> again;
    int attempt = 1;
    auto attempt_end = std::chrono::steady_clock::now() + otaform::runtime::secured_join_window(1);
    while (std::chrono::steady_clock::now() < end && g_stop == 0) {
      if (!security.empty() && (ticks == 0 || broadcast->matched_readers() == 0) &&
          std::chrono::steady_clock::now() > attempt_end) {
        std::printf(
            "rogue: %s in %lld s; joining again\n", ticks == 0 ? "no tick" : "no channel matched",
            static_cast<long long>(otaform::runtime::secured_join_window(attempt).count() / 1000));
        ++attempt;
        std::fflush(stdout);
        again.reset();
        again = std::make_unique<idl::Participant>(opt);
        again->create_reader<idl::TickMsg>([&](const idl::TickMsg& t) {
          run = t.run;
          round = t.round;
          ++ticks;
        });
        broadcast = &again->create_writer<idl::BroadcastMsg>();
        attempt_end =
            std::chrono::steady_clock::now() + otaform::runtime::secured_join_window(attempt);
      }
      idl::BroadcastMsg b;
      b.agent = impersonate;
      b.run = run;
      b.round = round;
      b.slots << 1000.0, 1000.0, 1.0;
      b.position << 1000.0, 1000.0;
      if (broadcast->write(b)) ++sent;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::printf("rogue sent %llu broadcasts as agent %d and saw %llu ticks\n",
                static_cast<unsigned long long>(sent), impersonate,
                static_cast<unsigned long long>(ticks.load()));
    return 0;
  }
  auto& broadcast = node.create_writer<idl::BroadcastMsg>();
  auto& aggregate = node.create_writer<idl::AggregateMsg>();
  auto& report = node.create_writer<idl::AgentReportMsg>();
  auto& channel_report = node.create_writer<idl::ChannelReportMsg>();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  std::uint64_t sent = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end && g_stop == 0) {
    const std::uint32_t r = run, k = round;
    idl::BroadcastMsg b;
    b.run = r;
    b.slots << 1.0, 1.0, 1.0;
    b.agent = agents + 3;  // unknown id
    b.round = k;
    broadcast.write(b);
    b.agent = 1;  // NaN amplitude
    b.round = k + 1;
    b.slots << nan, 0.0, 1.0;
    broadcast.write(b);
    b.agent = 2;  // not a normalization slot
    b.slots << 0.0, 0.0, 0.5;
    broadcast.write(b);
    b.agent = 0;  // far ahead: must not be buffered
    b.slots << 0.0, 0.0, 1.0;
    b.round = k + 1000;
    broadcast.write(b);

    idl::AggregateMsg a;
    a.receiver = 1;
    a.run = r;
    a.round = k;
    a.t = 0.0;
    a.t_next = 0.1;
    a.zeta << nan, inf;
    a.valid = true;
    aggregate.write(a);
    a.zeta << 0.0, 0.0;
    a.contributors = agents + 10;  // more contributors than agents
    aggregate.write(a);
    a.contributors = 1;
    a.t_next = -1.0;  // interval backwards
    aggregate.write(a);

    idl::AgentReportMsg rep;
    rep.agent = 3;
    rep.run = r;
    rep.round = k + 1;
    rep.position << nan, 0.0;
    report.write(rep);
    rep.agent = agents + 5;
    rep.position << 0.0, 0.0;
    report.write(rep);

    idl::ChannelReportMsg cr;
    cr.run = r;
    cr.round = k;
    cr.h = otaform::idl::sparse_weights(
        otaform::core::Matrix::Constant(agents + 1, agents + 1, 0.5));  // wrong size
    channel_report.write(cr);
    sent += 10;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::printf("rogue sent %llu hostile samples and saw %llu ticks\n",
              static_cast<unsigned long long>(sent), static_cast<unsigned long long>(ticks.load()));
  return 0;
}
