// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/suite.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "asmc/app/quote.hpp"
#include "asmc/app/scenario.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/common/shortest.hpp"

namespace fs = std::filesystem;

namespace asmc::app {
namespace {

Eigen::VectorXd bound_vector(const TomlSection& t, const std::string& key, bool* is_vector) {
  if (!t.has(key)) t.fail(key, "missing (a number, or an array for an array key)");
  try {
    const double v = t.number(key);
    *is_vector = false;
    return Eigen::VectorXd::Constant(1, v);
  } catch (const InputError&) {
    *is_vector = true;
    return t.vector(key);
  }
}

}  // namespace

std::vector<ParameterSpec> read_parameters(const TomlSection& suite, bool sweep) {
  std::vector<ParameterSpec> out;
  for (const TomlSection& t : suite.sections("parameter")) {
    ParameterSpec p;
    p.where = t.where("");
    p.key = t.string("key");
    if (p.key.empty() || p.key.find('=') != std::string::npos)
      t.fail("key", "expected a scenario key path such as disturbance.amplitude");
    for (const auto& q : out)
      if (q.key == p.key) t.fail("key", "parameter '" + p.key + "' is given twice");
    if (t.has("values")) {
      // explicit values: numbers or strings (a choice, or the points of a sweep)
      const std::string dist = t.choice("distribution", {"choice"}, "choice");
      p.distribution = dist;
      try {
        for (double v : t.vector("values")) p.values.emplace_back(v);
      } catch (const InputError&) {
        p.values.clear();
        for (const auto& s : t.strings("values")) p.values.emplace_back(s);
      }
      if (p.values.empty()) t.fail("values", "expected at least one value");
    } else {
      const std::vector<std::string> dists =
          sweep ? std::vector<std::string>{"linear", "log"}
                : std::vector<std::string>{"uniform", "log_uniform"};
      p.distribution = t.choice(sweep ? "scale" : "distribution", dists, dists[0]);
      if (p.distribution == "linear") p.distribution = "uniform";
      if (p.distribution == "log") p.distribution = "log_uniform";
      bool vlow = false, vhigh = false;
      p.low = bound_vector(t, "low", &vlow);
      p.high = bound_vector(t, "high", &vhigh);
      if (vlow != vhigh || p.low.size() != p.high.size())
        t.fail("high", "low and high must both be numbers or arrays of one length");
      p.vector = vlow;
      for (Eigen::Index i = 0; i < p.low.size(); ++i) {
        if (!(p.low(i) <= p.high(i))) t.fail("high", "must be >= low");
        if (p.distribution == "log_uniform" && !(p.low(i) > 0))
          t.fail("low", "a log scale needs low > 0");
      }
      if (sweep) {
        p.steps = static_cast<int>(t.integer_in("steps", 5, 1, 10000));
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::string value_text(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {
    std::string s;
    for (const auto& e : v) s += (s.empty() ? "" : ";") + value_text(e);
    return s;
  }
  return shortest_text(v.get<double>());
}

namespace {
/// The number of components of p's values (1 for a scalar key).
std::size_t value_width(const ParameterSpec& p) {
  std::size_t w = p.vector ? static_cast<std::size_t>(p.low.size()) : 1;
  for (const auto& v : p.values)
    if (v.is_array()) w = std::max(w, v.size());
  return std::max<std::size_t>(w, 1);
}
}  // namespace

std::vector<std::string> value_columns(const ParameterSpec& p) {
  const std::size_t w = value_width(p);
  const bool array = p.vector || std::any_of(p.values.begin(), p.values.end(),
                                             [](const auto& v) { return v.is_array(); });
  if (!array) return {csv_field(p.key)};
  std::vector<std::string> out;
  for (std::size_t i = 0; i < w; ++i)
    out.push_back(csv_field(p.key + "[" + std::to_string(i) + "]"));
  return out;
}

std::string value_cells(const ParameterSpec& p, const nlohmann::json& v) {
  const std::size_t n = value_columns(p).size();
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    const nlohmann::json& e =
        v.is_array() ? (i < v.size() ? v[i] : nlohmann::json()) : (i == 0 ? v : nlohmann::json());
    s += "," + (e.is_string() ? csv_field(e.get<std::string>()) : value_text(e));
  }
  return s;
}

namespace {
/// TOML text of a value: the shortest round-trip number, so the case replays bit for bit.
std::string toml_text(const nlohmann::json& v) {
  if (v.is_string()) return nlohmann::json(v).dump();
  if (v.is_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + toml_text(v[i]);
    return s + "]";
  }
  return toml_float_text(v.get<double>());
}
}  // namespace

std::vector<std::string> case_overrides(const std::vector<ParameterSpec>& specs,
                                        const CaseValues& values,
                                        const std::vector<std::string>& extra) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < specs.size() && i < values.size(); ++i)
    if (!values[i].is_null()) out.push_back(specs[i].key + "=" + toml_text(values[i]));
  out.insert(out.end(), extra.begin(), extra.end());
  return out;
}

fs::path resolve_scenario(const TomlSection& suite, const std::string& key,
                          const fs::path& suite_file) {
  const fs::path p = suite.string(key);
  const fs::path full = p.is_absolute() ? p : suite_file.parent_path() / p;
  if (!fs::is_regular_file(full)) suite.fail(key, "no such scenario file: " + full.string());
  return full.lexically_normal();
}

RunData run_case(const fs::path& scenario, const std::vector<std::string>& overrides) {
  Scenario sc = load_scenario(scenario, overrides);
  SimResult r = simulate(sc.problem(), sc.settings);
  return RunData{std::move(sc), std::move(r)};
}

}  // namespace asmc::app
