#pragma once
/// A numeric CSV file with a header row, read whole (for plots and analysis of output folders).
/// The cells are kept in one array, row after row (a 10^5-agent run's weights.csv has 2.4 10^6
/// rows a round: a vector per row would triple what it takes).

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace otaform::output {

class CsvTable {
 public:
  /// One row's cells.
  class Row {
   public:
    Row(const double* cells, std::size_t size) : cells_(cells), size_(size) {}
    double operator[](std::size_t c) const { return cells_[c]; }
    double at(std::size_t c) const {
      if (c >= size_) throw std::out_of_range("CsvTable::Row::at: no cell " + std::to_string(c));
      return cells_[c];
    }
    std::size_t size() const { return size_; }
    const double* begin() const { return cells_; }
    const double* end() const { return cells_ + size_; }
    /// Cell by cell, as std::vector<double> compares (a NaN cell equals nothing).
    bool operator==(const Row& other) const {
      return size_ == other.size_ && std::equal(begin(), end(), other.begin());
    }
    bool operator!=(const Row& other) const { return !(*this == other); }

   private:
    const double* cells_;
    std::size_t size_;
  };

  /// The rows, in file order: indexable and iterable.
  class Rows {
   public:
    class Iterator {
     public:
      Iterator(const double* at, std::size_t width) : at_(at), width_(width) {}
      Row operator*() const { return {at_, width_}; }
      Iterator& operator++() {
        at_ += width_;
        return *this;
      }
      bool operator!=(const Iterator& other) const { return at_ != other.at_; }

     private:
      const double* at_;
      std::size_t width_;
    };
    Rows(const std::vector<double>& cells, std::size_t width) : cells_(cells), width_(width) {}
    std::size_t size() const { return width_ == 0 ? 0 : cells_.size() / width_; }
    bool empty() const { return size() == 0; }
    Row operator[](std::size_t r) const { return {cells_.data() + r * width_, width_}; }
    Row at(std::size_t r) const {
      if (r >= size()) throw std::out_of_range("CsvTable::Rows::at: no row " + std::to_string(r));
      return (*this)[r];
    }
    Row back() const { return (*this)[size() - 1]; }
    Iterator begin() const { return {cells_.data(), width_}; }
    Iterator end() const { return {cells_.data() + size() * width_, width_}; }

   private:
    const std::vector<double>& cells_;
    std::size_t width_;
  };

  /// Returns an empty string on success, else the reason (naming file and line).
  /// Empty or non-numeric cells read as NaN.
  std::string read(const std::filesystem::path& path);
  /// Index of a column, -1 if absent.
  int column(const std::string& name) const;
  const std::vector<std::string>& header() const { return header_; }
  Rows rows() const { return {cells_, header_.size()}; }

 private:
  std::vector<std::string> header_;
  std::vector<double> cells_;  ///< row-major, header_.size() a row
};

}  // namespace otaform::output
