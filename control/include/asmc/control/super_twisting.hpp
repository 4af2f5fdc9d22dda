// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Super-twisting observer (3.2)/(3.11) with the adaptive lambda of (3.13), the adaptive SMC
/// (3.10)/(3.12) that uses its estimates, and the constants of (3.14)-(3.17).
///
/// Observer (only y = x1 is measured; e1 = y - x1_hat):
///   x1_hat' = x2_hat + lambda ||e1||^{1/2} Sign(e1)
///   x2_hat' = f(x_hat, t) + g(x1_hat, t) u + alpha Sign(e1)       (f of the estimate: (3.11))
/// Controller: u = -k g^{-1}(x1_hat) Sign(sigma(x_hat)), sigma = x2_hat + C (x1_hat - x1*),
///   kappa = || f(x_hat) + alpha Sign(e1) + C [x2_hat + lambda ||e1||^{1/2} Sign(e1)] ||
///   k = kappa + (rho + gamma sqrt(p0/2)) / p0       (derived; the seed's (3.12) divides kappa
///                                                    by p0 too, a larger, still valid gain)
///   lambda = (eta1 + sqrt(p1/2)) / (p1 max(sqrt||e1||, eps))                          (3.13)
/// Constants, re-derived from the proof of 3.2.2 (docs/errata/control.md):
///   eta1 = gamma sqrt(p1/2) + (p1 + sqrt(2 L_f) p2) e2+
///   eta0 = p2 e2+ (alpha sqrt(n) + sqrt(2) xi+ + sqrt(2 L_f) e2+) + gamma sqrt(p2/2) e2+
///   mu   = eta0 + sqrt(p2/2) e2+ + (4/27) eps^2 (eta1 + sqrt(p1/2))   (the zone of (3.15))
///   V    = p0/2 ||sigma(x_hat)||^2 + p1/2 ||e1||^2 + p2/2 ||e2||^2                     (3.14)
///   W    = [sqrt(V) - mu]_+^2,  W(t) = 0 for t >= t_f = 2 sqrt(W(0)) / gamma    (3.15)/(3.27)
/// while ||e2(t)|| <= e2+ (3.18) and ||F_e|| <= sqrt(2 L_f)(||e1|| + ||e2||) + sqrt(2) xi+,
/// F_e the e2-drift (model mismatch plus xi) and rho >= sqrt(p0/2).
#include <string>
#include <vector>

#include "asmc/common/names.hpp"
#include "asmc/control/law.hpp"
#include "asmc/control/sliding_surface.hpp"

namespace asmc {

template <class Scalar>
struct SuperTwistingParams {
  VecN<Scalar> c;          // C = diag(c) of (3.7)
  VecN<Scalar> x1_target;  // x1*
  Scalar p0, p1, p2;       // weights of (3.14), positive
  Scalar alpha;            // alpha of (3.11), constant
  Scalar gamma;            // gamma of (3.12)/(3.13), > 1
  Scalar rho;              // rho of (3.12), >= sqrt(p0/2)
  Scalar eps;              // epsilon of (3.13), > 0
  Scalar e2_plus;          // e2+ of (3.18)
  Scalar L_f;              // L_f of the proof
  Scalar xi_plus;          // xi+ of the proof
  bool seed_gain = false;  // k = (rho + kappa + gamma sqrt(p0/2)) / p0 as printed in (3.12)
};

// The generic formulas below name every intermediate: Eigen's AutoDiff makes the operands of
// a binary operation coherent by resizing an empty derivative, which it can do only for an
// evaluated operand. A parameter's derivative may already have been resized by an earlier
// operation with a state (make_coherent writes through const references), so an unevaluated
// constant sub-expression next to it would have a different size (Eigen asserts; UB with
// NDEBUG). One operation per statement keeps both operands evaluated.
template <class Scalar>
Scalar compute_eta1(const SuperTwistingParams<Scalar>& p) {
  using std::sqrt;
  const Scalar two(2);
  const Scalar half_p1 = p.p1 / two;
  const Scalar root_half_p1 = sqrt(half_p1);
  const Scalar gain_term = p.gamma * root_half_p1;
  const Scalar two_lf = two * p.L_f;
  const Scalar root_two_lf = sqrt(two_lf);
  const Scalar lf_p2 = root_two_lf * p.p2;
  const Scalar bracket = p.p1 + lf_p2;
  const Scalar error_term = bracket * p.e2_plus;
  return gain_term + error_term;
}

template <class Scalar>
Scalar compute_eta0(const SuperTwistingParams<Scalar>& p, int n) {
  using std::sqrt;
  const Scalar two(2);
  const Scalar root_n = sqrt(Scalar(n));
  const Scalar alpha_term = p.alpha * root_n;
  const Scalar root_two = sqrt(two);
  const Scalar xi_term = root_two * p.xi_plus;
  const Scalar two_lf = two * p.L_f;
  const Scalar root_two_lf = sqrt(two_lf);
  const Scalar lf_term = root_two_lf * p.e2_plus;
  const Scalar partial = alpha_term + xi_term;
  const Scalar bracket = partial + lf_term;
  const Scalar p2_e2 = p.p2 * p.e2_plus;
  const Scalar first = p2_e2 * bracket;
  const Scalar half_p2 = p.p2 / two;
  const Scalar root_half_p2 = sqrt(half_p2);
  const Scalar gamma_root = p.gamma * root_half_p2;
  const Scalar second = gamma_root * p.e2_plus;
  return first + second;
}

/// The mu-zone radius (for sqrt(V)) of (3.15)/(3.17), re-derived.
template <class Scalar>
Scalar compute_mu_zone(const SuperTwistingParams<Scalar>& p, int n) {
  using std::sqrt;
  const Scalar two(2);
  const Scalar half_p2 = p.p2 / two;
  const Scalar root_half_p2 = sqrt(half_p2);
  const Scalar e2_term = root_half_p2 * p.e2_plus;
  const Scalar half_p1 = p.p1 / two;
  const Scalar root_half_p1 = sqrt(half_p1);
  const Scalar eta1 = compute_eta1(p);
  const Scalar eta1_term = eta1 + root_half_p1;
  const Scalar four_27 = Scalar(4) / Scalar(27);
  const Scalar eps_1 = four_27 * p.eps;
  const Scalar eps_2 = eps_1 * p.eps;
  const Scalar eps_term = eps_2 * eta1_term;
  const Scalar eta0 = compute_eta0(p, n);
  const Scalar partial = eta0 + e2_term;
  return partial + eps_term;
}

/// max(r, eps) for any scalar: exact on each side; where the side is not certain (an
/// interval r around eps) r + [eps - r]_+, whose AutoDiff derivative r' (1 - [0, 1]) encloses
/// the generalized gradient of the kink (a one-sided choice would not be sound).
template <class Scalar>
Scalar compute_floor(const Scalar& r, const Scalar& eps) {
  const Scalar d = r - eps;
  const Tri below = is_negative(d);
  if (below == Tri::True) return eps;
  if (below == Tri::False) return r;
  const Scalar lift = pos(Scalar(eps - r));
  return Scalar(r + lift);
}

/// lambda of (3.13).
template <class Scalar>
Scalar compute_observer_lambda(const SuperTwistingParams<Scalar>& p, const VecN<Scalar>& e1) {
  using std::sqrt;
  const Scalar r = sqrt(e1.norm());
  const Scalar den = compute_floor(r, p.eps);
  const Scalar eta1 = compute_eta1(p);
  const Scalar half_p1 = p.p1 / Scalar(2);
  const Scalar root_half_p1 = sqrt(half_p1);
  const Scalar num = eta1 + root_half_p1;
  const Scalar p1_den = p.p1 * den;
  return num / p1_den;
}

/// lambda ||e1||^{1/2} Sign(e1): the output injection of the first observer equation.
template <class Scalar>
VecN<Scalar> compute_injection(const Scalar& lambda, const VecN<Scalar>& e1) {
  using std::sqrt;
  const Scalar scale = lambda * Scalar(sqrt(e1.norm()));
  return scale * compute_sign(e1);
}

/// kappa of (3.12).
template <class Scalar>
Scalar compute_kappa(const SuperTwistingParams<Scalar>& p, const VecN<Scalar>& f_hat,
                     const VecN<Scalar>& x2_hat, const VecN<Scalar>& e1, const Scalar& lambda) {
  const VecN<Scalar> w = f_hat + p.alpha * compute_sign(e1) +
                         p.c.cwiseProduct(VecN<Scalar>(x2_hat + compute_injection(lambda, e1)));
  return w.norm();
}

/// k of (3.12) (derived form, or the seed's with `seed_gain`).
template <class Scalar>
Scalar compute_observer_smc_gain(const SuperTwistingParams<Scalar>& p, const Scalar& kappa) {
  using std::sqrt;
  const Scalar half_p0 = p.p0 / Scalar(2);
  const Scalar root_half_p0 = sqrt(half_p0);
  const Scalar extra = p.gamma * root_half_p0;
  const Scalar rho_extra = p.rho + extra;
  if (p.seed_gain) {
    const Scalar all = rho_extra + kappa;
    return all / p.p0;
  }
  const Scalar scaled = rho_extra / p.p0;
  return kappa + scaled;
}

/// Observer right-hand side (3.11): (x1_hat', x2_hat') given f_hat = f(x_hat), g_hat u.
template <class Scalar>
void compute_observer_rate(const SuperTwistingParams<Scalar>& p, const VecN<Scalar>& x2_hat,
                           const VecN<Scalar>& f_hat, const VecN<Scalar>& g_hat_u,
                           const VecN<Scalar>& e1, const Scalar& lambda, VecN<Scalar>& dx1_hat,
                           VecN<Scalar>& dx2_hat) {
  dx1_hat = x2_hat + compute_injection(lambda, e1);
  dx2_hat = f_hat + g_hat_u + p.alpha * compute_sign(e1);
}

/// Storage function V of (3.14).
template <class Scalar>
Scalar compute_storage(const SuperTwistingParams<Scalar>& p, const VecN<Scalar>& sigma_hat,
                       const VecN<Scalar>& e1, const VecN<Scalar>& e2) {
  const Scalar s2 = sigma_hat.squaredNorm(), e1_2 = e1.squaredNorm(), e2_2 = e2.squaredNorm();
  const Scalar a = p.p0 * s2, b = p.p1 * e1_2, c = p.p2 * e2_2;
  const Scalar ab = a + b;
  const Scalar abc = ab + c;
  return abc / Scalar(2);
}

/// W = [sqrt(V) - mu]_+^2 of (3.15)/(3.22) ([.]_+ the positive part).
template <class Scalar>
Scalar compute_zone_distance(const Scalar& V, const Scalar& mu) {
  using std::sqrt;
  const Scalar root_V = sqrt(V);
  const Scalar excess = root_V - mu;
  const Scalar d = pos(excess);
  return d * d;
}

/// t_f = 2 sqrt(W(0)) / gamma of (3.27) (the seed's (3.15) prints sqrt(2 W(0)) / gamma).
template <class Scalar>
Scalar compute_zone_time(const Scalar& W0, const Scalar& gamma) {
  using std::sqrt;
  const Scalar root_W0 = sqrt(W0);
  const Scalar twice = Scalar(2) * root_W0;
  return twice / gamma;
}

/// The adaptive SMC with the super-twisting observer (3.10)-(3.13) as one law (law.hpp):
/// only y = x1 of the LawPoint is read; the internal state is z = (x1_hat, x2_hat) and f, g
/// are read at the estimate (x1_hat, x2_hat) (plant_arguments). u = -g^{-1} k Sign(sigma_hat),
/// z' the observer (3.11) with g_hat u. The simulator's controller (LawController) and the
/// verifier's storage margin (lyapunov/observer_storage.hpp) both evaluate this struct.
template <class Scalar>
struct ObserverSmcLawTpl {
  SuperTwistingParams<Scalar> params;
  VecN<Scalar> x1_hat0, x2_hat0;  // observer initial state (default 0)

  template <class S>
  ObserverSmcLawTpl<S> cast() const {
    const auto& p = params;
    SuperTwistingParams<S> q{p.c.template cast<S>(),
                             p.x1_target.template cast<S>(),
                             S(p.p0),
                             S(p.p1),
                             S(p.p2),
                             S(p.alpha),
                             S(p.gamma),
                             S(p.rho),
                             S(p.eps),
                             S(p.e2_plus),
                             S(p.L_f),
                             S(p.xi_plus),
                             p.seed_gain};
    return {q, x1_hat0.template cast<S>(), x2_hat0.template cast<S>()};
  }
  std::string name() const { return "adaptive_smc_observer"; }
  int dof() const { return static_cast<int>(params.c.size()); }
  bool needs_drift() const { return true; }
  bool needs_input_matrix() const { return true; }
  VecN<Scalar> x1_hat(const LawPoint<Scalar>& p) const { return p.z.head(dof()); }
  VecN<Scalar> x2_hat(const LawPoint<Scalar>& p) const { return p.z.tail(dof()); }
  /// f and g of (3.11)/(3.12) are read at the estimate.
  PlantArguments<Scalar> plant_arguments(const LawPoint<Scalar>& p) const {
    return {x1_hat(p), x2_hat(p)};
  }

  /// Checks the parameters for n degrees of freedom (double) and fills x_hat(0) = 0.
  void prepare(int n) {
    const auto& p = params;
    law_check::size(name(), "c", p.c, n);
    law_check::size(name(), "x1_target", p.x1_target, n);
    if (x1_hat0.size() == 0) x1_hat0 = VecN<Scalar>::Zero(n);
    if (x2_hat0.size() == 0) x2_hat0 = VecN<Scalar>::Zero(n);
    law_check::size(name(), "x1_hat0", x1_hat0, n);
    law_check::size(name(), "x2_hat0", x2_hat0, n);
    for (double v : {p.p0, p.p1, p.p2, p.alpha, p.eps, p.rho})
      law_check::positive(name(), "p0, p1, p2, alpha, eps, rho", v);
    if (!(p.gamma > 1.0)) law_check::fail(name(), "gamma must be > 1");
    if (p.e2_plus < 0.0 || p.L_f < 0.0 || p.xi_plus < 0.0)
      law_check::fail(name(), "e2_plus, L_f, xi_plus must be >= 0");
  }
  VecZ<double> initial_state() const {
    VecZ<double> z(2 * dof());
    z << x1_hat0, x2_hat0;
    return z;
  }
  std::vector<std::string> state_names() const {
    return concat(numbered_names("x1_hat", dof()), numbered_names("x2_hat", dof()));
  }
  /// mu of (3.17) (re-derived, compute_mu_zone).
  Scalar mu_zone() const { return compute_mu_zone(params, dof()); }

  /// e1 = y - x1_hat, y = x1 the measured output. Each quantity below is also given at an
  /// explicit e1 (`..._at`): the verifier, whose variables are x_hat and e, passes its e1
  /// rather than (x_hat + e1) - x_hat, which intervals would widen; same formulas.
  VecN<Scalar> e1(const LawPoint<Scalar>& p) const { return p.x1 - x1_hat(p); }
  /// lambda of (3.13).
  Scalar lambda(const LawPoint<Scalar>& p) const { return lambda_at(e1(p)); }
  Scalar lambda_at(const VecN<Scalar>& e1) const { return compute_observer_lambda(params, e1); }
  /// sigma_hat = sigma(x_hat) of (3.10).
  VecN<Scalar> sigma(const LawPoint<Scalar>& p) const {
    return compute_sigma(x1_hat(p), x2_hat(p), params.c, params.x1_target);
  }
  /// k of (3.12), kappa from f(x_hat).
  Scalar gain(const LawPoint<Scalar>& p) const { return gain_at(p, e1(p)); }
  Scalar gain_at(const LawPoint<Scalar>& p, const VecN<Scalar>& e1) const {
    return compute_observer_smc_gain(params,
                                     compute_kappa(params, p.f, x2_hat(p), e1, lambda_at(e1)));
  }
  VecN<Scalar> switching(const LawPoint<Scalar>& p) const { return compute_sign(sigma(p)); }
  /// u = -g(x1_hat)^{-1} k Sign(sigma_hat) of (3.12).
  VecN<Scalar> control(const LawPoint<Scalar>& p, const VecN<Scalar>& s) const {
    return control_at(p, s, e1(p));
  }
  VecN<Scalar> control_at(const LawPoint<Scalar>& p, const VecN<Scalar>& s,
                          const VecN<Scalar>& e1) const {
    return -solve_input_matrix(p.g, VecN<Scalar>(gain_at(p, e1) * s));
  }
  /// z' = (x1_hat', x2_hat') of the observer (3.11).
  VecZ<Scalar> rate(const LawPoint<Scalar>& p, const VecN<Scalar>&, const VecN<Scalar>& u) const {
    return rate_at(p, u, e1(p));
  }
  VecZ<Scalar> rate_at(const LawPoint<Scalar>& p, const VecN<Scalar>& u,
                       const VecN<Scalar>& e1) const {
    VecN<Scalar> d1, d2;
    compute_observer_rate(params, x2_hat(p), p.f, VecN<Scalar>(p.g * u), e1, lambda_at(e1), d1, d2);
    VecZ<Scalar> dz(2 * dof());
    dz << d1, d2;
    return dz;
  }

  bool has_switching_form() const { return false; }
  std::string no_switching_form_reason() const {
    return "the super-twisting observer (3.11) switches on e1 = y - x1_hat, not on sigma, with "
           "an injection |e1|^(1/2) Sign(e1) that vanishes on e1 = 0 and a gain k (3.12) "
           "nonlinear in Sign(e1): its sliding on e1 = 0 is of second order (reached through "
           "infinitely many crossings), which the first-order Filippov/Utkin constructions do "
           "not continue";
  }
  std::vector<std::string> signal_names() const {
    auto names = concat(numbered_names("sigma_hat", dof()), {"k", "lambda", "e1_norm"});
    return concat(concat(names, numbered_names("x1_hat", dof())), numbered_names("x2_hat", dof()));
  }
  VecZ<Scalar> signals(const LawPoint<Scalar>& p) const {
    const int n = dof();
    VecZ<Scalar> out(3 * n + 3);
    out << sigma(p), gain(p), lambda(p), e1(p).norm(), x1_hat(p), x2_hat(p);
    return out;
  }
};
using ObserverSmcLaw = ObserverSmcLawTpl<double>;

}  // namespace asmc
