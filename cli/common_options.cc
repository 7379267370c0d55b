#include "cli/common_options.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <string>

#include "config/scenario_error.h"
#include "config/scenario_loader.h"
#include "output/output_estimate.h"
#include "output/run_topics.h"
#include "runtime/live_option.h"

namespace otaform::cli {

std::filesystem::path default_out_dir(const std::string& name, const std::string& what) {
  // out/<name> must stay inside out/: "../../x" or "/etc" would not.
  if (!config::file_system_safe(name)) {
    throw config::ScenarioError(
        "name", config::error_value_text(name),
        "expected a file-system safe name of at most 100 characters (letters, digits, '.', '_' "
        "or '-') to name the default output folder out/<name>; rename the " +
            what + " or give --out DIR");
  }
  return std::filesystem::path("out") / name;
}

CLI::Option* add_out_option(CLI::App& cmd, std::string& out, const std::string& help) {
  return cmd.add_option("--out,-o", out, help)
      ->check(CLI::Validator(
          [](const std::string& dir) {
            if (dir.empty()) {
              return std::string(
                  "--out = '', expected a directory (leave the option out for the default "
                  "out/<name>)");
            }
            // A newline reached gnuplot's scripts as two lines: the figures were lost in silence.
            const auto control = std::find_if(dir.begin(), dir.end(), [](char c) {
              return static_cast<unsigned char>(c) < 0x20 || c == '\x7f';
            });
            if (control == dir.end()) return std::string();
            return "--out = " + config::error_value_text(dir) +
                   ", expected a directory name without control characters (a " +
                   (*control == '\n' ? "newline" : "control character") + " at byte " +
                   std::to_string(control - dir.begin()) + ")";
          },
          "DIR"));
}

void CommonOptions::add_to(CLI::App& cmd) {
  cmd.add_option("scenario", scenario, "Scenario file (JSON, see docs/scenarios.md)")
      ->required()
      ->check(CLI::ExistingFile);
  add_out_option(cmd, out, "Output directory (default: out/<scenario name>)");
  cmd.add_option("--seed", seed, "Override the scenario's seed (every run's seed)")
      ->check(CLI::Validator([](std::string& s) { return config::seed_option_error(s); }, "SEED"));
  cmd.add_flag("!--no-plots", plots, "Skip the PNG figures");
  cmd.add_flag("--mcap", mcap,
               "Also record every run as DIR/<slug>.mcap (MCAP, for Foxglove; docs/watching.md)");
  runtime::add_live_option(cmd, live,
                           "; paced at real time unless --real-time-factor says otherwise");
  cmd.add_flag("--no-space-check", no_space_check,
               "Run even when the estimate of what the scenario writes exceeds the free space of "
               "the output directory's file system (docs/outputs.md, \"How much\")");
}

std::filesystem::path CommonOptions::out_dir(const core::Scenario& s) const {
  return out.empty() ? default_out_dir(s.name, "scenario") : std::filesystem::path(out);
}

void CommonOptions::check_output_space(const core::Scenario& s, const std::filesystem::path& dir,
                                       const char* who) const {
  if (const int n = core::max_agents(s); (mcap || live) && n > output::kMaxTopicAgents) {
    throw CLI::ValidationError(
        mcap ? "--mcap" : "--live",
        std::to_string(n) + " agents, expected at most " + std::to_string(output::kMaxTopicAgents) +
            " for a recording or the live view (an instant carries H_k whole, n^2 numbers on "
            "/channel/weights, and three topics an agent; docs/limits.md): drop the option, the "
            "CSVs hold every instant");
  }
  const output::OutputEstimate estimate = output::estimate_output(s, mcap);
  const std::string said = output::describe(estimate, s.runs.size());
  if (estimate.bytes >= output::kLargeOutputBytes) {
    spdlog::info("{}: scenario '{}' {} to {}", who, s.name, said, dir.string());
  } else {
    spdlog::debug("{}: scenario '{}' {} to {}", who, s.name, said, dir.string());
  }
  const auto available = output::available_space(dir);
  if (!available) return;
  const std::string why = output::space_error(estimate, *available, dir);
  if (why.empty()) return;
  if (no_space_check) {
    spdlog::warn("{}: {}; running anyway (--no-space-check)", who, why);
    return;
  }
  throw CLI::ValidationError("--out", why);
}

}  // namespace otaform::cli
