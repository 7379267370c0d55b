#include "analysis/analyze.h"

#include <fmt/format.h>

#include <initializer_list>
#include <stdexcept>

#include "analysis/figures.h"
#include "analysis/report.h"
#include "analysis/run_data.h"
#include "analysis/scenario_record.h"
#include "config/json_file.h"
#include "config/scenario_error.h"
#include "output/file_io.h"

namespace otaform::analysis {
namespace {

/// The type a field of summary.json must have for analyze and the report to read it.
enum class Kind { kAny, kString, kNumber, kNumberOrNull, kInteger, kObject, kArray };

struct Field {
  const char* name;
  Kind kind;
  bool required = false;
};

const char* expected(Kind kind) {
  switch (kind) {
    case Kind::kAny:
      return "expected a value";
    case Kind::kString:
      return "expected a string";
    case Kind::kNumber:
      return "expected a number";
    case Kind::kNumberOrNull:
      return "expected a number or null";
    case Kind::kInteger:
      return "expected an integer";
    case Kind::kObject:
      return "expected an object";
    case Kind::kArray:
      return "expected an array";
  }
  return "";
}

bool has_kind(const nlohmann::json& v, Kind kind) {
  switch (kind) {
    case Kind::kAny:
      return true;
    case Kind::kString:
      return v.is_string();
    case Kind::kNumber:
      return v.is_number();
    case Kind::kNumberOrNull:
      return v.is_number() || v.is_null();
    case Kind::kInteger:
      return v.is_number_integer();
    case Kind::kObject:
      return v.is_object();
    case Kind::kArray:
      return v.is_array();
  }
  return false;
}

/// A summary.json refused: std::runtime_error like a malformed CSV of the directory (exit 1; it
/// is a record of a run, not a scenario), naming the file, the field and what was expected.
[[noreturn]] void refuse(const std::string& file, const config::ScenarioError& error) {
  throw std::runtime_error(config::in_file(error, file).what() +
                           std::string(" (as otaform sim or run writes it)"));
}

/// `object` is an object whose `fields` have their kinds (the required ones present).
void check_fields(const nlohmann::json& object, const config::JsonPath& at,
                  std::initializer_list<Field> fields, const std::string& file) {
  if (!object.is_object()) {
    refuse(file, config::ScenarioError(at.str(), config::error_value_text(object),
                                       expected(Kind::kObject)));
  }
  for (const Field& f : fields) {
    if (!object.contains(f.name)) {
      if (!f.required) continue;
      refuse(file, config::ScenarioError(at.str(), "",
                                         std::string("missing required field '") + f.name + "'"));
    }
    const nlohmann::json& v = object[f.name];
    if (!has_kind(v, f.kind)) {
      refuse(file, config::ScenarioError((at / f.name).str(), config::error_value_text(v),
                                         expected(f.kind)));
    }
  }
}

/// What analyze and the report read of summary.json, checked before either does: nlohmann would
/// throw type_error halfway through, or read past a missing member of a const object.
void check_summary(const nlohmann::json& doc, const std::string& file) {
  const config::JsonPath root;
  check_fields(doc, root,
               {{"runs", Kind::kArray},
                {"scenario", Kind::kString},
                {"mode", Kind::kString},
                {"scenario_hash", Kind::kString},
                {"status", Kind::kString},
                {"failure", Kind::kObject}},
               file);
  if (doc.contains("failure")) {
    check_fields(doc["failure"], root / "failure",
                 {{"reason", Kind::kString}, {"process", Kind::kString}, {"run", Kind::kString}},
                 file);
  }
  const nlohmann::json& runs = doc.contains("runs") ? doc["runs"] : nlohmann::json::array();
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const nlohmann::json& run = runs[r];
    const config::JsonPath at = (root / "runs")[r];
    check_fields(run, at,
                 {{"slug", Kind::kString, true},
                  {"label", Kind::kString, true},
                  {"outcome", Kind::kString, true},
                  {"mse_initial", Kind::kNumberOrNull, true},
                  {"mse_final", Kind::kNumberOrNull, true},
                  {"decay_rate", Kind::kNumberOrNull, true},
                  {"rounds", Kind::kInteger, true},
                  {"transmissions", Kind::kObject, true},
                  {"hull_excess_max", Kind::kNumber},
                  {"channel_events", Kind::kInteger},
                  {"injections", Kind::kArray},
                  {"clock", Kind::kString},
                  {"tick_jitter_ms", Kind::kObject},
                  {"late_broadcasts", Kind::kInteger},
                  {"held_references", Kind::kInteger},
                  {"clipped_transmissions", Kind::kInteger},
                  {"unnormalized_receptions", Kind::kInteger},
                  {"duplex_groups", Kind::kInteger},
                  {"agents", Kind::kArray}},
                 file);
    check_fields(run["transmissions"], at / "transmissions",
                 {{"ota", Kind::kNumber, true}, {"node_to_node", Kind::kNumber, true}}, file);
    if (run.contains("tick_jitter_ms") && run["tick_jitter_ms"].contains("p50")) {
      check_fields(
          run["tick_jitter_ms"], at / "tick_jitter_ms",
          {{"p50", Kind::kAny, true}, {"p99", Kind::kAny, true}, {"max", Kind::kAny, true}}, file);
    }
    const nlohmann::json& injections =
        run.contains("injections") ? run["injections"] : nlohmann::json::array();
    for (std::size_t k = 0; k < injections.size(); ++k) {
      check_fields(injections[k], (at / "injections")[k],
                   {{"applied_round", Kind::kInteger}, {"issuer", Kind::kString}}, file);
    }
    const nlohmann::json& agents = run.contains("agents") ? run["agents"] : nlohmann::json::array();
    for (std::size_t k = 0; k < agents.size(); ++k) {
      check_fields(agents[k], (at / "agents")[k],
                   {{"agent", Kind::kInteger},
                    {"slots_missed", Kind::kInteger},
                    {"references_held", Kind::kInteger},
                    {"clipped", Kind::kInteger},
                    {"unnormalized", Kind::kInteger}},
                   file);
    }
  }
}

/// summary.json through the checked reader (regular file, size, depth, duplicates, numbers),
/// then its shape.
nlohmann::json read_summary(const std::filesystem::path& path) {
  nlohmann::json doc;
  try {
    doc = config::read_json_file(path, kMaxSummaryBytes);
  } catch (const config::ScenarioError& e) {
    throw std::runtime_error(e.what());  // names the file (and the field) already
  }
  check_summary(doc, path.string());
  return doc;
}

void write_summary(const std::filesystem::path& path, const nlohmann::json& doc) {
  output::write_file_atomically(path, doc.dump(2) + '\n');
}

const core::RunSpec& find_run(const core::Scenario& scenario, const std::string& slug,
                              const std::filesystem::path& dir) {
  for (const auto& run : scenario.runs) {
    if (run.slug == slug) return run;
  }
  throw std::runtime_error((dir / "scenario.json").string() + ": no run with slug '" + slug +
                           "' (summary.json lists it)");
}

}  // namespace

AnalyzeResult analyze_directory(const std::filesystem::path& dir, const AnalyzeOptions& options) {
  const core::Scenario scenario = read_scenario_record(dir);
  AnalyzeResult result;
  result.summary = read_summary(dir / "summary.json");
  std::vector<FigureRun> figure_runs;
  for (nlohmann::json& run : result.summary["runs"]) {
    const std::string slug = run["slug"].get<std::string>();
    const core::RunSpec& spec = find_run(scenario, slug, dir);
    const RunData data = load_run_data(dir / slug);
    // gnuplot reads rounds.csv for the figures: a FIFO there would block it.
    if (std::error_code ec; std::filesystem::exists(dir / slug / "rounds.csv", ec)) {
      check_csv_file(dir / slug / "rounds.csv");
    }
    const RunTheory theory = compute_run_theory(spec, data, options.theory);
    write_theory_tables(dir / slug, theory, data);
    run["theory"] = theory_json(theory, spec);
    figure_runs.push_back({run["label"].get<std::string>(), slug});
  }
  write_summary(dir / "summary.json", result.summary);
  if (options.plots) result.warnings = plot_theory_figures(dir, figure_runs);
  if (options.report) write_report(dir, result.summary);
  return result;
}

AnalyzeResult finish_analysis(const std::filesystem::path& dir, const core::Scenario& scenario,
                              bool plots) {
  write_scenario_record(dir, scenario);
  AnalyzeOptions options;
  options.plots = plots;
  return analyze_directory(dir, options);
}

std::string theory_line(const nlohmann::json& run) {
  const nlohmann::json& t = run.at("theory");
  const nlohmann::json& t1 = t.at("theorem1");
  const nlohmann::json& t2 = t.at("theorem2");
  const std::string t_star =
      t1["T_star"].is_null() ? "inf" : fmt::format("{:.4g} s", t1["T_star"].get<double>());
  const std::string margin =
      t2["min_margin"].is_null() ? "-inf" : fmt::format("{:.3g}", t2["min_margin"].get<double>());
  return fmt::format(
      "{}: Theorem 1 {} (T* = {}, T_min = {:g} s, L = {}, mu = {:.3g}); Theorem 2 {} (worst "
      "margin {}, {}/{} rounds hold, sigma_min = {:.3g})",
      run["slug"].get<std::string>(), t1["status"].get<std::string>(), t_star,
      t1["T_min"].get<double>(), t1["L"].get<int>(), t1["mu"].get<double>(),
      t2["status"].get<std::string>(), margin, t2["rounds_holding"].get<int>(),
      t2["rounds"].get<int>(), t2["sigma_min"].get<double>());
}

}  // namespace otaform::analysis
