// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The double integrator of the problem tests: x1'' = u + xi (K = B = 0, G = 1), 1-D boxes, and
// a 1-dof linear plant factory for the margin functors.
#include "asmc/lyapunov/problems.hpp"

namespace asmc_test {

inline asmc::IntervalVector box1(double lo, double hi) {
  return asmc::IntervalVector::Constant(1, asmc::Interval(lo, hi));
}

inline asmc::lyapunov::ProblemPlant double_integrator() {
  return asmc::lyapunov::LinearPlantConfig{Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1),
                                           Eigen::MatrixXd::Identity(1, 1)};
}

/// Plant factory: a 1-dof linear plant x2' = -K x1 - B x2 + G u with fixed coefficients.
struct LinearFactory1 {
  double K = 0, B = 0, G = 1;
  template <class S>
  asmc::LinearAffinePlantTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    asmc::MatN<S> k(1, 1), b(1, 1), g(1, 1);
    k(0, 0) = S(K);
    b(0, 0) = S(B);
    g(0, 0) = S(G);
    return asmc::LinearAffinePlantTpl<S>(k, b, g);
  }
};

}  // namespace asmc_test
