// otaform-orchestrator --scenario FILE --out DIR: drives the clock and writes the metrics.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <optional>

#include "orchestrator/orchestrator_node.h"
#include "output/directory_lock.h"
#include "output/live_server.h"
#include "runtime/exit_codes.h"
#include "runtime/live_option.h"
#include "runtime/process_options.h"
#include "runtime/ros2_options.h"

int main(int argc, char** argv) {
  CLI::App app{"otaform-orchestrator: the sampling clock and metrics of a distributed run"};
  otaform::runtime::ProcessOptions options;
  options.add_to(app);
  options.add_serve_option(app);
  std::string out;
  otaform::runtime::ClockOptions clock;
  otaform::runtime::Ros2Options ros2;
  bool no_plots = false, no_progress = false, share_domain = false, mcap = false;
  app.add_option("--out", out, "Output directory")->required();
  clock.add_to(app);
  app.add_flag("--no-plots", no_plots, "Skip the PNG figures");
  app.add_flag("--mcap", mcap, "Also record every run as DIR/<slug>.mcap");
  std::optional<std::uint16_t> live;
  otaform::runtime::add_live_option(app, live,
                                    "; paces the clock at real time unless --clock or "
                                    "--real-time-factor say otherwise");
  app.add_flag("--no-progress", no_progress, "No progress bar");
  app.add_flag("--share-domain", share_domain,
               "Start beside another deployment's orchestrator on the domain instead of refusing "
               "(the deployments never see each other's samples)");
  ros2.add_to(app);
  if (const auto code = otaform::runtime::parse_command_line(app, argc, argv)) return *code;
  if (const auto code = otaform::runtime::resolve_ros2(app, ros2, options)) return *code;
  if (const std::string why = clock.conflict(); !why.empty()) {
    std::fprintf(stderr, "%s\nRun with --help for more information.\n", why.c_str());
    return otaform::runtime::kExitUsage;
  }
  // Watching wants real time: --live alone paces the clock (--clock lockstep: as fast as it goes).
  if (live && clock.clock.empty()) clock.clock = "paced";
  otaform::runtime::setup_logging("orchestrator", options.log_level);
  otaform::runtime::install_signal_handlers();
  // Listening comes first: a port in use refuses the start before the DDS domain is joined.
  std::unique_ptr<otaform::output::LiveServer> live_server;
  if (live) {
    try {
      live_server = std::make_unique<otaform::output::LiveServer>(*live, "otaform-orchestrator");
    } catch (const otaform::output::LiveServerError& e) {
      std::fprintf(stderr, "--live: %s\nRun with --help for more information.\n", e.what());
      return otaform::runtime::kExitUsage;
    }
  }
  return otaform::runtime::guarded_main("orchestrator", [&] {
    otaform::orchestrator::OrchestratorOptions o;
    o.out_dir = out;
    o.discovery_timeout =
        std::chrono::milliseconds(static_cast<long>(clock.discovery_timeout_s * 1000));
    o.round_timeout = std::chrono::milliseconds(static_cast<long>(clock.round_timeout_s * 1000));
    o.plots = !no_plots;
    o.mcap = mcap;
    o.live = live_server.get();
    o.clock = clock.mode();
    o.real_time_factor = clock.factor();
    o.slot_deadline_s = clock.slot_deadline_s;
    o.agent_lease_s = clock.continue_on_fault() ? clock.agent_lease_s : 0.0;
    o.continue_on_fault = clock.continue_on_fault();
    o.rejoin_timeout = std::chrono::milliseconds(static_cast<long>(clock.rejoin_timeout_s * 1000));
    o.progress = !no_progress;
    o.share_domain = share_domain;
    o.ros2_namespace = ros2.ns;
    o.ros2_wait_subscribers = ros2.wait_subscribers;
    // One run per output directory; under `otaform run` the launcher holds the lock for it.
    std::optional<otaform::output::DirectoryLock> lock;
    try {
      lock.emplace(out, "otaform-orchestrator");
    } catch (const otaform::output::DirectoryBusy& e) {
      spdlog::error("refusing to start: {}", e.what());
      return otaform::runtime::kExitRefused;
    }
    otaform::orchestrator::OrchestratorNode node(options, o);
    return node.run();
  });
}
