// SPDX-License-Identifier: GPL-3.0-or-later
// The SMC closed loop as a discontinuous system (asmc/filippov/smc_closed_loop.hpp).
#include "asmc/filippov/smc_closed_loop.hpp"

#include "asmc/common/shortest.hpp"

namespace asmc::filippov {
namespace {

/// A formula number: the shortest round-trip text ("x.0" for integers).
std::string number(double v) {
  return toml_float_text(v);
}

}  // namespace

FormulaSystemSpec smc_closed_loop(const SmcClosedLoopConfig& config) {
  const int n = static_cast<int>(config.c.size());
  FormulaSystemSpec spec;
  spec.parameters = config.parameters;
  for (int i = 0; i < n; ++i) spec.states.push_back("q" + std::to_string(i + 1));
  for (int i = 0; i < n; ++i) spec.states.push_back("v" + std::to_string(i + 1));
  for (int i = 0; i < n; ++i) {
    const std::string& q = spec.states[i];
    const std::string& v = spec.states[n + i];
    spec.surfaces.push_back(
        {v + " + " + number(config.c(i)) + "*(" + q + " - (" + number(config.x1_target(i)) + "))",
         ""});
    spec.field.push_back({v, ""});
  }
  for (int i = 0; i < n; ++i) {
    const std::string known = config.cancel_known
                                  ? "-" + number(config.c(i)) + "*v" + std::to_string(i + 1)
                                  : "(" + config.drift[i] + ")";
    spec.field.push_back(
        {known + " + w" + std::to_string(i + 1) + " + (" + number(config.xi(i)) + ")", ""});
  }
  for (int i = 0; i < n; ++i)
    spec.inputs.push_back(
        {"w" + std::to_string(i + 1), i, {number(config.k), ""}, {number(-config.k), ""}});
  return spec;
}

std::vector<std::string> linear_drift(const Eigen::MatrixXd& stiffness,
                                      const Eigen::MatrixXd& damping) {
  std::vector<std::string> f;
  for (Eigen::Index i = 0; i < stiffness.rows(); ++i) {
    std::string row = "0";
    for (Eigen::Index j = 0; j < stiffness.cols(); ++j) {
      const std::string q = "q" + std::to_string(j + 1), v = "v" + std::to_string(j + 1);
      row +=
          " - (" + number(stiffness(i, j)) + ")*" + q + " - (" + number(damping(i, j)) + ")*" + v;
    }
    f.push_back(row);
  }
  return f;
}

}  // namespace asmc::filippov
