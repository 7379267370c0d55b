#include "analysis/analyze.h"

#include <fmt/format.h>

#include <fstream>
#include <stdexcept>

#include "analysis/figures.h"
#include "analysis/report.h"
#include "analysis/run_data.h"
#include "analysis/scenario_record.h"
#include "output/file_io.h"

namespace otaform::analysis {
namespace {

nlohmann::json read_summary(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path.string());
  try {
    return nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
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
