#include "analysis/run_data.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "config/json_file.h"
#include "config/limits.h"
#include "output/csv_table.h"

namespace otaform::analysis {
namespace {

output::CsvTable read_table(const std::filesystem::path& path,
                            const std::vector<std::string>& columns, std::vector<int>& index) {
  check_csv_file(path);
  output::CsvTable table;
  if (std::string err = table.read(path); !err.empty()) throw std::runtime_error(err);
  index.clear();
  for (const auto& c : columns) {
    index.push_back(table.column(c));
    if (index.back() < 0) throw std::runtime_error(path.string() + ": no column '" + c + "'");
  }
  return table;
}

/// A cell of `file` that indexes the run (an instant, an agent): an integer in [0, end). Anything
/// else (an empty cell reads as NaN, 1e300, -1) is refused before it indexes memory.
std::size_t index_cell(double v, std::size_t end, const std::filesystem::path& file,
                       const char* column) {
  if (!(v >= 0 && v < static_cast<double>(end) && v == std::floor(v))) {
    throw std::runtime_error(fmt::format("{}: {} = {}, expected an integer in 0..{}", file.string(),
                                         column, v, static_cast<double>(end) - 1));
  }
  return static_cast<std::size_t>(v);
}

}  // namespace

void check_csv_file(const std::filesystem::path& file) {
  if (const std::string why = config::regular_file_error(file, kMaxCsvBytes); !why.empty()) {
    throw std::runtime_error(file.string() + ": " + why);
  }
}

RunData load_run_data(const std::filesystem::path& run_dir) {
  RunData data;
  std::vector<int> c;
  const auto agents_path = run_dir / "agents.csv";
  const auto agents = read_table(agents_path, {"k", "t", "agent", "x", "y", "ref_x", "ref_y"}, c);
  const std::size_t rows = agents.rows().size();
  std::size_t instants = 0;
  std::size_t n = 0;
  for (const auto& row : agents.rows()) {
    instants = std::max(instants, index_cell(row[c[0]], rows, agents_path, "k") + 1);
    n = std::max(n, index_cell(row[c[2]], static_cast<std::size_t>(config::kMaxAgents), agents_path,
                               "agent") +
                        1);
  }
  if (instants == 0) throw std::runtime_error(agents_path.string() + ": no rows");
  // Each instant has a row per agent: what is allocated below stays about the file's size.
  if (instants * n > 2 * rows) {
    throw std::runtime_error(fmt::format(
        "{}: {} rows for {} instants of {} agents, expected one row per agent and instant",
        agents_path.string(), rows, instants, n));
  }
  data.n_agents = static_cast<int>(n);
  std::vector<std::vector<core::Vec2>> refs(instants,
                                            std::vector<core::Vec2>(n, core::Vec2::Zero()));
  data.realised.positions = refs;
  data.times.assign(instants, 0.0);
  for (const auto& row : agents.rows()) {
    const auto k = static_cast<std::size_t>(row[c[0]]);  // checked above
    const auto i = static_cast<std::size_t>(row[c[2]]);
    data.times[k] = row[c[1]];
    data.realised.positions[k][i] = core::Vec2(row[c[3]], row[c[4]]);
    refs[k][i] = core::Vec2(row[c[5]], row[c[6]]);
  }
  refs.pop_back();  // the last instant's reference is the one still held: no round at t_K
  data.realised.references = std::move(refs);

  const auto weights_path = run_dir / "weights.csv";
  if (std::error_code ec; !std::filesystem::exists(weights_path, ec)) return data;
  const auto weights = read_table(weights_path, {"k", "i", "j", "h"}, c);
  const auto rounds = static_cast<std::size_t>(data.rounds());
  std::vector<std::vector<Eigen::Triplet<double, int>>> entries(rounds);
  for (const auto& row : weights.rows()) {
    // A run that broke off (summary.json: "incomplete") ends on a round's instant: its H_k is
    // recorded but the interval after it never was. Its rounds are those before.
    const std::size_t k = index_cell(row[c[0]], rounds + 1, weights_path, "k");
    if (k == rounds) continue;
    const std::size_t i = index_cell(row[c[1]], n, weights_path, "i");
    const std::size_t j = index_cell(row[c[2]], n, weights_path, "j");
    entries[k].emplace_back(static_cast<int>(i), static_cast<int>(j), row[c[3]]);
  }
  data.weights.assign(rounds, core::SparseMatrix(data.n_agents, data.n_agents));
  for (std::size_t k = 0; k < rounds; ++k) {  // a repeated entry takes its last value
    data.weights[k].setFromTriplets(entries[k].begin(), entries[k].end(),
                                    [](double, double last) { return last; });
  }
  data.has_weights = true;
  return data;
}

}  // namespace otaform::analysis
