#include "cli/compose_command.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/common_options.h"
#include "config/scenario_loader.h"
#include "deploy/compose_file.h"
#include "runtime/dds_options.h"
#include "runtime/exit_codes.h"

namespace otaform::cli {
namespace {

struct ComposeCommandOptions {
  std::string hosts;
  std::string file;
  deploy::ComposeOptions compose;
};

}  // namespace

void add_compose_command(CLI::App& app, int& exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto opt = std::make_shared<ComposeCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compose",
      "Write a compose file (podman-compose, docker compose) that runs the deployment as one "
      "container per host: each service runs `otaform host` with its roles over transport udp "
      "on a private network. Arguments after -- go to every `otaform host`");
  common->add_to(*cmd);
  cmd->add_option("--hosts", opt->hosts,
                  "The hosts, ';'-separated role sets as `otaform host --roles` takes them, "
                  "together every role once (e.g. \"orchestrator,channel;agents=0-1;agents=2-3\")")
      ->required();
  cmd->add_option("--image", opt->compose.image, "The otaform image (tools/image.sh)")
      ->capture_default_str();
  runtime::add_domain_option(*cmd, opt->compose.domain,
                             "of the deployment, whose network is private")
      ->capture_default_str();
  cmd->add_option("--discovery-server-port", opt->compose.discovery_server_port,
                  "Discover through a discovery server on this port instead of multicast: the "
                  "orchestrator's service serves, the others are its clients (docs/deployment.md)")
      ->check(CLI::Range(1, 65535));
  cmd->add_option("--file", opt->file,
                  "Where to write the compose file (default: OUT/compose.yaml)");
  cmd->add_option("host_args", opt->compose.host_args,
                  "After --: options for every `otaform host`, e.g. -- --clock deadline");
  cmd->callback([common, opt, &exit_code]() {
    const core::Scenario s = config::load_scenario(common->scenario, common->seed);
    std::vector<deploy::ComposeHost> hosts;
    try {
      hosts =
          deploy::parse_compose_hosts(opt->hosts, static_cast<std::size_t>(core::max_agents(s)));
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError(e.what());
    }
    const std::filesystem::path out = std::filesystem::absolute(common->out_dir(s));
    deploy::ComposeOptions& compose = opt->compose;
    compose.scenario = std::filesystem::absolute(common->scenario).lexically_normal();
    compose.out = out.lexically_normal();
    if (common->seed) {
      compose.host_args.insert(compose.host_args.begin(),
                               {"--seed", std::to_string(*common->seed)});
    }
    if (!common->plots) compose.host_args.insert(compose.host_args.begin(), "--no-plots");
    std::string text;
    try {
      text = deploy::compose_yaml(hosts, compose);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError(e.what());
    }
    // The services write into out/ (a bind mount): it must exist before they start.
    std::filesystem::create_directories(out);
    const std::filesystem::path file =
        opt->file.empty() ? out / "compose.yaml" : std::filesystem::path(opt->file);
    std::ofstream f(file, std::ios::binary | std::ios::trunc);
    if (!(f << text) || !f.flush()) {
      throw std::runtime_error("--file " + file.string() + ": cannot write the compose file");
    }
    std::printf("%s\n", file.string().c_str());
    exit_code = runtime::kExitOk;
  });
}

}  // namespace otaform::cli
