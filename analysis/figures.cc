#include "analysis/figures.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "output/gnuplot.h"

namespace otaform::analysis {

using output::gnuplot_quote;
using output::run_gnuplot_script;

namespace {

std::string header(const std::filesystem::path& png, int width, int height) {
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << width << "," << height << " enhanced font 'Sans,11'\n"
     << "set output " << gnuplot_quote(png.string()) << "\n"
     << "set datafile separator ','\nset grid\n";
  return gp.str();
}

std::string csv(const std::filesystem::path& dir, const FigureRun& run, const char* file) {
  return gnuplot_quote((dir / run.slug / file).string());
}

int panel_height(std::size_t runs) { return 120 + 260 * static_cast<int>(runs); }

}  // namespace

std::string plot_transmissions(const std::filesystem::path& dir,
                               const std::vector<FigureRun>& runs) {
  std::ostringstream gp;
  gp << header(dir / "transmissions.png", 1000, 600)
     << "set xlabel 't [s]'\nset ylabel 'orthogonal transmissions (cumulative)'\n"
     << "set logscale y\nset key outside top center horizontal\n"
     << "set title 'Cumulative transmissions: over the air (solid) vs node-to-node "
        "(dashed)'\nplot ";
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::string f = csv(dir, runs[r], "rounds.csv");
    gp << (r ? ", \\\n     " : "") << f << " using 't':'ota_cumulative' with lines lw 2 lc "
       << r + 1 << " title " << gnuplot_quote(runs[r].label + ": OTA") << ", \\\n     " << f
       << " using 't':'node_to_node_cumulative' with lines lw 2 dt 2 lc " << r + 1 << " title "
       << gnuplot_quote(runs[r].label + ": node-to-node");
  }
  gp << "\n";
  return run_gnuplot_script(dir / "transmissions.gp", gp.str());
}

std::string plot_tau1(const std::filesystem::path& dir, const std::vector<FigureRun>& runs) {
  std::ostringstream gp;
  gp << header(dir / "tau1.png", 1000, panel_height(runs.size())) << "set multiplot layout "
     << runs.size() << ",1 title 'Coefficient of ergodicity per round'\n"
     << "set yrange [0:1.05]\nset ylabel '{/Symbol t}_1'\nset key bottom right\n";
  for (const FigureRun& run : runs) {
    const std::string f = csv(dir, run, "theory.csv");
    gp << "set title " << gnuplot_quote(run.label) << "\nset xlabel 't_k [s]'\n"
       << "plot " << f << " using 't':'tau1' with points pt 7 ps 0.4 lc rgb '#8899aa' title "
       << "'{/Symbol t}_1(H_k)', " << f
       << " using 't':'tau1_window' with lines lw 2 lc rgb '#c0392b' title "
       << "'{/Symbol t}_1 of the window product from k (Theorem 2 L)'\n";
  }
  gp << "unset multiplot\n";
  return run_gnuplot_script(dir / "tau1.gp", gp.str());
}

std::string plot_mixing(const std::filesystem::path& dir, const std::vector<FigureRun>& runs) {
  std::ostringstream gp;
  gp << header(dir / "mixing.png", 1000, 520)
     << "set xlabel 'window length L'\nset ylabel '{/Symbol m}_L = 1 - max_k {/Symbol t}_1'\n"
     << "set key outside top center horizontal\nset xtics 1\n"
     << "set title 'Assumption 2 on the realised channel: best {/Symbol m} per window "
        "length'\nplot ";
  for (std::size_t r = 0; r < runs.size(); ++r) {
    gp << (r ? ", " : "") << csv(dir, runs[r], "mixing.csv")
       << " using 'L':'mu' with linespoints lw 2 pt 7 title " << gnuplot_quote(runs[r].label);
  }
  gp << "\n";
  return run_gnuplot_script(dir / "mixing.gp", gp.str());
}

std::string plot_margins(const std::filesystem::path& dir, const std::vector<FigureRun>& runs) {
  std::ostringstream gp;
  gp << header(dir / "margins.png", 1000, panel_height(runs.size())) << "set multiplot layout "
     << runs.size()
     << ",1 title 'Theorem 2, a posteriori: certified where the curve stays below the bound'\n"
     << "set logscale y\nset format y '10^{%L}'\nset ylabel '{/Symbol s}{/Symbol b}'\n"
     << "set key bottom right\n";
  for (const FigureRun& run : runs) {
    const std::string f = csv(dir, run, "theory.csv");
    gp << "set title " << gnuplot_quote(run.label) << "\nset xlabel 't_k [s]'\n"
       << "plot " << f << " using 't':($5 > 0 ? $5 : 1e-16) with lines lw 1.5 lc rgb '#2c3e50' "
       << "title 'max_i tight {/Symbol s}{/Symbol b} (= {/Symbol d}_{i,k})', " << f
       << " using 't':($7 > 0 ? $7 : 1e-16) with lines lw 2 dt 2 lc rgb '#c0392b' title "
          "'bound b({/Symbol s}_{min})'\n";
  }
  gp << "unset multiplot\n";
  return run_gnuplot_script(dir / "margins.gp", gp.str());
}

std::string plot_theory_figures(const std::filesystem::path& dir,
                                const std::vector<FigureRun>& runs) {
  std::string errors;
  for (const std::string& e : {plot_transmissions(dir, runs), plot_tau1(dir, runs),
                               plot_mixing(dir, runs), plot_margins(dir, runs)}) {
    if (!e.empty()) errors += e + "\n";
  }
  return errors;
}

}  // namespace otaform::analysis
