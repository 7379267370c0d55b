#include "output/csv_table.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string_view>

namespace otaform::output {
namespace {

/// The cells of `line` between commas (a trailing comma ends with an empty cell).
void split(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  if (line.empty()) return;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

}  // namespace

std::string CsvTable::read(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) return "cannot read " + path.string();
  std::string line;
  if (!std::getline(f, line)) return path.string() + ": empty file, expected a header row";
  std::vector<std::string_view> cells;
  split(line, cells);
  header_.assign(cells.begin(), cells.end());
  cells_.clear();
  std::string cell;  // strtod needs a terminated string
  for (int lineno = 2; std::getline(f, line); ++lineno) {
    if (line.empty()) continue;
    split(line, cells);
    if (cells.size() != header_.size()) {
      return path.string() + ":" + std::to_string(lineno) + ": " + std::to_string(cells.size()) +
             " cells, expected " + std::to_string(header_.size());
    }
    for (const std::string_view text : cells) {
      cell.assign(text);
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      cells_.push_back((end != cell.c_str() && *end == '\0') ? v : std::nan(""));
    }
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
