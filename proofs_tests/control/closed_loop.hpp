// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Test fixture: a closed loop (plant (2.1) + asmc::Controller + disturbance) integrated with
/// Boost.Odeint directly (fixed-step RK4 on the joint state (x, z), sign() inside the RHS),
/// or in the sampled way (controller at t_k, zero-order hold, RK4 substeps on the plant).
#include <rapidcheck.h>
#include <Eigen/Dense>
#include <boost/numeric/odeint/external/eigen/eigen_algebra.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <functional>
#include <sstream>
#include <vector>

#include "asmc_test/rc.hpp"

#include "asmc/common/names.hpp"
#include "asmc/control/controller.hpp"
#include "asmc/model/plant.hpp"

namespace asmc_test {

namespace odeint = boost::numeric::odeint;
using State = Eigen::VectorXd;
using Rk4 = odeint::runge_kutta4<State, double, State, double, odeint::vector_space_algebra>;
using Xi = std::function<asmc::VecN<double>(const asmc::VecN<double>& x1,
                                            const asmc::VecN<double>& x2, double t)>;

/// The disturbance-free case xi = 0.
inline asmc::VecN<double> no_disturbance(const asmc::VecN<double>& x1, const asmc::VecN<double>&,
                                         double) {
  return asmc::VecN<double>::Zero(x1.size());
}

/// An n x n matrix with entries uniform in [lo, hi] (drawn inside a property).
inline Eigen::MatrixXd matrix_in(int n, double lo, double hi) {
  const Eigen::VectorXd v = *vector_in(n * n, lo, hi);
  return v.reshaped(n, n);
}

struct Trace {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> x, z, u, signals;
};

/// Continuous mode: everything in one ODE, fixed step h, recorded every step.
inline Trace run_continuous(const asmc::Plant& plant, const asmc::Controller& ctrl, const Xi& xi,
                            const Eigen::VectorXd& x0, double t_end, double h) {
  const int n = plant.dof();
  const Eigen::VectorXd z0 = ctrl.initial_state();
  const int nz = static_cast<int>(z0.size());
  State y(2 * n + nz);
  y << x0, z0;
  auto split_u = [&](const State& s, double t, Eigen::VectorXd& u, Eigen::VectorXd& dz) {
    asmc::Measurement m{t, s.head(2 * n)};
    ctrl.evaluate(m, s.tail(nz), u, dz);
  };
  auto rhs = [&](const State& s, State& ds, double t) {
    Eigen::VectorXd u, dz;
    split_u(s, t, u, dz);
    const asmc::VecN<double> x1 = s.head(n), x2 = s.segment(n, n);
    ds.resize(s.size());
    ds.head(n) = x2;
    ds.segment(n, n) = plant.drift(x1, x2, t) + plant.input_matrix(x1, t) * u + xi(x1, x2, t);
    if (nz > 0) ds.tail(nz) = dz;
  };
  Trace tr;
  auto record = [&](const State& s, double t) {
    Eigen::VectorXd u, dz;
    split_u(s, t, u, dz);
    tr.t.push_back(t);
    tr.x.push_back(s.head(2 * n));
    tr.z.push_back(s.tail(nz));
    tr.u.push_back(u);
    tr.signals.push_back(ctrl.signals({t, s.head(2 * n)}, s.tail(nz)));
  };
  Rk4 stepper;
  const long steps = static_cast<long>(std::llround(t_end / h));
  record(y, 0.0);
  for (long k = 0; k < steps; ++k) {
    const double t = k * h;
    stepper.do_step(rhs, y, t, h);
    record(y, (k + 1) * h);
  }
  return tr;
}

/// Sampled mode: u_k = sample(...) at t_k = k h, held; the plant is integrated with
/// `substeps` RK4 steps per period.
inline Trace run_sampled(const asmc::Plant& plant, const asmc::Controller& ctrl, const Xi& xi,
                         const Eigen::VectorXd& x0, double t_end, double h, int substeps = 10) {
  const int n = plant.dof();
  Eigen::VectorXd z = ctrl.initial_state(), u;
  State x = x0;
  Trace tr;
  Rk4 stepper;
  const long steps = static_cast<long>(std::llround(t_end / h));
  for (long k = 0; k < steps; ++k) {
    const double t = k * h;
    const asmc::Measurement m{t, x};
    tr.signals.push_back(ctrl.signals(m, z));
    tr.z.push_back(z);
    ctrl.sample(m, h, z, u);
    tr.t.push_back(t);
    tr.x.push_back(x);
    tr.u.push_back(u);
    auto rhs = [&](const State& s, State& ds, double tt) {
      const asmc::VecN<double> x1 = s.head(n), x2 = s.tail(n);
      ds.resize(2 * n);
      ds.head(n) = x2;
      ds.tail(n) = plant.drift(x1, x2, tt) + plant.input_matrix(x1, tt) * u + xi(x1, x2, tt);
    };
    const double dt = h / substeps;
    for (int j = 0; j < substeps; ++j) stepper.do_step(rhs, x, t + j * dt, dt);
  }
  return tr;
}

/// A LinearAffinePlant behind the Plant interface: f = -K x1 - B x2, constant g.
inline asmc::PlantAdapter<asmc::LinearAffinePlant> linear_plant(const Eigen::MatrixXd& K,
                                                                const Eigen::MatrixXd& B,
                                                                const Eigen::MatrixXd& g) {
  return {asmc::LinearAffinePlant(K, B, g), asmc::numbered_names("q", static_cast<int>(g.rows()))};
}

}  // namespace asmc_test
