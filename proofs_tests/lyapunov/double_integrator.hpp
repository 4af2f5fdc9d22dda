// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The double integrator of the problem tests: x1'' = u + xi (K = B = 0, G = 1), and 1-D boxes.
#include "asmc/lyapunov/problems.hpp"

namespace asmc_test {

inline asmc::IntervalVector box1(double lo, double hi) {
  return asmc::IntervalVector::Constant(1, asmc::Interval(lo, hi));
}

inline asmc::lyapunov::ProblemPlant double_integrator() {
  return asmc::lyapunov::LinearPlantConfig{Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1),
                                           Eigen::MatrixXd::Identity(1, 1)};
}

}  // namespace asmc_test
