// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/sim/recorder.hpp"
#include "asmc/common/shortest.hpp"

#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace asmc {

void Recording::append(const Eigen::VectorXd& row) {
  if (static_cast<std::size_t>(row.size()) != columns_.size())
    throw std::invalid_argument("Recording::append: row has " + std::to_string(row.size()) +
                                " values for " + std::to_string(columns_.size()) + " columns");
  data_.insert(data_.end(), row.data(), row.data() + row.size());
}

std::size_t Recording::index(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return i;
  throw std::out_of_range("Recording: no column '" + name + "'");
}

bool Recording::has(const std::string& name) const {
  for (const auto& c : columns_)
    if (c == name) return true;
  return false;
}

Eigen::VectorXd Recording::column(const std::string& name) const {
  const std::size_t j = index(name);
  Eigen::VectorXd v(static_cast<Eigen::Index>(rows()));
  for (std::size_t i = 0; i < rows(); ++i) v(static_cast<Eigen::Index>(i)) = at(i, j);
  return v;
}

Eigen::VectorXd Recording::last_row() const {
  if (rows() == 0) return {};
  return Eigen::Map<const Eigen::VectorXd>(data_.data() + (rows() - 1) * columns_.size(),
                                           static_cast<Eigen::Index>(columns_.size()));
}

void Recording::add_column(const std::string& name, const Eigen::VectorXd& values) {
  if (has(name)) throw std::invalid_argument("Recording::add_column: '" + name + "' exists");
  const std::size_t n = rows(), m = columns_.size();
  if (static_cast<std::size_t>(values.size()) != n)
    throw std::invalid_argument("Recording::add_column: " + std::to_string(values.size()) +
                                " values for " + std::to_string(n) + " rows");
  std::vector<double> data;
  data.reserve(n * (m + 1));
  for (std::size_t i = 0; i < n; ++i) {
    data.insert(data.end(), data_.begin() + static_cast<std::ptrdiff_t>(i * m),
                data_.begin() + static_cast<std::ptrdiff_t>((i + 1) * m));
    data.push_back(values(static_cast<Eigen::Index>(i)));
  }
  data_ = std::move(data);
  columns_.push_back(name);
}

void Recording::write_csv(const std::filesystem::path& file) const {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  for (std::size_t j = 0; j < columns_.size(); ++j) out << (j ? "," : "") << columns_[j];
  out << "\n";
  for (std::size_t i = 0; i < rows(); ++i) {
    for (std::size_t j = 0; j < columns_.size(); ++j) out << (j ? "," : "") << shortest(at(i, j));
    out << "\n";
  }
}

}  // namespace asmc
