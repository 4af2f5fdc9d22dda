// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Formula systems of the hand-derived test problems (closed forms in each test).
#include <string>
#include <vector>

#include "asmc/filippov/system.hpp"

namespace asmc_test {

using asmc::filippov::FormulaSystemSpec;
using asmc::filippov::FormulaText;
using asmc::filippov::SwitchingInput;

inline FormulaText ft(const std::string& s, const std::string& key = "test") {
  return {s, "test.toml: " + key};
}

inline std::vector<FormulaText> fts(const std::vector<std::string>& v, const std::string& key) {
  std::vector<FormulaText> r;
  for (std::size_t i = 0; i < v.size(); ++i)
    r.push_back(ft(v[i], key + "[" + std::to_string(i) + "]"));
  return r;
}

/// Input form: one input per surface, u_j in {minus_j, plus_j}.
inline FormulaSystemSpec input_system(std::vector<std::string> states,
                                      std::vector<std::string> surfaces,
                                      std::vector<std::string> field,
                                      std::vector<std::string> inputs,
                                      std::vector<std::pair<std::string, std::string>> values,
                                      std::vector<std::pair<std::string, double>> params = {}) {
  FormulaSystemSpec s;
  s.where = "test.toml";
  s.states = std::move(states);
  s.parameters = std::move(params);
  s.surfaces = fts(surfaces, "system.surfaces");
  s.field = fts(field, "system.field");
  for (std::size_t i = 0; i < inputs.size(); ++i)
    s.inputs.push_back({inputs[i], static_cast<int>(i), ft(values[i].first, "inputs.minus"),
                        ft(values[i].second, "inputs.plus")});
  return s;
}

/// Piecewise form: pieces[pattern] is the field for that sign pattern.
inline FormulaSystemSpec piecewise_system(std::vector<std::string> states,
                                          std::vector<std::string> surfaces,
                                          std::vector<std::vector<std::string>> pieces,
                                          std::vector<std::pair<std::string, double>> params = {}) {
  FormulaSystemSpec s;
  s.where = "test.toml";
  s.states = std::move(states);
  s.parameters = std::move(params);
  s.surfaces = fts(surfaces, "system.surfaces");
  for (std::size_t p = 0; p < pieces.size(); ++p)
    s.pieces.push_back(fts(pieces[p], "pieces" + std::to_string(p)));
  return s;
}

}  // namespace asmc_test
