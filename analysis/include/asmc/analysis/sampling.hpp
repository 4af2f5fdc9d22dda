// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The cases of a property suite and the points of a sweep (docs/check.md, docs/sweep.md):
/// seeded per-case draws that depend only on (seed, case), grids and Latin hypercubes over
/// the parameters of a scenario.
#include <Eigen/Dense>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace asmc::analysis {

/// One parameter of a suite: a scenario key path (any key a scenario file has, e.g.
/// "disturbance.amplitude" or "initial.x1") and how its values are drawn.
struct ParameterSpec {
  std::string key;
  std::string distribution;            // uniform | log_uniform | choice
  Eigen::VectorXd low, high;           // componentwise range (size 1 for a scalar key)
  bool vector = false;                 // the key holds an array
  std::vector<nlohmann::json> values;  // choice / explicit sweep values
  int steps = 0;                       // grid points (sweep)
  std::string where;                   // "suite.toml: parameter[i]", for messages
};

/// The value of each parameter in one case (spec order); null = the scenario's own value.
using CaseValues = std::vector<nlohmann::json>;

/// Uniform in [0, 1) determined by (seed, a, b, c) alone (portable splitmix64 draws).
double unit_draw(std::uint64_t seed, std::size_t a, std::size_t b, std::size_t c);

/// Seeded draw of case `index`: depends only on (seed, index), not on other cases or threads.
CaseValues sample_case(const std::vector<ParameterSpec>& specs, std::uint64_t seed,
                       std::size_t index);

/// A number as 12 significant digits (the values a grid or a hypercube takes, read back).
std::string number_text(double v);

/// The points of a sweep's axis: its explicit values, or `steps` points from low to high
/// (linear or log scale), each as number_text prints it.
std::vector<nlohmann::json> grid_axis(const ParameterSpec& p);
/// The cartesian product of the axes, the first axis slowest.
std::vector<CaseValues> grid_points(const std::vector<std::vector<nlohmann::json>>& axes);
/// `n` points of a seeded Latin hypercube over the (scalar) parameters' ranges.
std::vector<CaseValues> latin_hypercube(const std::vector<ParameterSpec>& specs, std::size_t n,
                                        std::uint64_t seed);

}  // namespace asmc::analysis
