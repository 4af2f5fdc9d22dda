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

#include "asmc/control/sliding_surface.hpp"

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
