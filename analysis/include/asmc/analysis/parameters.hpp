// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The parameters of a claim measure as the analysis reads them: a small key/value view the
/// caller implements over its own format (apps/: a TOML table, whose messages name the file
/// and the key), and `KeyValues`, a plain map for C++ users and tests.
#include <map>
#include <string>
#include <variant>

namespace asmc::analysis {

/// A table of named numbers and strings. `string(key)` and `number(key)` call `fail` for a
/// missing key or a value of another type; `fail` throws (InputError naming the key).
class Parameters {
 public:
  virtual ~Parameters() = default;
  virtual bool has(const std::string& key) const = 0;
  virtual std::string string(const std::string& key) const = 0;
  virtual double number(const std::string& key) const = 0;
  [[noreturn]] virtual void fail(const std::string& key, const std::string& message) const = 0;

  /// The value, or `fallback` when the key is absent.
  std::string string(const std::string& key, const std::string& fallback) const;
  double number(const std::string& key, double fallback) const;
  /// A number > 0 (`fallback` when absent); fail() names the key otherwise.
  double positive(const std::string& key, double fallback) const;
  /// A number >= 0 (`fallback`, possibly a sentinel such as -1, when absent).
  double nonnegative(const std::string& key, double fallback) const;
};

/// Parameters held in a map; messages read "<where>.<key>: ...".
class KeyValues : public Parameters {
 public:
  using Value = std::variant<double, std::string>;
  explicit KeyValues(std::map<std::string, Value> values, std::string where = "claim")
      : values_(std::move(values)), where_(std::move(where)) {}
  bool has(const std::string& key) const override;
  std::string string(const std::string& key) const override;
  double number(const std::string& key) const override;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const override;
  using Parameters::number;
  using Parameters::string;

 private:
  std::map<std::string, Value> values_;
  std::string where_;
};

}  // namespace asmc::analysis
