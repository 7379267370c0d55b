#include "config/scenario_loader.h"

#include <algorithm>
#include <map>
#include <string>
#include <utility>

#include "config/embedded_schemas.h"
#include "config/json_file.h"
#include "config/limits.h"
#include "config/run_resolver.h"
#include "config/scenario_document.h"
#include "config/scenario_error.h"
#include "config/scenario_hash.h"
#include "config/trace_cache.h"

namespace otaform::config {
namespace {

using nlohmann::json;

/// Validates, resolves and re-validates one run document at `context.path`.
core::RunSpec resolve_checked(json run, const RunContext& context, TraceCache& traces) {
  run_validator().apply_defaults(run);
  run_validator().validate(run, context.path);
  core::RunSpec spec = resolve_run(run, context, traces);
  // Drawn values must meet the schema's ranges too: check the resolved document against it.
  try {
    run_validator().validate(run_document(spec), context.path);
  } catch (const ScenarioError& e) {
    throw ScenarioError(e.field_path(), e.value(),
                        e.expectation() + " (a value drawn from the distribution in the file)");
  }
  return spec;
}

}  // namespace

bool file_system_safe(const std::string& slug) {
  if (slug.empty() || slug.size() > 100 || slug == "." || slug == "..") return false;
  return std::all_of(slug.begin(), slug.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  });
}

namespace {

void check_slugs(const json& runs) {
  if (runs.size() > static_cast<std::size_t>(kMaxRuns)) {
    throw ScenarioError("runs", "",
                        "has " + std::to_string(runs.size()) + " runs, expected at most " +
                            std::to_string(kMaxRuns) + " (docs/limits.md)");
  }
  std::map<std::string, std::size_t> first_run;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const json& slug = runs[k].at("slug");
    if (!file_system_safe(slug.get<std::string>())) {
      throw_at(JsonPath("runs")[k] / "slug", slug,
               "expected a file-system safe name of at most 100 characters: letters, digits, "
               "'.', '_' or '-' (not '.' or '..')");
    }
    const auto [first, inserted] = first_run.emplace(slug.get<std::string>(), k);
    if (!inserted) {
      throw_at(JsonPath("runs")[k] / "slug", slug,
               "expected a unique slug (runs[" + std::to_string(first->second) + "] has it too)");
    }
  }
}

}  // namespace

core::Scenario parse_scenario(const nlohmann::json& doc, const std::filesystem::path& base_dir,
                              std::optional<std::uint64_t> seed_override) {
  json checked = doc;
  scenario_file_validator().apply_defaults(checked);
  scenario_file_validator().validate(checked, JsonPath());

  core::Scenario scenario;
  scenario.name = checked.at("name").get<std::string>();
  // The name reaches terminals and logs as it is (a label reaches only escaped figures and HTML).
  if (std::any_of(scenario.name.begin(), scenario.name.end(),
                  [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; })) {
    throw_at(JsonPath("name"), checked.at("name"),
             "expected text without control characters (tabs, newlines, escape sequences)");
  }
  scenario.seed = seed_override.value_or(checked.at("seed").get<std::uint64_t>());
  TraceCache traces;
  // Runs merge over the base as written: base's defaults would otherwise survive a change of
  // kind or model in an override (e.g. "p" of erdos_renyi under "ring").
  const json& base = doc.at("base");
  if (!checked.contains("runs")) {
    core::RunSpec run = resolve_checked(base, {JsonPath("base"), scenario.seed, base_dir}, traces);
    run.label = run.slug = "default";
    scenario.runs.push_back(std::move(run));
  } else {
    const json& runs = checked.at("runs");
    check_slugs(runs);
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const json& entry = runs[k];
      json merged = base;
      merged.merge_patch(entry.at("override"));
      const std::uint64_t seed = seed_override.value_or(entry.value("seed", scenario.seed));
      core::RunSpec run =
          resolve_checked(std::move(merged), {JsonPath("runs")[k], seed, base_dir}, traces);
      run.slug = entry.at("slug").get<std::string>();
      run.label = entry.value("label", run.slug);
      scenario.runs.push_back(std::move(run));
    }
  }
  scenario.hash = scenario_hash(scenario);
  return scenario;
}

core::Scenario load_scenario(const std::filesystem::path& file,
                             std::optional<std::uint64_t> seed_override) {
  return parse_scenario(read_json_file(file), file.parent_path(), seed_override);
}

std::string seed_option_error(const std::string& text) {
  const bool digits = !text.empty() && text.size() <= 19 &&
                      text.find_first_not_of("0123456789") == std::string::npos;
  if (digits && std::stoull(text) < (1ULL << 63)) return "";
  return "--seed = " + text + ", expected an integer in [0, 2^63)";
}

}  // namespace otaform::config
