// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/control/controllers.hpp"

#include <cmath>
#include <stdexcept>

#include "asmc/common/errors.hpp"
#include "asmc/common/names.hpp"

namespace asmc {
namespace {

void append(std::vector<std::string>& a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
}
void require_size(const std::string& who, const char* what, const Eigen::VectorXd& v, int n) {
  if (v.size() != n)
    throw InputError(who, std::string(what) + " must have " + std::to_string(n) + " entries, got " +
                              std::to_string(v.size()));
}
void require_positive(const std::string& who, const char* what, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) throw InputError(who, std::string(what) + " must be > 0");
}
VecN<double> head(const Measurement& m, int n) {
  return m.x.head(n);
}
Eigen::VectorXd solve(const MatN<double>& g, const VecN<double>& v) {
  return g.partialPivLu().solve(v);
}
}  // namespace

// ---- adaptive SMC with the super-twisting observer (3.10)-(3.13) ---------------------------

ObserverSmcController::ObserverSmcController(const Plant& plant, ObserverSmcConfig config)
    : plant_(plant), cfg_(std::move(config)) {
  const int n = plant_.dof();
  const auto& p = cfg_.law;
  require_size(name(), "c", p.c, n);
  require_size(name(), "x1_target", p.x1_target, n);
  if (cfg_.x1_hat0.size() == 0) cfg_.x1_hat0 = Eigen::VectorXd::Zero(n);
  if (cfg_.x2_hat0.size() == 0) cfg_.x2_hat0 = Eigen::VectorXd::Zero(n);
  require_size(name(), "x1_hat0", cfg_.x1_hat0, n);
  require_size(name(), "x2_hat0", cfg_.x2_hat0, n);
  for (double v : {p.p0, p.p1, p.p2, p.alpha, p.eps, p.rho})
    require_positive(name(), "p0, p1, p2, alpha, eps, rho", v);
  if (!(p.gamma > 1.0)) throw InputError(name(), "gamma must be > 1");
  if (p.e2_plus < 0.0 || p.L_f < 0.0 || p.xi_plus < 0.0)
    throw InputError(name(), "e2_plus, L_f, xi_plus must be >= 0");
}

Eigen::VectorXd ObserverSmcController::initial_state() const {
  const int n = plant_.dof();
  Eigen::VectorXd z(2 * n);
  z << cfg_.x1_hat0, cfg_.x2_hat0;
  return z;
}

std::vector<std::string> ObserverSmcController::state_names() const {
  auto names = numbered_names("x1_hat", plant_.dof());
  append(names, numbered_names("x2_hat", plant_.dof()));
  return names;
}

double ObserverSmcController::mu_zone() const {
  return compute_mu_zone(cfg_.law, plant_.dof());
}

std::string ObserverSmcController::no_switching_form_reason() const {
  return "the super-twisting observer (3.11) switches on e1 = y - x1_hat, not on sigma, with an "
         "injection |e1|^(1/2) Sign(e1) that vanishes on e1 = 0 and a gain k (3.12) nonlinear in "
         "Sign(e1): its sliding on e1 = 0 is of second order (reached through infinitely many "
         "crossings), which the first-order Filippov/Utkin constructions do not continue";
}

ObserverSmcController::Eval ObserverSmcController::prepare(const Measurement& m,
                                                           const Eigen::VectorXd& z) const {
  const int n = plant_.dof();
  const auto& p = cfg_.law;
  Eval e;
  e.x1h = z.head(n);
  e.x2h = z.tail(n);
  e.e1 = head(m, n) - e.x1h;
  e.g = plant_.input_matrix(e.x1h, m.t);
  e.f = plant_.drift(e.x1h, e.x2h, m.t);
  e.sigma = compute_sigma<double>(e.x1h, e.x2h, p.c, p.x1_target);
  e.lambda = compute_observer_lambda(p, e.e1);
  e.kappa = compute_kappa(p, e.f, e.x2h, e.e1, e.lambda);
  e.k = compute_observer_smc_gain(p, e.kappa);
  e.u = -solve(e.g, VecN<double>(e.k * compute_sign(e.sigma)));
  return e;
}

void ObserverSmcController::evaluate(const Measurement& m, const Eigen::VectorXd& z,
                                     Eigen::VectorXd& u, Eigen::VectorXd& dz) const {
  const int n = plant_.dof();
  const Eval e = prepare(m, z);
  u = e.u;
  VecN<double> d1, d2;
  compute_observer_rate(cfg_.law, e.x2h, e.f, VecN<double>(e.g * e.u), e.e1, e.lambda, d1, d2);
  dz.resize(2 * n);
  dz << d1, d2;
}

std::vector<std::string> ObserverSmcController::signal_names() const {
  const int n = plant_.dof();
  auto names = numbered_names("sigma_hat", n);
  append(names, {"k", "lambda", "e1_norm"});
  append(names, numbered_names("x1_hat", n));
  append(names, numbered_names("x2_hat", n));
  return names;
}

Eigen::VectorXd ObserverSmcController::signals(const Measurement& m,
                                               const Eigen::VectorXd& z) const {
  const int n = plant_.dof();
  const Eval e = prepare(m, z);
  Eigen::VectorXd s(3 * n + 3);
  s << e.sigma, e.k, e.lambda, e.e1.norm(), e.x1h, e.x2h;
  return s;
}

}  // namespace asmc
