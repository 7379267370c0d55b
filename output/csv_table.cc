#include "output/csv_table.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace otaform::output {
namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}
}  // namespace

std::string CsvTable::read(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) return "cannot read " + path.string();
  std::string line;
  if (!std::getline(f, line)) return path.string() + ": empty file, expected a header row";
  header_ = split(line);
  rows_.clear();
  for (int lineno = 2; std::getline(f, line); ++lineno) {
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != header_.size()) {
      return path.string() + ":" + std::to_string(lineno) + ": " + std::to_string(cells.size()) +
             " cells, expected " + std::to_string(header_.size());
    }
    std::vector<double> row(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      row[c] = (end != cells[c].c_str() && *end == '\0') ? v : std::nan("");
    }
    rows_.push_back(std::move(row));
  }
  return "";
}

int CsvTable::column(const std::string& name) const {
  for (std::size_t c = 0; c < header_.size(); ++c) {
    if (header_[c] == name) return static_cast<int>(c);
  }
  return -1;
}

}  // namespace otaform::output
