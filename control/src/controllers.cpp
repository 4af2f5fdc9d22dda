// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/control/controllers.hpp"

#include <cmath>
#include <stdexcept>

#include "asmc/common/errors.hpp"
#include "asmc/common/names.hpp"
#include "asmc/control/conventional_smc.hpp"
#include "asmc/control/equivalent_adaptation.hpp"
#include "asmc/control/pid.hpp"
#include "asmc/control/switching.hpp"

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
VecN<double> tail(const Measurement& m, int n) {
  return m.x.segment(n, n);
}
Eigen::VectorXd solve(const MatN<double>& g, const VecN<double>& v) {
  return g.partialPivLu().solve(v);
}
/// sigma (2.2) at the plant state x and its gradient: d sigma / d x1 = C, d sigma / d x2 = I.
void sigma_surfaces(const Eigen::VectorXd& c, const Eigen::VectorXd& x1_target,
                    const Eigen::VectorXd& x, Eigen::VectorXd& sigma, Eigen::MatrixXd& gradient) {
  const Eigen::Index n = c.size();
  sigma = compute_sigma<double>(x.head(n), x.segment(n, n), c, x1_target);
  gradient.resize(n, 2 * n);
  gradient << Eigen::MatrixXd(c.asDiagonal()), Eigen::MatrixXd::Identity(n, n);
}

}  // namespace

// ---- conventional SMC (2.4)/(2.6) and the boundary layer ----------------------------------

ConventionalSmcController::ConventionalSmcController(const Plant& plant, SmcConfig config)
    : plant_(plant), cfg_(std::move(config)) {
  const int n = plant_.dof();
  require_size(name(), "c", cfg_.c, n);
  require_size(name(), "x1_target", cfg_.x1_target, n);
  if (cfg_.gain_mode == SmcGainMode::Fixed)
    require_positive(name(), "k", cfg_.k);
  else
    require_positive(name(), "rho", cfg_.rho);
}

std::string ConventionalSmcController::name() const {
  return cfg_.boundary_layer > 0.0 ? "smc_boundary_layer" : "smc";
}

double ConventionalSmcController::gain(const Measurement& m) const {
  const int n = plant_.dof();
  switch (cfg_.gain_mode) {
    case SmcGainMode::Fixed:
      return cfg_.k;
    case SmcGainMode::Bound:
      return cfg_.bound_L + cfg_.rho;
    case SmcGainMode::StateNorm: {
      const VecN<double> x2 = tail(m, n);
      return compute_state_norm_gain<double>(plant_.drift(head(m, n), x2, m.t), cfg_.c, x2,
                                             cfg_.bound_L, cfg_.rho);
    }
  }
  return cfg_.k;
}

VecN<double> ConventionalSmcController::switching(const Measurement& m) const {
  const int n = plant_.dof();
  const VecN<double> sigma = compute_sigma<double>(head(m, n), tail(m, n), cfg_.c, cfg_.x1_target);
  if (cfg_.boundary_layer > 0.0) return compute_sat(VecN<double>(sigma / cfg_.boundary_layer));
  return compute_sign(sigma);
}

Eigen::VectorXd ConventionalSmcController::control(const Measurement& m,
                                                   const VecN<double>& s) const {
  const int n = plant_.dof();
  const VecN<double> x1 = head(m, n), x2 = tail(m, n);
  VecN<double> v = gain(m) * s;
  if (cancels_known()) v += plant_.drift(x1, x2, m.t) + cfg_.c.cwiseProduct(x2);
  return -solve(plant_.input_matrix(x1, m.t), v);
}

void ConventionalSmcController::evaluate(const Measurement& m, const Eigen::VectorXd&,
                                         Eigen::VectorXd& u, Eigen::VectorXd& dz) const {
  u = control(m, switching(m));
  dz.resize(0);
}

void ConventionalSmcController::sample(const Measurement& m, double h, Eigen::VectorXd&,
                                       Eigen::VectorXd& u) const {
  if (cfg_.discretization == Discretization::Explicit || cfg_.boundary_layer > 0.0) {
    u = control(m, switching(m));
    return;
  }
  const int n = plant_.dof();
  const VecN<double> x1 = head(m, n), x2 = tail(m, n);
  VecN<double> sigma_tilde = compute_sigma<double>(x1, x2, cfg_.c, cfg_.x1_target);
  if (!cancels_known())  // known drift not cancelled
    sigma_tilde += h * (plant_.drift(x1, x2, m.t) + cfg_.c.cwiseProduct(x2));
  u = control(m, compute_implicit_switching<double>(sigma_tilde, h * gain(m)));
}

void ConventionalSmcController::switching_surfaces(const Eigen::VectorXd& x, Eigen::VectorXd& sigma,
                                                   Eigen::MatrixXd& gradient) const {
  sigma_surfaces(cfg_.c, cfg_.x1_target, x, sigma, gradient);
}

void ConventionalSmcController::evaluate_switched(const Measurement& m, const Eigen::VectorXd&,
                                                  const Eigen::VectorXd& s, Eigen::VectorXd& u,
                                                  Eigen::VectorXd& dz) const {
  if (!has_switching_form()) throw std::logic_error(name() + ": " + no_switching_form_reason());
  u = control(m, s);
  dz.resize(0);
}

std::string ConventionalSmcController::no_switching_form_reason() const {
  return "the boundary layer Sat(sigma/phi) is continuous: there is no sliding to construct";
}

std::vector<std::string> ConventionalSmcController::signal_names() const {
  auto names = numbered_names("sigma", plant_.dof());
  names.push_back("k");
  return names;
}

Eigen::VectorXd ConventionalSmcController::signals(const Measurement& m,
                                                   const Eigen::VectorXd&) const {
  const int n = plant_.dof();
  Eigen::VectorXd s(n + 1);
  s.head(n) = compute_sigma<double>(head(m, n), tail(m, n), cfg_.c, cfg_.x1_target);
  s(n) = gain(m);
  return s;
}

// ---- equivalent-control adaptation (2.17)-(2.18) ------------------------------------------

EquivalentAdaptiveSmcController::EquivalentAdaptiveSmcController(const Plant& plant,
                                                                 EquivalentAdaptiveConfig config)
    : plant_(plant), cfg_(std::move(config)) {
  const int n = plant_.dof(), m = gains();
  require_size(name(), "c", cfg_.c, n);
  require_size(name(), "x1_target", cfg_.x1_target, n);
  require_size(name(), "k_min", cfg_.k_min, m);
  require_size(name(), "k_max", cfg_.k_max, m);
  require_size(name(), "k0", cfg_.k0, m);
  require_positive(name(), "gamma0", cfg_.gamma0);
  require_positive(name(), "tau", cfg_.tau);
  require_positive(name(), "varsigma", cfg_.varsigma);
  if (!(cfg_.varrho > 0.0 && cfg_.varrho < 1.0))
    throw InputError(name(), "varrho must lie in (0, 1) (sliding needs |[sign]_eq| < 1)");
  if (cfg_.lambda < 0.0) throw InputError(name(), "lambda must be >= 0");
  for (int i = 0; i < m; ++i) {
    require_positive(name(), "k_min", cfg_.k_min(i));
    if (!(cfg_.k_min(i) <= cfg_.k_max(i))) throw InputError(name(), "k_min must be <= k_max");
    if (!(cfg_.k0(i) >= cfg_.k_min(i) && cfg_.k0(i) <= cfg_.k_max(i)))
      throw InputError(name(), "k0 must lie in [k_min, k_max]");
  }
}

Eigen::VectorXd EquivalentAdaptiveSmcController::initial_state() const {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(gains() + plant_.dof());
  z.head(gains()) = cfg_.k0;
  return z;
}

std::vector<std::string> EquivalentAdaptiveSmcController::state_names() const {
  auto names =
      cfg_.per_component ? numbered_names("k", plant_.dof()) : std::vector<std::string>{"k"};
  append(names, numbered_names("v", plant_.dof()));
  return names;
}

Eigen::VectorXd EquivalentAdaptiveSmcController::applied_gains(const Eigen::VectorXd& z) const {
  const int n = plant_.dof();
  Eigen::VectorXd k(n);
  for (int i = 0; i < n; ++i) {
    const int j = cfg_.per_component ? i : 0;
    k(i) = compute_clamped_gain(z(j), cfg_.k_min(j), cfg_.k_max(j));
  }
  return k;
}

Eigen::VectorXd EquivalentAdaptiveSmcController::theta(const Eigen::VectorXd& z) const {
  const int n = plant_.dof();
  const VecN<double> v = z.segment(gains(), n);
  if (!cfg_.per_component) return Eigen::VectorXd::Constant(1, compute_theta(v, cfg_.varrho));
  Eigen::VectorXd th(n);
  for (int i = 0; i < n; ++i) th(i) = std::abs(v(i)) - cfg_.varrho;
  return th;
}

Eigen::VectorXd EquivalentAdaptiveSmcController::control(const Measurement& m,
                                                         const Eigen::VectorXd& z,
                                                         const VecN<double>& s) const {
  const int n = plant_.dof();
  const VecN<double> x1 = head(m, n), x2 = tail(m, n);
  EquivalentAdaptationParams<double> p{cfg_.gamma0,  0, 0, cfg_.varrho, cfg_.tau, cfg_.lambda,
                                       cfg_.varsigma};
  const double l1 = compute_lambda1(p, VecN<double>(x1 - cfg_.x1_target), x2);
  VecN<double> v = l1 * applied_gains(z).cwiseProduct(Eigen::VectorXd(s));
  if (cfg_.cancel_known) v += plant_.drift(x1, x2, m.t) + cfg_.c.cwiseProduct(x2);
  return -solve(plant_.input_matrix(x1, m.t), v);
}

Eigen::VectorXd EquivalentAdaptiveSmcController::rates(const Eigen::VectorXd& z,
                                                       const VecN<double>& s) const {
  const int n = plant_.dof(), m = gains();
  Eigen::VectorXd dz(m + n);
  const Eigen::VectorXd th = theta(z);
  for (int j = 0; j < m; ++j) {
    EquivalentAdaptationParams<double> p{cfg_.gamma0, cfg_.k_min(j), cfg_.k_max(j), cfg_.varrho,
                                         cfg_.tau,    cfg_.lambda,   cfg_.varsigma};
    dz(j) = compute_gain_rate(p, z(j), th(j));
  }
  dz.tail(n) = compute_filter_rate<double>(s, VecN<double>(z.tail(n)), cfg_.tau);
  return dz;
}

void EquivalentAdaptiveSmcController::evaluate(const Measurement& m, const Eigen::VectorXd& z,
                                               Eigen::VectorXd& u, Eigen::VectorXd& dz) const {
  const int n = plant_.dof();
  evaluate_switched(
      m, z, compute_sign(compute_sigma<double>(head(m, n), tail(m, n), cfg_.c, cfg_.x1_target)), u,
      dz);
}

void EquivalentAdaptiveSmcController::switching_surfaces(const Eigen::VectorXd& x,
                                                         Eigen::VectorXd& sigma,
                                                         Eigen::MatrixXd& gradient) const {
  sigma_surfaces(cfg_.c, cfg_.x1_target, x, sigma, gradient);
}

void EquivalentAdaptiveSmcController::evaluate_switched(const Measurement& m,
                                                        const Eigen::VectorXd& z,
                                                        const Eigen::VectorXd& s,
                                                        Eigen::VectorXd& u,
                                                        Eigen::VectorXd& dz) const {
  u = control(m, z, s);
  dz = rates(z, s);
}

void EquivalentAdaptiveSmcController::sample(const Measurement& m, double h, Eigen::VectorXd& z,
                                             Eigen::VectorXd& u) const {
  const int n = plant_.dof();
  const VecN<double> x1 = head(m, n), x2 = tail(m, n);
  VecN<double> sigma = compute_sigma<double>(x1, x2, cfg_.c, cfg_.x1_target);
  VecN<double> s;
  if (cfg_.discretization == Discretization::Implicit) {
    EquivalentAdaptationParams<double> p{cfg_.gamma0,  0, 0, cfg_.varrho, cfg_.tau, cfg_.lambda,
                                         cfg_.varsigma};
    const double l1 = compute_lambda1(p, VecN<double>(x1 - cfg_.x1_target), x2);
    if (!cfg_.cancel_known) sigma += h * (plant_.drift(x1, x2, m.t) + cfg_.c.cwiseProduct(x2));
    s = compute_implicit_switching<double>(sigma, VecN<double>(h * l1 * applied_gains(z)));
  } else {
    s = compute_sign(sigma);
  }
  u = control(m, z, s);
  z += h * rates(z, s);
  for (int j = 0; j < gains(); ++j) z(j) = compute_clamped_gain(z(j), cfg_.k_min(j), cfg_.k_max(j));
}

std::vector<std::string> EquivalentAdaptiveSmcController::signal_names() const {
  const int n = plant_.dof();
  auto names = numbered_names("sigma", n);
  append(names, numbered_names("k", n));
  append(names,
         cfg_.per_component ? numbered_names("theta", n) : std::vector<std::string>{"theta"});
  append(names, numbered_names("v", n));
  return names;
}

Eigen::VectorXd EquivalentAdaptiveSmcController::signals(const Measurement& m,
                                                         const Eigen::VectorXd& z) const {
  const int n = plant_.dof(), g = gains();
  Eigen::VectorXd s(3 * n + g);
  s.head(n) = compute_sigma<double>(head(m, n), tail(m, n), cfg_.c, cfg_.x1_target);
  s.segment(n, n) = applied_gains(z);
  s.segment(2 * n, g) = theta(z);
  s.tail(n) = z.tail(n);
  return s;
}

// ---- regularized SMC (2.23)-(2.26) ---------------------------------------------------------

RegularizedSmcController::RegularizedSmcController(const Plant& plant, RegularizedConfig config)
    : plant_(plant), cfg_(std::move(config)) {
  const int n = plant_.dof();
  require_size(name(), "c", cfg_.c, n);
  require_size(name(), "x1_target", cfg_.x1_target, n);
  require_positive(name(), "rho", cfg_.rho);
  require_positive(name(), "k_max", cfg_.k_max);
  if (cfg_.xi_plus < 0.0) throw InputError(name(), "xi_plus must be >= 0");
  if (!cfg_.epsilon) throw InputError(name(), "no epsilon policy");
}

RegularizedSmcController::Eval RegularizedSmcController::prepare(const Measurement& m) const {
  const int n = plant_.dof();
  const VecN<double> x1 = head(m, n), x2 = tail(m, n);
  Eval e;
  e.g = plant_.input_matrix(x1, m.t);
  e.sigma = compute_sigma<double>(x1, x2, cfg_.c, cfg_.x1_target);
  e.known = plant_.drift(x1, x2, m.t) + cfg_.c.cwiseProduct(x2);
  e.eps = cfg_.epsilon(x1, e.g, m.t);
  if (!(e.eps >= 0.0) || !std::isfinite(e.eps))
    throw NumericalFailure("regularized_smc: epsilon policy returned " + std::to_string(e.eps));
  e.m = compute_m_eps(compute_gram_spectrum(e.g), e.eps * e.eps);
  e.k = std::min(compute_regularized_gain(e.m, e.known.norm(), cfg_.xi_plus, cfg_.rho, n),
                 cfg_.k_max);
  return e;
}

void RegularizedSmcController::evaluate(const Measurement& m, const Eigen::VectorXd&,
                                        Eigen::VectorXd& u, Eigen::VectorXd& dz) const {
  const Eval e = prepare(m);
  u = compute_regularized_smc<double>(e.g, e.eps * e.eps, e.k, compute_sign(e.sigma), e.known);
  dz.resize(0);
}

void RegularizedSmcController::sample(const Measurement& m, double h, Eigen::VectorXd&,
                                      Eigen::VectorXd& u) const {
  const Eval e = prepare(m);
  VecN<double> s = compute_sign(e.sigma);
  if (cfg_.discretization == Discretization::Implicit) {
    // Closed loop over one period: sigma+ = sigma + h Xi known - h k (I - Xi) s, (2.25).
    const Eigen::Index n = e.sigma.size();
    const MatN<double> Xi = compute_xi_matrix(compute_gram_spectrum(e.g), e.eps * e.eps);
    const MatN<double> W = (h * e.k) * (MatN<double>::Identity(n, n) - Xi);
    s = compute_implicit_switching_coupled(VecN<double>(e.sigma + h * (Xi * e.known)), W).s;
  }
  u = compute_regularized_smc<double>(e.g, e.eps * e.eps, e.k, s, e.known);
}

std::vector<std::string> RegularizedSmcController::signal_names() const {
  auto names = numbered_names("sigma", plant_.dof());
  append(names, {"k", "eps", "m_eps"});
  return names;
}

Eigen::VectorXd RegularizedSmcController::signals(const Measurement& m,
                                                  const Eigen::VectorXd&) const {
  const int n = plant_.dof();
  const Eval e = prepare(m);
  Eigen::VectorXd s(n + 3);
  s.head(n) = e.sigma;
  s(n) = e.k;
  s(n + 1) = e.eps;
  s(n + 2) = e.m;
  return s;
}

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

// ---- PID and the single-neuron adaptive PID -----------------------------------------------

PidController::PidController(const Plant& plant, PidConfig config)
    : plant_(plant), cfg_(std::move(config)) {
  const int n = plant_.dof();
  require_size(name(), "kp", cfg_.kp, n);
  require_size(name(), "ki", cfg_.ki, n);
  require_size(name(), "kd", cfg_.kd, n);
  require_size(name(), "x1_target", cfg_.x1_target, n);
}

Eigen::VectorXd PidController::initial_state() const {
  return Eigen::VectorXd::Zero(plant_.dof());
}
std::vector<std::string> PidController::state_names() const {
  return numbered_names("int_e", plant_.dof());
}

void PidController::evaluate(const Measurement& m, const Eigen::VectorXd& z, Eigen::VectorXd& u,
                             Eigen::VectorXd& dz) const {
  const int n = plant_.dof();
  const VecN<double> x1 = head(m, n), e = cfg_.x1_target - x1;
  u = compute_pid<double>(cfg_.kp, cfg_.ki, cfg_.kd, e, VecN<double>(z), tail(m, n));
  if (cfg_.gravity_compensation) u -= plant_.drift(x1, VecN<double>::Zero(n), m.t);
  if (cfg_.invert_g) u = solve(plant_.input_matrix(x1, m.t), u);
  dz = e;
}

std::vector<std::string> PidController::signal_names() const {
  return numbered_names("e", plant_.dof());
}
Eigen::VectorXd PidController::signals(const Measurement& m, const Eigen::VectorXd&) const {
  return cfg_.x1_target - m.x.head(plant_.dof());
}

AdaptivePidController::AdaptivePidController(const Plant& plant, AdaptivePidConfig config)
    : plant_(plant), cfg_(std::move(config)) {
  require_size(name(), "x1_target", cfg_.x1_target, plant_.dof());
  require_positive(name(), "K", cfg_.K);
  if ((cfg_.eta.array() < 0.0).any()) throw InputError(name(), "eta must be >= 0");
  if (!(cfg_.w0.cwiseAbs().sum() > 0.0)) throw InputError(name(), "w0 must not be all zero");
}

Eigen::VectorXd AdaptivePidController::initial_state() const {
  const int n = plant_.dof();
  Eigen::VectorXd z = Eigen::VectorXd::Zero(4 * n);
  for (int i = 0; i < n; ++i) z.segment(n + 3 * i, 3) = cfg_.w0;
  return z;
}

std::vector<std::string> AdaptivePidController::state_names() const {
  const int n = plant_.dof();
  auto names = numbered_names("int_e", n);
  for (int i = 1; i <= n; ++i)
    append(names, {"wi" + std::to_string(i), "wp" + std::to_string(i), "wd" + std::to_string(i)});
  return names;
}

void AdaptivePidController::evaluate(const Measurement& m, const Eigen::VectorXd& z,
                                     Eigen::VectorXd& u, Eigen::VectorXd& dz) const {
  const int n = plant_.dof();
  const VecN<double> x1 = head(m, n), x2 = tail(m, n), e = cfg_.x1_target - x1;
  u.resize(n);
  dz.resize(4 * n);
  dz.head(n) = e;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d q(z(i), e(i), -x2(i)), w = z.segment(n + 3 * i, 3);
    Eigen::Vector3d dw;
    u(i) = compute_neuron_pid<double>(cfg_.K, cfg_.eta, w, q, e(i), dw);
    dz.segment(n + 3 * i, 3) = dw;
  }
  if (cfg_.gravity_compensation) u -= plant_.drift(x1, VecN<double>::Zero(n), m.t);
  if (cfg_.invert_g) u = solve(plant_.input_matrix(x1, m.t), u);
}

std::vector<std::string> AdaptivePidController::signal_names() const {
  return numbered_names("e", plant_.dof());
}
Eigen::VectorXd AdaptivePidController::signals(const Measurement& m, const Eigen::VectorXd&) const {
  return cfg_.x1_target - m.x.head(plant_.dof());
}

// ---- SMC on a low-pass pre-filtered, dirty-differentiated output (5.1.2) ------------------

LowpassDifferentiatorSmcController::LowpassDifferentiatorSmcController(
    const Plant& plant, LowpassDifferentiatorConfig config)
    : plant_(plant), cfg_(std::move(config)) {
  const int n = plant_.dof();
  require_size(name(), "c", cfg_.smc.c, n);
  require_size(name(), "x1_target", cfg_.smc.x1_target, n);
  require_positive(name(), "tau_prefilter", cfg_.tau_prefilter);
  require_positive(name(), "tau_derivative", cfg_.tau_derivative);
  if (cfg_.y0.size() == 0) cfg_.y0 = Eigen::VectorXd::Zero(n);
  require_size(name(), "y0", cfg_.y0, n);
  if (cfg_.smc.gain_mode == SmcGainMode::StateNorm)
    throw InputError(name(), "gain mode must be fixed or bound");
}

Eigen::VectorXd LowpassDifferentiatorSmcController::initial_state() const {
  Eigen::VectorXd z(2 * plant_.dof());
  z << cfg_.y0, cfg_.y0;
  return z;
}

std::vector<std::string> LowpassDifferentiatorSmcController::state_names() const {
  auto names = numbered_names("y_p", plant_.dof());
  append(names, numbered_names("y_d", plant_.dof()));
  return names;
}

void LowpassDifferentiatorSmcController::evaluate(const Measurement& m, const Eigen::VectorXd& z,
                                                  Eigen::VectorXd& u, Eigen::VectorXd& dz) const {
  const int n = plant_.dof();
  const VecN<double> y = head(m, n), yp = z.head(n), yd = z.tail(n);
  const VecN<double> x2h = (yp - yd) / cfg_.tau_derivative;
  const auto& s = cfg_.smc;
  const double k = s.gain_mode == SmcGainMode::Fixed ? s.k : s.bound_L + s.rho;
  const VecN<double> sigma = compute_sigma<double>(yp, x2h, s.c, s.x1_target);
  const VecN<double> v =
      plant_.drift(yp, x2h, m.t) + s.c.cwiseProduct(x2h) + k * compute_sign(sigma);
  u = -solve(plant_.input_matrix(yp, m.t), v);
  dz.resize(2 * n);
  dz << (y - yp) / cfg_.tau_prefilter, x2h;
}

std::vector<std::string> LowpassDifferentiatorSmcController::signal_names() const {
  auto names = numbered_names("sigma_hat", plant_.dof());
  append(names, numbered_names("x2_hat", plant_.dof()));
  return names;
}

Eigen::VectorXd LowpassDifferentiatorSmcController::signals(const Measurement&,
                                                            const Eigen::VectorXd& z) const {
  const int n = plant_.dof();
  const VecN<double> yp = z.head(n), yd = z.tail(n);
  const VecN<double> x2h = (yp - yd) / cfg_.tau_derivative;
  Eigen::VectorXd s(2 * n);
  s << compute_sigma<double>(yp, x2h, cfg_.smc.c, cfg_.smc.x1_target), x2h;
  return s;
}

}  // namespace asmc
