// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Gain adaptation based on the equivalent control, (2.8), (2.13)-(2.18).
///
/// The law is u = -g^{-1} [ (f + C x2 if cancelled) + k(t) lambda_1(x) Sign(sigma) ],
/// lambda_1 = 1 + lambda sqrt(||x||^2 + varsigma) (2.8), with the adaptive state
///   tau v' + v = Sign(sigma)                    (low-pass estimate of [Sign(sigma)]_eq)
///   theta = ||v|| - varrho                      (2.18)
///   k' = Proj_[mu, k_plus] ( gamma0 k Sign(theta) )       (2.17, made well defined)
/// The filter time constant tau is its own parameter (the seed reuses mu for it). The
/// projection replaces the seed's case split (docs/errata/control.md, (2.17)): inside
/// (mu, k_plus) k' = gamma0 k sign(theta); at or beyond a bound the component that would
/// leave is set to zero. The applied gain is clamp(k, mu, k_plus), always in [mu, k_plus].
///
/// In sliding, [Sign(sigma)]_eq = h / (k lambda_1), so theta = 0 means k = ||h|| / (varrho
/// lambda_1): the gain settles near the smallest value that keeps sliding, if varrho < 1.
/// Per-component mode: k_i with theta_i = |v_i| - varrho (the seed's 5.1.1.1 has k1+, k2+).
#include <concepts>
#include <string>
#include <vector>

#include "asmc/common/names.hpp"
#include "asmc/control/law.hpp"
#include "asmc/control/sliding_surface.hpp"
#include "asmc/control/switching.hpp"

namespace asmc {

template <class Scalar>
struct EquivalentAdaptationParams {
  Scalar gamma0;                // adaptation rate gamma_0 > 0
  Scalar k_min;                 // mu of (2.17): lower bound of k, > 0
  Scalar k_max;                 // k^+ of (2.17)
  Scalar varrho;                // target of ||[Sign]_eq||, in (0, 1)
  Scalar tau;                   // filter time constant of v (the seed's reused mu)
  Scalar lambda = Scalar(0);    // lambda of (2.8), >= 0
  Scalar varsigma = Scalar(1);  // varsigma of (2.8), > 0
};

/// lambda_1(x) = 1 + lambda sqrt(||x||^2 + varsigma) of (2.8)/(2.11).
template <class Scalar>
Scalar compute_lambda1(const EquivalentAdaptationParams<Scalar>& p, const VecN<Scalar>& x1,
                       const VecN<Scalar>& x2) {
  using std::sqrt;
  return Scalar(1) + p.lambda * sqrt(x1.squaredNorm() + x2.squaredNorm() + p.varsigma);
}

/// theta = ||v|| - varrho (2.18).
template <class Scalar>
Scalar compute_theta(const VecN<Scalar>& v, const Scalar& varrho) {
  return v.norm() - varrho;
}

/// clamp(k, mu, k_plus): the applied gain.
template <class Scalar>
Scalar compute_clamped_gain(const Scalar& k, const Scalar& k_min, const Scalar& k_max) {
  if (certainly(is_positive(k - k_max))) return k_max;
  if (certainly(is_negative(k - k_min))) return k_min;
  return k;
}

namespace detail {
constexpr Tri tri_not(Tri t) {
  return t == Tri::Unknown ? t : tri(t == Tri::False);
}
constexpr Tri tri_and(Tri a, Tri b) {
  if (a == Tri::False || b == Tri::False) return Tri::False;
  return a == Tri::True && b == Tri::True ? Tri::True : Tri::Unknown;
}
/// a if c, b if not c; for a set-valued scalar and an undecided c, the scalar's hull.
template <class Scalar>
Scalar select(Tri c, const Scalar& a, const Scalar& b) {
  if (c == Tri::True) return a;
  if (c == Tri::False) return b;
  if constexpr (requires {
                  { if_then_else(c, a, b) } -> std::same_as<Scalar>;
                })
    return if_then_else(c, a, b);
  else
    return a;  // unreachable: point scalars always decide
}
}  // namespace detail

/// k' of (2.17) with the projection onto [mu, k_plus]. For intervals the result encloses
/// every k' of the box (hull of 0 and the free rate where the projection is undecided).
template <class Scalar>
Scalar compute_gain_rate(const EquivalentAdaptationParams<Scalar>& p, const Scalar& k,
                         const Scalar& theta) {
  using detail::tri_and;
  using detail::tri_not;
  const Scalar s = sign(theta);
  const Scalar rate = p.gamma0 * compute_clamped_gain(k, p.k_min, p.k_max) * s;
  const Tri blocked_up = tri_and(tri_not(is_negative(k - p.k_max)), is_positive(s));
  const Tri blocked_down = tri_and(tri_not(is_positive(k - p.k_min)), is_negative(s));
  return detail::select(blocked_up, Scalar(0), detail::select(blocked_down, Scalar(0), rate));
}

/// v' = (Sign(sigma) - v) / tau: the low-pass filter giving v ~ [Sign(sigma)]_eq.
template <class Scalar>
VecN<Scalar> compute_filter_rate(const VecN<Scalar>& switching, const VecN<Scalar>& v,
                                 const Scalar& tau) {
  return (switching - v) / tau;
}

}  // namespace asmc

namespace asmc {

/// The adaptive SMC of (2.8) with the equivalent-control adaptation (2.17)-(2.18):
///   u = -g^{-1} [ (f + C x2 if cancelled) + lambda_1(x) K s ],  K = diag(clamp(k_i, mu_i,
///   k_plus_i)), s = Sign(sigma), internal state z = (k (1 or n), v (n)),
///   k' = Proj(gamma0 k Sign(theta)) (2.17), theta = ||v|| - varrho or |v_i| - varrho (2.18),
///   v' = (s - v) / tau.
/// u and z' are affine in s: the ideal mode drives v by the equivalent value on a surface.
template <class Scalar>
struct EquivalentAdaptiveSmcLawTpl {
  VecN<Scalar> c, x1_target;
  Scalar gamma0 = Scalar(3);
  VecN<Scalar> k_min, k_max, k0;  // size 1 (norm mode) or n (per component)
  Scalar varrho = Scalar(95) / Scalar(100);
  Scalar tau = Scalar(4) / Scalar(100);  // filter time constant of v
  Scalar lambda = Scalar(0), varsigma = Scalar(1);
  bool per_component = true;
  bool cancel_known = true;
  Discretization discretization = Discretization::Explicit;

  template <class S>
  EquivalentAdaptiveSmcLawTpl<S> cast() const {
    return {c.template cast<S>(),
            x1_target.template cast<S>(),
            S(gamma0),
            k_min.template cast<S>(),
            k_max.template cast<S>(),
            k0.template cast<S>(),
            S(varrho),
            S(tau),
            S(lambda),
            S(varsigma),
            per_component,
            cancel_known,
            discretization};
  }
  std::string name() const { return "smc_equivalent_adaptive"; }
  int dof() const { return static_cast<int>(c.size()); }
  int gains() const { return per_component ? dof() : 1; }
  bool needs_drift() const { return cancel_known || discretization == Discretization::Implicit; }
  bool needs_input_matrix() const { return true; }
  PlantArguments<Scalar> plant_arguments(const LawPoint<Scalar>& p) const { return {p.x1, p.x2}; }

  void prepare(int n) const {
    const int m = per_component ? n : 1;
    law_check::size(name(), "c", c, n);
    law_check::size(name(), "x1_target", x1_target, n);
    law_check::size(name(), "k_min", k_min, m);
    law_check::size(name(), "k_max", k_max, m);
    law_check::size(name(), "k0", k0, m);
    law_check::positive(name(), "gamma0", gamma0);
    law_check::positive(name(), "tau", tau);
    law_check::positive(name(), "varsigma", varsigma);
    if (!(varrho > 0.0 && varrho < 1.0))
      law_check::fail(name(), "varrho must lie in (0, 1) (sliding needs |[sign]_eq| < 1)");
    if (lambda < 0.0) law_check::fail(name(), "lambda must be >= 0");
    for (int i = 0; i < m; ++i) {
      law_check::positive(name(), "k_min", k_min(i));
      if (!(k_min(i) <= k_max(i))) law_check::fail(name(), "k_min must be <= k_max");
      if (!(k0(i) >= k_min(i) && k0(i) <= k_max(i)))
        law_check::fail(name(), "k0 must lie in [k_min, k_max]");
    }
  }
  VecZ<double> initial_state() const {
    VecZ<double> z = VecZ<double>::Zero(gains() + dof());
    z.head(gains()) = k0;
    return z;
  }
  std::vector<std::string> state_names() const {
    return concat(per_component ? numbered_names("k", dof()) : std::vector<std::string>{"k"},
                  numbered_names("v", dof()));
  }

  /// The parameters of (2.17) for gain j.
  EquivalentAdaptationParams<Scalar> params(int j) const {
    return {gamma0, k_min(j), k_max(j), varrho, tau, lambda, varsigma};
  }
  /// lambda_1(x) of (2.8) at the tracking error.
  Scalar lambda1(const LawPoint<Scalar>& p) const {
    return compute_lambda1(params(0), VecN<Scalar>(p.x1 - x1_target), p.x2);
  }
  /// The applied gains clamp(k_i, mu_i, k_plus_i), one per component of u.
  VecN<Scalar> applied_gains(const VecZ<Scalar>& z) const {
    VecN<Scalar> k(dof());
    for (int i = 0; i < dof(); ++i) {
      const int j = per_component ? i : 0;
      k(i) = compute_clamped_gain(z(j), k_min(j), k_max(j));
    }
    return k;
  }
  /// theta of (2.18): ||v|| - varrho, or |v_i| - varrho per component.
  VecZ<Scalar> theta(const VecZ<Scalar>& z) const {
    using std::abs;
    const VecN<Scalar> v = z.segment(gains(), dof());
    if (!per_component) return VecZ<Scalar>::Constant(1, compute_theta(v, varrho));
    VecZ<Scalar> th(dof());
    for (int i = 0; i < dof(); ++i) th(i) = abs(v(i)) - varrho;
    return th;
  }

  VecN<Scalar> sigma(const LawPoint<Scalar>& p) const {
    return compute_sigma(p.x1, p.x2, c, x1_target);
  }
  Eigen::MatrixXd sigma_gradient() const { return compute_sigma_gradient(c); }
  VecN<Scalar> switching(const LawPoint<Scalar>& p) const { return compute_sign(sigma(p)); }
  /// Implicit: s = sat(sigma_tilde / (h lambda_1 k_i)), sigma_tilde = sigma + h (f + C x2
  /// if not cancelled) (switching.hpp); explicit: Sign(sigma).
  VecN<Scalar> sampled_switching(const LawPoint<Scalar>& p, const Scalar& h) const {
    VecN<Scalar> s = sigma(p);
    if (discretization != Discretization::Implicit) return compute_sign(s);
    const Scalar l1 = lambda1(p);
    if (!cancel_known) s += h * (p.f + c.cwiseProduct(p.x2));
    return compute_implicit_switching(s, VecN<Scalar>(h * l1 * applied_gains(p.z)));
  }

  /// The part of sigma' = C x2 + f + g u + xi that u does not cancel, besides xi: 0, or
  /// C x2 + f in the pure form (h = this + xi of (2.3), errata).
  VecN<Scalar> uncancelled(const LawPoint<Scalar>& p) const {
    if (cancel_known) return VecN<Scalar>::Zero(c.size());
    return p.f + c.cwiseProduct(p.x2);
  }
  VecN<Scalar> control(const LawPoint<Scalar>& p, const VecN<Scalar>& s) const {
    VecN<Scalar> v = lambda1(p) * applied_gains(p.z).cwiseProduct(s);
    if (cancel_known) v += p.f + c.cwiseProduct(p.x2);
    return -solve_input_matrix(p.g, v);
  }
  /// z' = (k' of (2.17), v' = (s - v) / tau).
  VecZ<Scalar> rate(const LawPoint<Scalar>& p, const VecN<Scalar>& s, const VecN<Scalar>&) const {
    const int n = dof(), m = gains();
    VecZ<Scalar> dz(m + n);
    const VecZ<Scalar> th = theta(p.z);
    for (int j = 0; j < m; ++j) dz(j) = compute_gain_rate(params(j), p.z(j), th(j));
    dz.tail(n) = compute_filter_rate(s, VecN<Scalar>(p.z.tail(n)), tau);
    return dz;
  }
  /// After a sampled step: the gains back into [mu, k_plus].
  void project(VecZ<Scalar>& z) const {
    for (int j = 0; j < gains(); ++j) z(j) = compute_clamped_gain(z(j), k_min(j), k_max(j));
  }

  bool has_switching_form() const { return true; }
  std::vector<std::string> signal_names() const {
    const int n = dof();
    auto names = concat(numbered_names("sigma", n), numbered_names("k", n));
    names = concat(names,
                   per_component ? numbered_names("theta", n) : std::vector<std::string>{"theta"});
    return concat(names, numbered_names("v", n));
  }
  VecZ<Scalar> signals(const LawPoint<Scalar>& p) const {
    const int n = dof(), g = gains();
    VecZ<Scalar> out(3 * n + g);
    out.head(n) = sigma(p);
    out.segment(n, n) = applied_gains(p.z);
    out.segment(2 * n, g) = theta(p.z);
    out.tail(n) = p.z.tail(n);
    return out;
  }
};
using EquivalentAdaptiveSmcLaw = EquivalentAdaptiveSmcLawTpl<double>;

}  // namespace asmc
