// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Recording of a run: named columns, one row per recorded instant, written as CSV with a
/// header row. Decimation is the simulator's (`record_every`).
#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

namespace asmc {

class Recording {
 public:
  Recording() = default;
  explicit Recording(std::vector<std::string> columns) : columns_(std::move(columns)) {}

  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return data_.size() / std::max<std::size_t>(1, columns_.size()); }
  void append(const Eigen::VectorXd& row);
  double at(std::size_t row, std::size_t col) const { return data_[row * columns_.size() + col]; }
  /// Column index by name; throws std::out_of_range if absent.
  std::size_t index(const std::string& name) const;
  bool has(const std::string& name) const;
  /// A whole column as a vector.
  Eigen::VectorXd column(const std::string& name) const;
  /// The last row.
  Eigen::VectorXd last_row() const;
  /// Appends a column (one value per row) after the recorded ones; throws
  /// std::invalid_argument on a size mismatch or a name already present.
  void add_column(const std::string& name, const Eigen::VectorXd& values);

  /// CSV with a header row, full double precision (17 significant digits).
  void write_csv(const std::filesystem::path& file) const;

 private:
  std::vector<std::string> columns_;
  std::vector<double> data_;
};

}  // namespace asmc
