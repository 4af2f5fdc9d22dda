// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// A sparse linearly implicit stepper for stiff systems (issue 8): the two-stage Rosenbrock
/// method ROS2 of Verwer, Spee, Blom and Hundsdorfer (1999), L-stable, order 2, with an
/// embedded order-1 solution for step control. Every stage solves with
///   W = I - gamma h J,   gamma = 1 + 1/sqrt(2),
/// J the system's sparse Jacobian in compressed-column form; W is factorized by SuiteSparse
/// KLU, whose symbolic analysis (ordering, block triangular form) is computed once for the
/// fixed pattern and reused by every numeric factorization. odeint has no sparse implicit
/// stepper; the method is ours, the factorization is the library's (docs/flexible-tether.md).
///
///   W k1 = f(t, x)
///   W k2 = f(t + h, x + h k1) - 2 k1
///   x_new = x + 3/2 h k1 + 1/2 h k2,      error = x_new - (x + h k1) = h/2 (k1 + k2).
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <functional>
#include <limits>
#include <memory>
#include <string>

namespace asmc {

/// x' = f(t, x) with a Jacobian of fixed sparsity pattern.
struct SparseOdeSystem {
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  /// dxdt = f(t, x) (resized by the callee).
  std::function<void(double t, const Eigen::VectorXd& x, Eigen::VectorXd& dxdt)> rhs;
  /// Writes df/dx(t, x) into J, which has `pattern` (values only).
  std::function<void(double t, const Eigen::VectorXd& x, Sparse& J)> jacobian;
  /// Square, compressed, containing every diagonal entry (explicit zeros allowed).
  Sparse pattern;
};

struct SparseImplicitSettings {
  double t_end = 1;
  double h0 = 1e-4;      ///< first trial step
  double h_min = 1e-14;  ///< below this the run stops (numerical failure)
  double h_max = std::numeric_limits<double>::infinity();
  double abs_tol = 1e-8;
  double rel_tol = 1e-6;
  /// Observer interval; steps end exactly on t0 + k record_every. 0: every accepted step.
  double record_every = 0;
  long max_steps = 100000000;
};

struct SparseImplicitCounters {
  long steps = 0;     ///< accepted steps (set by integrate_sparse_implicit)
  long rejected = 0;  ///< rejected trial steps (set by integrate_sparse_implicit)
  long rhs_calls = 0;
  long jacobians = 0;          ///< Jacobian evaluations (one per accepted step)
  long factorizations = 0;     ///< numeric KLU factorizations
  long symbolic_analyses = 0;  ///< KLU symbolic analyses (1: the pattern never changes)
};

/// One ROS2 step at a time on a fixed system. Not thread-safe (owns the factorization).
class SparseRosenbrock {
 public:
  /// \throws std::invalid_argument if the pattern is not square, compressed, with diagonal.
  explicit SparseRosenbrock(SparseOdeSystem system);
  ~SparseRosenbrock();
  SparseRosenbrock(const SparseRosenbrock&) = delete;
  SparseRosenbrock& operator=(const SparseRosenbrock&) = delete;

  /// A trial step of size h from (t, x): x_new and the weighted RMS error norm
  /// (accept when <= 1). Returns +inf when W cannot be factorized or a value is not finite.
  /// The Jacobian is evaluated once per distinct (t, x) and reused by retries with smaller h.
  double step(double t, const Eigen::VectorXd& x, double h, Eigen::VectorXd& x_new, double abs_tol,
              double rel_tol);
  /// Forget the cached Jacobian (call when x changed between steps by other means).
  void invalidate();
  const SparseImplicitCounters& counters() const;
  /// Bytes KLU holds now (symbolic and numeric factorization; klu_common.memusage).
  std::size_t factorization_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct SparseImplicitResult {
  Eigen::VectorXd x;  ///< state at t
  double t = 0;
  bool failed = false;  ///< step size fell below h_min, or max_steps
  std::string message;
  SparseImplicitCounters counters;
};

/// Integrates from (t0, x0) to settings.t_end with error-controlled ROS2 steps; calls
/// observer(t, x) at t0, at every record instant and at the end. A failure stops the run
/// with `failed` set and a message (the observer has seen the partial trajectory).
SparseImplicitResult integrate_sparse_implicit(
    SparseRosenbrock& stepper, Eigen::VectorXd x0, double t0,
    const SparseImplicitSettings& settings,
    const std::function<void(double, const Eigen::VectorXd&)>& observer);

}  // namespace asmc
