#pragma once
/// Options and helpers shared by the subcommands that run a scenario.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "core/scenario.h"

namespace otaform::cli {

/// out/<name>, the default output folder of the scenario or sweep (`what`) called `name`; throws
/// config::ScenarioError at field "name" (before anything is written) when the name would not stay
/// a folder of out/ ("../../x", "/etc"): what every command that defaults to out/<name> asks.
std::filesystem::path default_out_dir(const std::string& name, const std::string& what);

/// --out,-o DIR into `out`. An empty DIR is refused (exit 64): it read as "not given", the default
/// out/<name>, a folder the user did not ask for.
CLI::Option* add_out_option(CLI::App& cmd, std::string& out, const std::string& help);

struct CommonOptions {
  std::string scenario;
  std::string out;
  std::optional<std::uint64_t> seed;
  bool plots = true;
  bool mcap = false;  ///< --mcap: DIR/<slug>.mcap beside the CSVs (output/run_mcap.h)
  /// --live PORT: the live view on that TCP port (output/live_server.h; 0: any free port).
  std::optional<std::uint16_t> live;
  /// --no-space-check: run even when the output estimate exceeds the free space.
  bool no_space_check = false;

  void add_to(CLI::App& cmd);
  /// --out, or out/<scenario name> by default; throws config::ScenarioError (before anything is
  /// written) when the name cannot be a folder of out/.
  std::filesystem::path out_dir(const core::Scenario& s) const;
  /// Says up front what the scenario will write to `dir` (output/output_estimate.h; logged from
  /// 1 GiB on, with `who` e.g. "sim") and throws CLI::ValidationError naming --out when it does
  /// not fit on dir's file system, unless --no-space-check.
  void check_output_space(const core::Scenario& s, const std::filesystem::path& dir,
                          const char* who) const;
};

}  // namespace otaform::cli
