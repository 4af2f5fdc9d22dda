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

template <class Scalar>
Scalar compute_eta1(const SuperTwistingParams<Scalar>& p) {
  using std::sqrt;
  return p.gamma * sqrt(p.p1 / Scalar(2)) + (p.p1 + sqrt(Scalar(2) * p.L_f) * p.p2) * p.e2_plus;
}

template <class Scalar>
Scalar compute_eta0(const SuperTwistingParams<Scalar>& p, int n) {
  using std::sqrt;
  const Scalar two(2);
  return p.p2 * p.e2_plus *
             (p.alpha * sqrt(Scalar(n)) + sqrt(two) * p.xi_plus + sqrt(two * p.L_f) * p.e2_plus) +
         p.gamma * sqrt(p.p2 / two) * p.e2_plus;
}

/// The mu-zone radius (for sqrt(V)) of (3.15)/(3.17), re-derived.
template <class Scalar>
Scalar compute_mu_zone(const SuperTwistingParams<Scalar>& p, int n) {
  using std::sqrt;
  const Scalar two(2);
  return compute_eta0(p, n) + sqrt(p.p2 / two) * p.e2_plus +
         Scalar(4) / Scalar(27) * p.eps * p.eps * (compute_eta1(p) + sqrt(p.p1 / two));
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
  return Scalar((compute_eta1(p) + sqrt(Scalar(p.p1 / Scalar(2)))) / Scalar(p.p1 * den));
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
  const Scalar extra = p.gamma * sqrt(p.p0 / Scalar(2));
  if (p.seed_gain) return Scalar((p.rho + kappa + extra) / p.p0);
  return Scalar(kappa + Scalar(p.rho + extra) / p.p0);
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
  return (p.p0 * sigma_hat.squaredNorm() + p.p1 * e1.squaredNorm() + p.p2 * e2.squaredNorm()) /
         Scalar(2);
}

/// W = [sqrt(V) - mu]_+^2 of (3.15)/(3.22) ([.]_+ the positive part).
template <class Scalar>
Scalar compute_zone_distance(const Scalar& V, const Scalar& mu) {
  using std::sqrt;
  const Scalar d = pos(Scalar(sqrt(V) - mu));
  return d * d;
}

/// t_f = 2 sqrt(W(0)) / gamma of (3.27) (the seed's (3.15) prints sqrt(2 W(0)) / gamma).
template <class Scalar>
Scalar compute_zone_time(const Scalar& W0, const Scalar& gamma) {
  using std::sqrt;
  return Scalar(2) * sqrt(W0) / gamma;
}

}  // namespace asmc
