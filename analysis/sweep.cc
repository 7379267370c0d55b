#include "analysis/sweep.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "analysis/figures.h"
#include "analysis/noise_floor.h"
#include "analysis/run_data.h"
#include "analysis/run_theory.h"
#include "analysis/statistics.h"
#include "config/json_file.h"
#include "config/limits.h"
#include "config/scenario_error.h"
#include "config/scenario_loader.h"
#include "core/outcome.h"
#include "output/file_io.h"
#include "output/gnuplot.h"
#include "output/run_recorder.h"
#include "sim/simulator.h"

namespace otaform::analysis {

using output::gnuplot_quote;
using output::run_gnuplot_script;
namespace {

using config::JsonPath;
using config::throw_at;
using Clock = std::chrono::steady_clock;

/// Members of an axis's path. The point's document is {"base": run}: a path of m members nests
/// m + 1 levels deep, and no deeper than a scenario file may (config::kMaxJsonDepth), since what
/// reads the document later recurses over it (a path of 20000 members overflowed the stack of
/// the schema's default filling).
constexpr std::size_t kMaxPathMembers = config::kMaxJsonDepth - 1;

/// Sets doc[a][b]...[z] = value for members {a, b, ..., z}, creating objects on the way.
void set_path(nlohmann::json& doc, const std::vector<std::string>& members, double value) {
  nlohmann::json* at = &doc;
  for (const std::string& key : members) {
    if (!at->is_object()) *at = nlohmann::json::object();
    at = &(*at)[key];
  }
  // An integral value as a JSON integer, so that an axis may set an integer field (e.g.
  // channel/duplex/groups); every number field reads it the same.
  if (std::trunc(value) == value && std::abs(value) < 9007199254740992.0) {
    *at = static_cast<std::int64_t>(value);
  } else {
    *at = value;
  }
}

/// `j[key]` when it is a string of at most max_length characters (absent: `fallback`), else
/// refused naming the field.
std::string string_field(const nlohmann::json& j, const char* key, const JsonPath& where,
                         std::string fallback, std::size_t max_length = std::string::npos) {
  if (!j.contains(key)) return fallback;
  const nlohmann::json& v = j[key];
  if (!v.is_string() || v.get_ref<const std::string&>().size() > max_length) {
    throw_at(where / key, v,
             max_length == std::string::npos
                 ? "expected a string"
                 : "expected a string of at most " + std::to_string(max_length) + " characters");
  }
  return v.get<std::string>();
}

SweepAxis parse_axis(const nlohmann::json& j, const JsonPath& where) {
  SweepAxis axis;
  if (!j.is_object()) throw_at(where, j, "expected an object {\"path\", \"values\"}");
  if (!j.contains("path") || !j["path"].is_string() || j["path"].get<std::string>().empty()) {
    throw_at(where / "path", j.value("path", nlohmann::json()), "expected a non-empty string");
  }
  axis.path = j["path"].get<std::string>();
  std::size_t members = 0;
  for (std::size_t from = 0; from <= axis.path.size();) {
    const std::size_t to = std::min(axis.path.find('/', from), axis.path.size());
    if (to > from) {
      if (++members > kMaxPathMembers) {
        throw_at(where / "path", j["path"],
                 "expected at most " + std::to_string(kMaxPathMembers) +
                     " '/'-separated members (a scenario nests at most " +
                     std::to_string(config::kMaxJsonDepth) + " levels of objects)");
      }
      axis.members.push_back(axis.path.substr(from, to - from));
    }
    from = to + 1;
  }
  if (axis.members.empty()) {
    throw_at(where / "path", j["path"], "expected '/'-separated members, e.g. \"timing/T\"");
  }
  axis.label = string_field(j, "label", where, axis.path, config::kMaxLabelLength);
  if (!j.contains("values") || !j["values"].is_array() || j["values"].empty()) {
    throw_at(where / "values", j.value("values", nlohmann::json()),
             "expected a non-empty array of numbers");
  }
  for (std::size_t v = 0; v < j["values"].size(); ++v) {
    if (!j["values"][v].is_number())
      throw_at((where / "values")[v], j["values"][v], "expected a number");
    axis.values.push_back(j["values"][v].get<double>());
  }
  const std::string scale = string_field(j, "scale", where, "linear");
  if (scale != "linear" && scale != "log")
    throw_at(where / "scale", j["scale"], "expected \"linear\" or \"log\"");
  axis.log_scale = scale == "log";
  if (axis.log_scale) {
    for (std::size_t v = 0; v < axis.values.size(); ++v) {
      if (!(axis.values[v] > 0))
        throw_at((where / "values")[v], axis.values[v], "expected > 0 on a log axis");
    }
  }
  return axis;
}

SweepMark parse_mark(const nlohmann::json& j, const JsonPath& where, std::size_t axes) {
  const std::string shape = "expected an object {\"label\", \"at\": [" +
                            std::string(axes == 1 ? "x" : "x, y") + "]} (one coordinate per axis)";
  if (!j.is_object()) throw_at(where, j, shape);
  SweepMark mark;
  mark.label = string_field(j, "label", where, "", config::kMaxLabelLength);
  const nlohmann::json& at = j.contains("at") ? j["at"] : nlohmann::json();
  if (!at.is_array() || at.size() != axes) throw_at(where / "at", at, shape);
  for (std::size_t a = 0; a < axes; ++a) {
    if (!at[a].is_number()) throw_at((where / "at")[a], at[a], "expected a number");
    mark.at.push_back(at[a].get<double>());
  }
  return mark;
}

nlohmann::json base_run_document(const nlohmann::json& scenario, const std::string& slug,
                                 const JsonPath& where) {
  // Not validated yet (each point is, once the axes are set): read only what has the right shape.
  const auto member = [&](const nlohmann::json& j, const char* key, nlohmann::json fallback) {
    return j.is_object() && j.contains(key) ? j[key] : fallback;
  };
  nlohmann::json base = member(scenario, "base", nlohmann::json::object());
  if (slug.empty()) return base;
  const nlohmann::json runs = member(scenario, "runs", nlohmann::json::array());
  for (const auto& run : runs.is_array() ? runs : nlohmann::json::array()) {
    if (member(run, "slug", nlohmann::json()) == slug) {
      base.merge_patch(member(run, "override", nlohmann::json::object()));
      return base;
    }
  }
  throw_at(where, slug, "expected the slug of a run of the scenario");
}

/// cells x seeds, refused (before any point is resolved) beyond config::kMaxSweepPoints.
void check_point_count(const SweepSpec& spec) {
  std::string grid;
  double points = static_cast<double>(spec.seeds.size());  // exact far beyond the limit
  for (const SweepAxis& axis : spec.axes) {
    points *= static_cast<double>(axis.values.size());
    grid += std::to_string(axis.values.size()) + " x ";
  }
  if (points > static_cast<double>(config::kMaxSweepPoints)) {
    throw config::ScenarioError(
        "axes", "",
        fmt::format("expected at most {} points (grid cells x seeds, docs/limits.md), the sweep "
                    "has {} values x {} seeds = {:.0f} points",
                    config::kMaxSweepPoints, grid.substr(0, grid.size() - 3), spec.seeds.size(),
                    points));
  }
}

double finite_or(double v, double fallback) { return std::isfinite(v) ? v : fallback; }

}  // namespace

SweepRow run_sweep_point(const SweepPoint& point, const std::filesystem::path& scratch, bool keep) {
  SweepRow row;
  row.point = point.index;
  row.values = point.values;
  row.seed = point.seed;
  row.t_min = point.run.timing.T_min;
  const auto start = Clock::now();
  try {
    nlohmann::json summary;
    {
      output::RunRecorder recorder(scratch, point.run);
      FloorWatch floor(point.run);
      sim::simulate_run(point.run, recorder, {}, [&floor](int k, const core::RoundOutcome& round) {
        floor.observe(k, round);
      });
      summary = recorder.summary();
      const FloorEstimate estimate = floor.estimate(recorder.mse_history());
      row.mse_floor = estimate.measured;
      row.mse_floor_predicted = estimate.predicted;
    }
    row.outcome = summary["outcome"].get<std::string>();
    row.decay_rate = summary["decay_rate"].is_number() ? summary["decay_rate"].get<double>() : NAN;
    row.mse_final =
        summary["mse_final"].is_number() ? summary["mse_final"].get<double>() : INFINITY;
    TheoryOptions options;
    options.sigma_grid = 200;
    const RunData data = load_run_data(scratch / point.run.slug);
    const RunTheory theory = compute_run_theory(point.run, data, options);
    row.t_star = theory.theorem1.t_star;
    row.theorem1 = theory.theorem1.certified;
    row.theorem2_margin = theory.theorem2.min_margin;
    row.theorem2 = theory.theorem2.certified;
  } catch (const std::exception& e) {
    row.error = e.what();
  }
  row.wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  if (!keep) {
    std::error_code ec;
    std::filesystem::remove_all(scratch, ec);
  }
  return row;
}

namespace {

/// Cell edges around sorted values: midpoints (geometric on a log axis), ends mirrored.
std::vector<double> edges(const SweepAxis& axis) {
  std::vector<double> v = axis.values;
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  auto f = [&](double x) { return axis.log_scale ? std::log(x) : x; };
  auto g = [&](double x) { return axis.log_scale ? std::exp(x) : x; };
  std::vector<double> e(v.size() + 1);
  const double half = v.size() > 1 ? 0.5 * (f(v[1]) - f(v[0])) : 0.5;
  for (std::size_t i = 1; i < v.size(); ++i) e[i] = g(0.5 * (f(v[i - 1]) + f(v[i])));
  const double half_end = v.size() > 1 ? 0.5 * (f(v.back()) - f(v[v.size() - 2])) : 0.5;
  e.front() = g(f(v.front()) - half);
  e.back() = g(f(v.back()) + half_end);
  return e;
}

std::size_t index_of(const std::vector<double>& sorted, double x) {
  return static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), x) -
                                  sorted.begin());
}

/// Tics at the grid's own values (a log axis otherwise shows only the decades).
std::string tics(const char* axis, const std::vector<double>& values) {
  std::string t = fmt::format("set {}tics (", axis);
  for (std::size_t i = 0; i < values.size(); ++i)
    t += fmt::format("{}{:g}", i ? ", " : "", values[i]);
  return t + ")\n";
}

/// The heatmap's terminal, output, axes and ranges: cells around the sorted values xs, ys.
std::string heatmap_frame(const std::filesystem::path& out, const SweepAxis& ax,
                          const SweepAxis& ay, const std::vector<double>& xs,
                          const std::vector<double>& ys) {
  const auto ex = edges(ax), ey = edges(ay);
  return "set terminal pngcairo size 1000,760 enhanced font 'Sans,11'\nset output " +
         gnuplot_quote((out / "heatmap.png").string()) + "\nset xlabel " + gnuplot_quote(ax.label) +
         "\nset ylabel " + gnuplot_quote(ay.label) + "\n" +
         (ax.log_scale ? "set logscale x\n" + tics("x", xs) : "") +
         (ay.log_scale ? "set logscale y\n" + tics("y", ys) : "") +
         fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", ex.front(), ex.back(), ey.front(),
                     ey.back());
}

/// Mean measured and predicted floor per cell of two axes (x index, y index), over the seeds.
struct FloorCell {
  double measured = 0.0, predicted = 0.0;
  int runs = 0, predicted_runs = 0;
};

std::map<std::pair<std::size_t, std::size_t>, FloorCell> floor_cells(const SweepResult& result,
                                                                     const std::vector<double>& xs,
                                                                     const std::vector<double>& ys,
                                                                     bool two_axes) {
  std::map<std::pair<std::size_t, std::size_t>, FloorCell> cells;
  for (const SweepRow& r : result.rows) {
    if (!r.error.empty() || !std::isfinite(r.mse_floor)) continue;
    FloorCell& c = cells[{index_of(xs, r.values[0]), two_axes ? index_of(ys, r.values[1]) : 0}];
    c.measured += r.mse_floor;
    ++c.runs;
    if (std::isfinite(r.mse_floor_predicted)) {
      c.predicted += r.mse_floor_predicted;
      ++c.predicted_runs;
    }
  }
  for (auto& [key, c] : cells) {
    c.measured /= c.runs;
    c.predicted = c.predicted_runs ? c.predicted / c.predicted_runs : std::nan("");
  }
  return cells;
}

std::vector<double> sorted_values(const SweepAxis& axis) {
  std::vector<double> v = axis.values;
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

/// plot_heatmap with metric "floor".
std::string plot_floor_heatmap(const std::filesystem::path& out, const SweepSpec& spec,
                               const SweepResult& result) {
  const SweepAxis& ax = spec.axes[0];
  const SweepAxis& ay = spec.axes[1];
  const std::vector<double> xs = sorted_values(ax), ys = sorted_values(ay);
  const auto ex = edges(ax), ey = edges(ay);
  std::ostringstream boxes, labels;
  double ratio_lo = INFINITY, ratio_hi = 0.0;
  for (const auto& [key, c] : floor_cells(result, xs, ys, true)) {
    const auto [i, j] = key;
    boxes << fmt::format("{} {} {} {} {} {} {}\n", xs[i], ys[j], ex[i], ex[i + 1], ey[j], ey[j + 1],
                         std::log10(std::max(c.measured, 1e-300)));
    if (std::isfinite(c.predicted) && c.predicted > 0) {
      const double ratio = c.measured / c.predicted;
      ratio_lo = std::min(ratio_lo, ratio), ratio_hi = std::max(ratio_hi, ratio);
      labels << fmt::format("{} {} \"{:.2g}\"\n", xs[i], ys[j], ratio);
    }
  }
  const std::string ratios =
      ratio_hi > 0 ? fmt::format("measured / predicted floor {:.2g} .. {:.2g} (cell labels)",
                                 ratio_lo, ratio_hi)
                   : std::string("no predicted floor (no drawn receiver noise)");
  std::ostringstream gp;
  gp << heatmap_frame(out, ax, ay, xs, ys)
     << "set cblabel 'log10 steady-state formation error [m^2] (mean MSE over t >= horizon/2)'\n"
     << "set palette defined (0 '#f7fbff', 0.5 '#6baed6', 1 '#08306b')\n"
     << "set title "
     << gnuplot_quote(fmt::format("{}: {} points x {} seeds. {}", spec.name, xs.size() * ys.size(),
                                  spec.seeds.size(), ratios))
     << "\n$boxes << EOD\n"
     << boxes.str() << "EOD\n$labels << EOD\n"
     << labels.str() << "EOD\n"
     << "plot $boxes using 1:2:3:4:5:6:7 with boxxyerror fs solid 1.0 noborder lc palette "
        "notitle, \\\n     $labels using 1:2:3 with labels font 'Sans,12' tc rgb '#d95f02' "
        "notitle\n";
  output::write_file(out / "heatmap.dat", boxes.str());
  return run_gnuplot_script(out / "heatmap.gp", gp.str());
}

}  // namespace

std::string plot_floor(const std::filesystem::path& out, const SweepSpec& spec,
                       const SweepResult& result) {
  const bool two_axes = spec.axes.size() == 2;
  const std::vector<double> xs = sorted_values(spec.axes[0]);
  const std::vector<double> ys = two_axes ? sorted_values(spec.axes[1]) : std::vector<double>{0};
  const auto cells = floor_cells(result, xs, ys, two_axes);
  if (std::none_of(cells.begin(), cells.end(),
                   [](const auto& cell) { return cell.second.predicted_runs > 0; })) {
    return "";
  }
  const char* colours[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02"};
  std::ostringstream gp, plots;
  gp << "set terminal pngcairo size 1000,700 enhanced font 'Sans,11'\n"
     << "set output " << gnuplot_quote((out / "floor.png").string()) << "\n"
     << "set xlabel " << gnuplot_quote(spec.axes[0].label) << "\n"
     << (spec.axes[0].log_scale ? "set logscale x\n" : "")
     << "set ylabel 'steady-state formation error [m^2] (mean MSE over t >= horizon/2)'\n"
     << "set logscale y\nset format y '10^{%L}'\nset grid\nset key top right\n"
     << "set title " << gnuplot_quote(spec.name + ": measured (points) and predicted (lines)")
     << "\n";
  for (std::size_t j = 0; j < ys.size(); ++j) {
    gp << fmt::format("$s{} << EOD\n", j);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const auto it = cells.find({i, j});
      if (it == cells.end()) continue;
      gp << fmt::format("{} {} {}\n", xs[i], it->second.measured,
                        std::isfinite(it->second.predicted)
                            ? fmt::format("{}", it->second.predicted)
                            : std::string("NaN"));
    }
    gp << "EOD\n";
    const std::string name =
        two_axes ? fmt::format("{} = {:g}", spec.axes[1].label, ys[j]) : std::string("floor");
    const char* colour = colours[j % 6];
    plots << (j ? ", \\\n     " : "plot ")
          << fmt::format("$s{} using 1:2 with points pt 7 ps 1.4 lc rgb '{}' title {}", j, colour,
                         gnuplot_quote(name + ", measured"))
          << fmt::format(", \\\n     $s{} using 1:3 with lines lw 2 dt 2 lc rgb '{}' title {}", j,
                         colour, gnuplot_quote(name + ", predicted"));
  }
  gp << plots.str() << "\n";
  return run_gnuplot_script(out / "floor.gp", gp.str());
}

SweepSpec load_sweep(const std::filesystem::path& file) {
  const nlohmann::json doc = config::read_json_file(file);
  const JsonPath root;
  if (!doc.is_object()) throw_at(root, doc, "expected a sweep: an object {\"scenario\", \"axes\"}");
  SweepSpec spec;
  // Checked as a scenario's name once it is a point's; as out/<name> by the command.
  spec.name = string_field(doc, "name", root, file.stem().string());
  if (!doc.contains("scenario") || !doc["scenario"].is_string()) {
    throw_at(root / "scenario", doc.value("scenario", nlohmann::json()),
             "expected the path of a scenario file, relative to the sweep file");
  }
  const auto scenario_file = file.parent_path() / doc["scenario"].get<std::string>();
  if (const std::string why = config::regular_file_error(scenario_file, config::kMaxScenarioBytes);
      !why.empty()) {
    throw_at(root / "scenario", doc["scenario"],
             "expected the path of a scenario file, relative to the sweep file (" + why + ")");
  }
  const nlohmann::json scenario = config::read_json_file(scenario_file);
  const nlohmann::json base =
      base_run_document(scenario, string_field(doc, "run", root, ""), root / "run");
  if (!doc.contains("axes") || !doc["axes"].is_array() || doc["axes"].empty() ||
      doc["axes"].size() > 2) {
    throw_at(root / "axes", doc.value("axes", nlohmann::json()),
             "expected an array of 1 or 2 axes");
  }
  for (std::size_t a = 0; a < doc["axes"].size(); ++a) {
    spec.axes.push_back(parse_axis(doc["axes"][a], (root / "axes")[a]));
  }
  const nlohmann::json seeds = doc.contains("seeds") ? doc["seeds"] : nlohmann::json::array({1});
  if (!seeds.is_array() || seeds.empty()) {
    throw_at(root / "seeds", seeds, "expected a non-empty array of non-negative integers");
  }
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    if (!seeds[k].is_number_integer() || seeds[k].get<long long>() < 0) {
      throw_at((root / "seeds")[k], seeds[k], "expected a non-negative integer");
    }
    spec.seeds.push_back(seeds[k].get<std::uint64_t>());
  }
  const nlohmann::json marks = doc.contains("marks") ? doc["marks"] : nlohmann::json::array();
  if (!marks.is_array()) throw_at(root / "marks", marks, "expected an array of marks");
  for (std::size_t m = 0; m < marks.size(); ++m) {
    spec.marks.push_back(parse_mark(marks[m], (root / "marks")[m], spec.axes.size()));
  }
  if (doc.contains("metric")) {
    const nlohmann::json& metric = doc["metric"];
    if (!metric.is_string() || (metric != "decay_rate" && metric != "floor")) {
      throw_at(root / "metric", metric, "expected \"decay_rate\" or \"floor\"");
    }
    spec.metric = metric.get<std::string>();
  }
  check_point_count(spec);
  // The grid, axis 1 slowest, seeds fastest; every point resolved now so errors come first.
  std::size_t cells = 1;
  for (const auto& axis : spec.axes) cells *= axis.values.size();
  for (std::size_t c = 0; c < cells; ++c) {
    std::vector<double> values(spec.axes.size());
    std::size_t rest = c;
    for (std::size_t a = spec.axes.size(); a-- > 0;) {
      values[a] = spec.axes[a].values[rest % spec.axes[a].values.size()];
      rest /= spec.axes[a].values.size();
    }
    nlohmann::json run = base;
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      set_path(run, spec.axes[a].members, values[a]);
    }
    for (const std::uint64_t seed : spec.seeds) {
      const nlohmann::json point_doc = {{"name", spec.name}, {"seed", seed}, {"base", run}};
      core::Scenario s = config::parse_scenario(point_doc, scenario_file.parent_path(), seed);
      SweepPoint p;
      p.index = spec.points.size();
      p.values = values;
      p.seed = seed;
      p.run = std::move(s.runs.at(0));
      p.run.slug = "run";
      spec.points.push_back(std::move(p));
    }
  }
  return spec;
}

SweepResult run_sweep(const SweepSpec& spec, const std::filesystem::path& out, int threads,
                      bool keep_runs, const std::function<void(int, int)>& progress,
                      const SweepShard& shard) {
  std::vector<const SweepPoint*> mine;
  for (const SweepPoint& p : spec.points) {
    if (shard.has(p.index)) mine.push_back(&p);
  }
  SweepResult result;
  result.threads = std::max(1, threads);
  result.rows.resize(mine.size());
  std::atomic<std::size_t> next{0};
  std::mutex done_mutex;
  int done = 0;
  const auto start = Clock::now();
  auto worker = [&] {
    for (std::size_t i = next++; i < mine.size(); i = next++) {
      const auto scratch = out / "points" / fmt::format("{:05d}", mine[i]->index);
      result.rows[i] = run_sweep_point(*mine[i], scratch, keep_runs);
      std::lock_guard<std::mutex> lock(done_mutex);
      ++done;
      if (progress) progress(done, static_cast<int>(mine.size()));
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < result.threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  for (const auto& row : result.rows) result.job_s += row.wall_ms / 1000.0;
  if (!keep_runs) {
    std::error_code ec;
    std::filesystem::remove(out / "points", ec);  // only if empty
  }
  return result;
}

void write_sweep_csv(const std::filesystem::path& out, const SweepSpec& spec,
                     const SweepResult& result) {
  std::filesystem::create_directories(out);
  std::ostringstream f;
  f << "point,";
  for (const auto& axis : spec.axes) f << axis.path << ',';
  f << "seed,outcome,decay_rate,mse_final,mse_floor,mse_floor_predicted,T_min,theorem1_T_star,"
       "theorem1,theorem2_min_margin,theorem2,error\n";
  for (const SweepRow& r : result.rows) {
    f << r.point << ',';
    for (double v : r.values) f << fmt::format("{:.17g},", v);
    std::string error = r.error;  // one CSV field: no separators, no line breaks
    std::replace(error.begin(), error.end(), ',', ';');
    std::replace_if(
        error.begin(), error.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
    f << fmt::format("{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{},{:.17g},{},{}\n",
                     r.seed, r.error.empty() ? r.outcome : "failed", r.decay_rate, r.mse_final,
                     r.mse_floor, r.mse_floor_predicted, r.t_min, r.t_star, status_word(r.theorem1),
                     r.theorem2_margin, status_word(r.theorem2), error);
  }
  output::write_file(out / "sweep.csv", f.str());
}

void write_sweep_timing(const std::filesystem::path& out, const SweepResult& result) {
  std::filesystem::create_directories(out);
  std::ostringstream f;
  f << "point,seed,wall_ms\n";
  for (const SweepRow& r : result.rows) {
    f << fmt::format("{},{},{:.3f}\n", r.point, r.seed, r.wall_ms);
  }
  output::write_file(out / "timing.csv", f.str());
}

std::string plot_heatmap(const std::filesystem::path& out, const SweepSpec& spec,
                         const SweepResult& result) {
  if (spec.axes.size() != 2) return "heatmap needs two axes: skipped heatmap.png";
  if (spec.metric == "floor") return plot_floor_heatmap(out, spec, result);
  const SweepAxis& ax = spec.axes[0];
  const SweepAxis& ay = spec.axes[1];
  std::vector<double> xs = ax.values, ys = ay.values;
  std::sort(xs.begin(), xs.end());
  std::sort(ys.begin(), ys.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  const auto ex = edges(ax), ey = edges(ay);
  struct Cell {
    std::vector<double> rates;
    std::map<std::string, int> outcomes;
    std::vector<double> t_star;
    int runs = 0;
  };
  std::map<std::pair<std::size_t, std::size_t>, Cell> cells;
  for (const SweepRow& r : result.rows) {
    if (!r.error.empty()) continue;
    Cell& c = cells[{index_of(xs, r.values[0]), index_of(ys, r.values[1])}];
    c.rates.push_back(finite_or(r.decay_rate, r.outcome == "diverging" ? 10.0 : -10.0));
    ++c.outcomes[r.outcome];
    c.t_star.push_back(finite_or(r.t_star, 1e300));
    ++c.runs;
  }
  std::ostringstream data[3];  // converging, diverging, undecided majority
  std::ostringstream boxes;
  std::map<std::size_t, std::vector<double>> t_star_by_y;
  for (const auto& [key, c] : cells) {
    const auto [i, j] = key;
    double mean = 0;
    for (double v : c.rates) mean += v;
    mean /= static_cast<double>(c.rates.size());
    boxes << fmt::format("{} {} {} {} {} {} {}\n", xs[i], ys[j], ex[i], ex[i + 1], ey[j], ey[j + 1],
                         std::clamp(mean, -3.0, 3.0));
    std::string major = "undecided";
    int most = -1;
    for (const auto& [name, count] : c.outcomes) {
      if (count > most) most = count, major = name;
    }
    const int slot = major == "converging" ? 0 : (major == "diverging" ? 1 : 2);
    data[slot] << fmt::format("{} {}\n", xs[i], ys[j]);
    for (double t : c.t_star) t_star_by_y[j].push_back(t);
  }
  // Theorem 1's T* drawn where it lies: as T = T*(y) when the x axis is the period.
  std::ostringstream curve;
  std::string t_star_note;
  const bool x_is_period = ax.path == "timing/T" || ax.path == "timing/T/min";
  double t_lo = INFINITY, t_hi = 0;
  for (const auto& [j, ts] : t_star_by_y) {
    const double t = median(ts);
    t_lo = std::min(t_lo, t), t_hi = std::max(t_hi, t);
    if (x_is_period && t < 1e299) curve << fmt::format("{} {}\n", t, ys[j]);
  }
  t_star_note = t_hi >= 1e299 ? "T* infinite (no window mixes) somewhere"
                              : fmt::format("Theorem 1 T* (median over seeds) = {:.3g} .. {:.3g} s",
                                            t_lo, t_hi);
  const bool curve_visible = x_is_period && t_lo <= ex.back();
  std::ostringstream gp;
  gp << heatmap_frame(out, ax, ay, xs, ys)
     << "set cbrange [-3:3]\nset cblabel 'mean decay rate of MSE [1/s] (clipped to +-3)'\n"
     << "set palette defined (-3 '#2166ac', 0 '#f7f7f7', 3 '#b2182b')\n"
     << "set key outside bottom center horizontal\n"
     << "set title "
     << gnuplot_quote(fmt::format(
            "{}: {} points x {} seeds. {}{}", spec.name, cells.size(), spec.seeds.size(),
            t_star_note,
            x_is_period && !curve_visible ? " (right of the grid: nothing certified)" : ""))
     << "\n$boxes << EOD\n"
     << boxes.str() << "EOD\n";
  const char* names[3] = {"converging", "diverging", "undecided"};
  for (int s = 0; s < 3; ++s) gp << "$" << names[s] << " << EOD\n" << data[s].str() << "EOD\n";
  gp << "$tstar << EOD\n" << curve.str() << "EOD\n$marks << EOD\n";
  for (const auto& m : spec.marks) {
    if (m.at.size() == 2)
      gp << fmt::format("{} {} {}\n", m.at[0], m.at[1], output::gnuplot_data_text(m.label));
  }
  gp << "EOD\nplot $boxes using 1:2:3:4:5:6:7 with boxxyerror fs solid 1.0 noborder lc palette "
        "notitle";
  const char* style[3] = {"pt 6 ps 1.3 lc rgb '#08306b'", "pt 2 ps 1.3 lc rgb '#67000d'",
                          "pt 8 ps 1.3 lc rgb '#444444'"};
  for (int s = 0; s < 3; ++s) {
    if (!data[s].str().empty()) {
      gp << ", \\\n     $" << names[s] << " using 1:2 with points " << style[s]
         << " title 'majority " << names[s] << "'";
    }
  }
  if (!curve.str().empty()) {
    gp << ", \\\n     $tstar using 1:2 with linespoints lw 3 pt 7 lc rgb 'black' title "
          "'Theorem 1: T* (certified for T > T*)'";
  }
  if (!spec.marks.empty()) {
    gp << ", \\\n     $marks using 1:2 with points pt 3 ps 3 lw 2 lc rgb '#ff7f00' title 'paper "
          "runs'"
       << ", \\\n     $marks using 1:2:3 with labels offset 0,1.5 font 'Sans,11' tc rgb '#000000' "
          "notitle";
  }
  gp << "\n";
  output::write_file(out / "heatmap.dat", boxes.str());
  return run_gnuplot_script(out / "heatmap.gp", gp.str());
}

}  // namespace otaform::analysis
