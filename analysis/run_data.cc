#include "analysis/run_data.h"

#include <cmath>
#include <stdexcept>

#include "output/csv_table.h"

namespace otaform::analysis {
namespace {

output::CsvTable read_table(const std::filesystem::path& path,
                            const std::vector<std::string>& columns, std::vector<int>& index) {
  output::CsvTable table;
  if (std::string err = table.read(path); !err.empty()) throw std::runtime_error(err);
  index.clear();
  for (const auto& c : columns) {
    index.push_back(table.column(c));
    if (index.back() < 0) throw std::runtime_error(path.string() + ": no column '" + c + "'");
  }
  return table;
}

}  // namespace

RunData load_run_data(const std::filesystem::path& run_dir) {
  RunData data;
  std::vector<int> c;
  const auto agents =
      read_table(run_dir / "agents.csv", {"k", "t", "agent", "x", "y", "ref_x", "ref_y"}, c);
  int instants = 0;
  for (const auto& row : agents.rows()) {
    instants = std::max(instants, static_cast<int>(row[c[0]]) + 1);
    data.n_agents = std::max(data.n_agents, static_cast<int>(row[c[2]]) + 1);
  }
  if (instants == 0) throw std::runtime_error((run_dir / "agents.csv").string() + ": no rows");
  const std::size_t n = static_cast<std::size_t>(data.n_agents);
  std::vector<std::vector<core::Vec2>> refs(static_cast<std::size_t>(instants),
                                            std::vector<core::Vec2>(n, core::Vec2::Zero()));
  data.realised.positions = refs;
  data.times.assign(static_cast<std::size_t>(instants), 0.0);
  for (const auto& row : agents.rows()) {
    const auto k = static_cast<std::size_t>(row[c[0]]);
    const auto i = static_cast<std::size_t>(row[c[2]]);
    data.times[k] = row[c[1]];
    data.realised.positions[k][i] = core::Vec2(row[c[3]], row[c[4]]);
    refs[k][i] = core::Vec2(row[c[5]], row[c[6]]);
  }
  refs.pop_back();  // the last instant's reference is the one still held: no round at t_K
  data.realised.references = std::move(refs);

  const auto weights_path = run_dir / "weights.csv";
  if (!std::filesystem::exists(weights_path)) return data;
  const auto weights = read_table(weights_path, {"k", "i", "j", "h"}, c);
  data.weights.assign(static_cast<std::size_t>(data.rounds()),
                      core::Matrix::Zero(data.n_agents, data.n_agents));
  for (const auto& row : weights.rows()) {
    const int k = static_cast<int>(row[c[0]]), i = static_cast<int>(row[c[1]]),
              j = static_cast<int>(row[c[2]]);
    // A run that broke off (summary.json: "incomplete") ends on a round's instant: its H_k is
    // recorded but the interval after it never was. Its rounds are those before.
    if (k == data.rounds()) continue;
    if (k < 0 || k >= data.rounds() || i < 0 || i >= data.n_agents || j < 0 || j >= data.n_agents) {
      throw std::runtime_error(weights_path.string() + ": entry (k, i, j) = (" + std::to_string(k) +
                               ", " + std::to_string(i) + ", " + std::to_string(j) +
                               ") out of range");
    }
    data.weights[static_cast<std::size_t>(k)](i, j) = row[c[3]];
  }
  data.has_weights = true;
  return data;
}

}  // namespace otaform::analysis
