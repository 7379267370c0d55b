#pragma once
/// A numeric CSV file with a header row, read whole (for plots and analysis of output folders).

#include <filesystem>
#include <string>
#include <vector>

namespace otaform::output {

class CsvTable {
 public:
  /// Returns an empty string on success, else the reason (naming file and line).
  /// Empty or non-numeric cells read as NaN.
  std::string read(const std::filesystem::path& path);
  /// Index of a column, -1 if absent.
  int column(const std::string& name) const;
  const std::vector<std::string>& header() const { return header_; }
  const std::vector<std::vector<double>>& rows() const { return rows_; }

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace otaform::output
