// SPDX-License-Identifier: GPL-3.0-or-later
/// \file
/// run_tether: the flexible tether on ROS2/KLU beside the rigid rod on Dormand-Prince.
#include "asmc/sim/tether_run.hpp"

#include <boost/numeric/odeint/external/eigen/eigen_algebra.hpp>
#include <boost/numeric/odeint/integrate/integrate_adaptive.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <chrono>
#include <cmath>
#include <numbers>

#include "asmc/common/errors.hpp"

namespace asmc {

namespace odeint = boost::numeric::odeint;

namespace {
using RigidState = Eigen::Vector4d;
using RigidDopri5 = odeint::runge_kutta_dopri5<RigidState, double, RigidState, double,
                                               odeint::vector_space_algebra>;

double wrapped(double a) {
  return std::remainder(a, 2 * std::numbers::pi);
}
}  // namespace

TetherRunResult run_tether(const FlexibleTether& model, const Eigen::Vector4d& angles0,
                           const TetherRunSettings& s) {
  const auto start = std::chrono::steady_clock::now();
  SparseOdeSystem system;
  system.pattern = model.jacobian_pattern();
  system.rhs = [&model](double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
    model.derivative(x, dx);
  };
  system.jacobian = [&model](double, const Eigen::VectorXd& x, SparseOdeSystem::Sparse& J) {
    model.jacobian(x, J);
  };
  SparseRosenbrock stepper(std::move(system));

  std::vector<std::string> columns{"t", "alpha", "beta", "dalpha", "dbeta"};
  if (s.rigid_reference)
    for (const char* c : {"rigid_alpha", "rigid_beta", "rigid_dalpha", "rigid_dbeta"})
      columns.emplace_back(c);
  for (const char* c : {"tension_carrier", "tension_module", "tension_min", "tension_max",
                        "slack_segments", "jacobi"})
    columns.emplace_back(c);
  TetherRunResult r;
  r.recording = Recording(columns);

  const RigidTether rigid(model.orbital_rate(), model.parameters().omega_z);
  RigidState xr = rigid_tether_initial_state(model, angles0);
  double tr = 0;
  auto controlled = odeint::make_controlled(s.rigid_tol, s.rigid_tol, RigidDopri5());
  auto rigid_rhs = [&rigid](const RigidState& x, RigidState& dx, double) {
    dx = rigid.derivative(x);
  };

  const Eigen::VectorXd x0 = flexible_tether_initial_state(model, angles0);
  const double e0 = model.jacobi_integral(x0);
  bool first = true;
  auto observer = [&](double t, const Eigen::VectorXd& x) {
    Eigen::VectorXd row(Eigen::Index(columns.size()));
    const Eigen::Vector4d a = model.angles(x, t);
    Eigen::Index k = 0;
    row(k++) = t;
    row.segment<4>(k) = a;
    k += 4;
    if (s.rigid_reference) {
      if (t > tr) {
        odeint::integrate_adaptive(controlled, rigid_rhs, xr, tr, t, std::min(1e-3, t - tr));
        tr = t;
      }
      const Eigen::Vector4d ar = rigid.angles(xr, t);
      row.segment<4>(k) = ar;
      k += 4;
      r.max_alpha_error = std::max(r.max_alpha_error, std::abs(wrapped(a(0) - ar(0))));
      r.max_beta_error = std::max(r.max_beta_error, std::abs(a(1) - ar(1)));
    }
    const Eigen::VectorXd tension = model.tensions(x);
    const long slack = long((tension.array() == 0.0).count());
    row(k++) = tension(0);
    row(k++) = tension(tension.size() - 1);
    row(k++) = tension.minCoeff();
    row(k++) = tension.maxCoeff();
    row(k++) = double(slack);
    const double e = model.jacobi_integral(x);
    row(k++) = e;
    r.recording.append(row);
    r.jacobi_drift = std::max(r.jacobi_drift, std::abs(e - e0) / std::abs(e0));
    r.tension_min = first ? tension.minCoeff() : std::min(r.tension_min, tension.minCoeff());
    r.tension_max = first ? tension.maxCoeff() : std::max(r.tension_max, tension.maxCoeff());
    if (slack > 0) ++r.slack_samples;
    first = false;
  };
  const SparseImplicitResult res =
      integrate_sparse_implicit(stepper, x0, 0.0, s.integrator, observer);
  r.counters = res.counters;
  r.klu_bytes = stepper.factorization_bytes();
  r.failed = res.failed;
  r.message = res.message;
  r.t_final = res.t;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::vector<TetherConvergenceRun> run_tether_convergence(const FlexibleTetherParameters& parameters,
                                                         const Eigen::Vector4d& angles0,
                                                         TetherRunSettings settings,
                                                         const std::vector<double>& moduli,
                                                         const std::vector<int>& segments) {
  settings.rigid_reference = true;
  std::vector<TetherConvergenceRun> runs;
  for (const double e : moduli)
    for (const int n : segments) {
      FlexibleTetherParameters p = parameters;
      p.segments = n;
      p.elastic_modulus = e;
      TetherConvergenceRun run{n, e, run_tether(FlexibleTether(p), angles0, settings)};
      if (run.result.failed)
        throw NumericalFailure("convergence run N = " + std::to_string(n) + ": " +
                               run.result.message);
      run.result.recording = Recording();
      runs.push_back(std::move(run));
    }
  return runs;
}

}  // namespace asmc
