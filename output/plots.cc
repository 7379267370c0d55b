#include "output/plots.h"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "output/csv_table.h"
#include "output/gnuplot.h"

namespace otaform::output {
namespace {}  // namespace

std::string plot_mse(const std::filesystem::path& out_dir, const std::vector<PlottedRun>& runs) {
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000,650 enhanced font 'Sans,11'\n"
     << "set output " << gnuplot_quote((out_dir / "mse.png").string()) << "\n"
     << "set datafile separator ','\nset logscale y\nset format y '10^{%L}'\n"
     << "set xlabel 't [s]'\nset ylabel 'formation MSE'\nset grid\nset key outside top center "
        "horizontal\n"
     << "set title 'Formation error over time'\nplot ";
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const auto csv = out_dir / runs[r].slug / "rounds.csv";
    gp << (r ? ", \\\n     " : "") << gnuplot_quote(csv.string())
       << " using 't':'mse' with lines lw 2 title " << gnuplot_quote(runs[r].label);
  }
  gp << "\n";
  const auto script = out_dir / "mse.gp";
  return run_gnuplot_script(script, gp.str());
}

std::string plot_trajectories(const std::filesystem::path& out_dir, const PlottedRun& run) {
  const auto dir = out_dir / run.slug;
  CsvTable table;
  if (std::string err = table.read(dir / "agents.csv"); !err.empty()) return err;
  const int c_agent = table.column("agent"), c_x = table.column("x"), c_y = table.column("y"),
            c_k = table.column("k"), c_sx = table.column("shifted_x"),
            c_sy = table.column("shifted_y");
  if (c_agent < 0 || c_x < 0 || c_y < 0 || c_k < 0 || c_sx < 0 || c_sy < 0) {
    return (dir / "agents.csv").string() + ": missing columns for trajectories";
  }
  std::map<int, std::vector<std::pair<double, double>>> paths;
  std::map<int, std::pair<double, double>> last_shifted;
  for (const auto& row : table.rows()) {
    const int id = static_cast<int>(row[c_agent]);
    paths[id].emplace_back(row[c_x], row[c_y]);
    last_shifted[id] = {row[c_sx], row[c_sy]};
  }
  if (paths.empty()) return (dir / "agents.csv").string() + ": no rows";
  double cx = 0, cy = 0;
  for (const auto& [id, s] : last_shifted) cx += s.first, cy += s.second;
  cx /= static_cast<double>(last_shifted.size());
  cy /= static_cast<double>(last_shifted.size());

  std::ostringstream gp;
  gp << "set terminal pngcairo size 800,800 enhanced font 'Sans,11'\n"
     << "set output " << gnuplot_quote((dir / "trajectories.png").string()) << "\n"
     << "set size ratio -1\nset grid\nset xlabel 'x'\nset ylabel 'y'\nset key outside bottom "
        "center horizontal\n"
     << "set title " << gnuplot_quote("Trajectories: " + run.label) << "\n";
  for (const auto& [id, pts] : paths) {
    const std::size_t stride = pts.size() / 3000 + 1;  // keep the script small on long runs
    gp << "$path" << id << " << EOD\n";
    for (std::size_t s = 0; s < pts.size(); s += stride)
      gp << fmt::format("{} {}\n", pts[s].first, pts[s].second);
    gp << fmt::format("{} {}\nEOD\n", pts.back().first, pts.back().second);
  }
  gp << "$final << EOD\n";
  for (const auto& [id, pts] : paths)
    gp << fmt::format("{} {}\n", pts.back().first, pts.back().second);
  gp << "EOD\n$target << EOD\n";
  // Target of agent i: consensus point + d_i, with d_i = p_i - p~_i at the final instant.
  for (const auto& [id, pts] : paths) {
    const double dx = pts.back().first - last_shifted[id].first;
    const double dy = pts.back().second - last_shifted[id].second;
    gp << fmt::format("{} {}\n", cx + dx, cy + dy);
  }
  gp << "EOD\nplot ";
  for (const auto& [id, pts] : paths) {
    gp << "$path" << id << " with lines lw 1.5 title 'agent " << id << "', ";
  }
  gp << "$final with points pt 7 ps 1.5 lc rgb 'black' title 'final', "
     << "$target with points pt 6 ps 2.5 lw 2 lc rgb 'red' title 'formation target'\n";
  const auto script = dir / "trajectories.gp";
  return run_gnuplot_script(script, gp.str());
}

std::string plot_all(const std::filesystem::path& out_dir, const std::vector<PlottedRun>& runs) {
  std::string errors;
  auto note = [&](const std::string& e) {
    if (!e.empty()) errors += e + "\n";
  };
  note(plot_mse(out_dir, runs));
  for (const auto& run : runs) note(plot_trajectories(out_dir, run));
  return errors;
}

}  // namespace otaform::output
