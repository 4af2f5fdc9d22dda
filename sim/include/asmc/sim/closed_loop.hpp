// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The right-hand sides the simulator integrates (SPEC 3), as named objects so that a
/// benchmark can call them one at a time (bench/sim_bench.cpp):
///
/// - `PlantRhs`: sampled mode, the plant (2.1) with the input u held, dx = (x2, f + g u + xi).
/// - `ClosedLoopRhs`: continuous mode, plant and controller state in one ODE,
///   x = (x1, x2, z). One call evaluates the plant's f and g once (Plant::affine_terms) and
///   hands them to the controller (Controller::evaluate_known), so that a law evaluated at
///   the true state does not evaluate them again; it allocates nothing (buffers are sized
///   once, test_allocation).
///
/// Both count their calls in `*rhs_calls`.
#include <Eigen/Dense>

#include "asmc/sim/simulate.hpp"

namespace asmc {

/// dx = (x2, f(x, t) + g(x1, t) u + xi(x, t)) of (2.1) at the plant state x = (x1, x2).
void compute_plant_derivative(const SimProblem& p, const Eigen::VectorXd& x,
                              const Eigen::VectorXd& u, double t, Eigen::VectorXd& dx);

class PlantRhs {
 public:
  /// `u` is the held input; it must outlive the right-hand side.
  PlantRhs(const SimProblem& p, const Eigen::VectorXd& u, long long* rhs_calls)
      : p_(p), u_(u), calls_(rhs_calls) {}
  void operator()(const Eigen::VectorXd& x, Eigen::VectorXd& dx, double t) const {
    ++*calls_;
    compute_plant_derivative(p_, x, u_, t, dx);
  }

 private:
  const SimProblem& p_;
  const Eigen::VectorXd& u_;
  long long* calls_;
};

class ClosedLoopRhs {
 public:
  /// The problem must outlive the right-hand side.
  ClosedLoopRhs(const SimProblem& p, long long* rhs_calls);
  /// dx = (x2, f + g u + xi, dz/dt) at x = (x1, x2, z), with u and dz/dt of the controller at
  /// the measured state (x1, x2) + noise.
  void operator()(const Eigen::VectorXd& x, Eigen::VectorXd& dx, double t);

 private:
  const SimProblem& p_;
  long long* calls_;
  int n_;
  Eigen::Index nz_;
  Measurement m_;
  Eigen::VectorXd z_, u_, dz_;
  VecN<double> x1_, x2_, f_;
  MatN<double> g_;
};

}  // namespace asmc
