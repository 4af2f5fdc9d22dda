// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/sim/closed_loop.hpp"

#include "ideal.hpp"

namespace asmc {

namespace {

/// The acceleration f + g u + xi of (2.1) from f and g already evaluated at (x1, x2, t).
void write_derivative(const SimProblem& p, const VecN<double>& x1, const VecN<double>& x2, double t,
                      const VecN<double>& f, const MatN<double>& g, const VecN<double>& u,
                      Eigen::Ref<Eigen::VectorXd> dx) {
  const Eigen::Index n = x1.size();
  dx.head(n) = x2;
  dx.segment(n, n) = f + g * u + evaluate(p.disturbance, x1, x2, t);
}

}  // namespace

void compute_plant_derivative(const SimProblem& p, const Eigen::VectorXd& x,
                              const Eigen::VectorXd& u, double t, Eigen::VectorXd& dx) {
  const int n = p.plant->dof();
  const VecN<double> x1 = x.head(n), x2 = x.segment(n, n);
  VecN<double> f;
  MatN<double> g;
  p.plant->affine_terms(x1, x2, t, f, g);
  dx.resize(2 * n);
  write_derivative(p, x1, x2, t, f, g, VecN<double>(u), dx);
}

ClosedLoopRhs::ClosedLoopRhs(const SimProblem& p, long long* rhs_calls)
    : p_(p),
      calls_(rhs_calls),
      n_(p.plant->dof()),
      nz_(p.controller->initial_state().size()),
      m_{0.0, Eigen::VectorXd(2 * n_)},
      z_(nz_),
      u_(n_),
      dz_(nz_),
      x1_(n_),
      x2_(n_),
      f_(n_),
      g_(n_, n_) {}

void ClosedLoopRhs::operator()(const Eigen::VectorXd& x, Eigen::VectorXd& dx, double t) {
  ++*calls_;
  x1_ = x.head(n_);
  x2_ = x.segment(n_, n_);
  p_.plant->affine_terms(x1_, x2_, t, f_, g_);
  m_.t = t;
  m_.x = x.head(2 * n_);
  detail::add_noise(p_.noise, t, m_.x);
  z_ = x.tail(nz_);
  p_.controller->evaluate_known(m_, z_, PlantTerms{x1_, x2_, t, f_, g_}, u_, dz_);
  dx.resize(x.size());
  write_derivative(p_, x1_, x2_, t, f_, g_, VecN<double>(u_), dx.head(2 * n_));
  dx.tail(nz_) = dz_;
}

}  // namespace asmc
