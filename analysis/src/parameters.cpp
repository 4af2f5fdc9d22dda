// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/analysis/parameters.hpp"

#include "asmc/common/errors.hpp"

namespace asmc::analysis {

std::string Parameters::string(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}
double Parameters::number(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}
double Parameters::positive(const std::string& key, double fallback) const {
  if (!has(key)) return fallback;
  const double v = number(key);
  if (!(v > 0)) fail(key, "must be positive (got " + std::to_string(v) + ")");
  return v;
}
double Parameters::nonnegative(const std::string& key, double fallback) const {
  if (!has(key)) return fallback;
  const double v = number(key);
  if (!(v >= 0)) fail(key, "must be >= 0 (got " + std::to_string(v) + ")");
  return v;
}

bool KeyValues::has(const std::string& key) const {
  return values_.count(key) > 0;
}
std::string KeyValues::string(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) fail(key, "missing (a string is required)");
  if (!std::holds_alternative<std::string>(it->second))
    fail(key, "expected a string, got a number");
  return std::get<std::string>(it->second);
}
double KeyValues::number(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) fail(key, "missing (a number is required)");
  if (!std::holds_alternative<double>(it->second)) fail(key, "expected a number, got a string");
  return std::get<double>(it->second);
}
void KeyValues::fail(const std::string& key, const std::string& message) const {
  throw InputError(where_ + "." + key, message);
}

}  // namespace asmc::analysis
