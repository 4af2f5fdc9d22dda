// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Conventional SMC (2.4)/(2.6): u = -k g^{-1} Sign(sigma), with either a fixed k or
/// k = ||h|| + rho, h = f_hat + C x2 + L-bound (the sigma-dynamics drift, see (2.3)).
///
/// Note on (2.3): with sigma = x2 + C (x1 - x1*), sigma' = f + g u + xi + C x2, so the h of
/// the proof is f + xi + C x2 (the seed writes h = f + xi, dropping C x2; docs/seed-errata.md).
/// The "known-f" form used here cancels f and C x2 exactly and dominates only xi:
///   u = -g^{-1} [ f + C x2 + k Sign(sigma) ],  k = L + rho   (reaching time (2.5)).
/// With `cancel_known = false` it is the pure form (2.4) with k >= ||f + C x2 + xi|| + rho.
#include "asmc/control/sliding_surface.hpp"

namespace asmc {

template <class Scalar>
struct ConventionalSmcParams {
  VecN<Scalar> c;                // surface slopes C = diag(c) (2.2)
  VecN<Scalar> x1_target;        // x1*
  Scalar k;                      // switching gain (fixed), or rho when adaptive_norm
  bool gain_from_bound = false;  // k = L + rho (known f cancelled) when true
  Scalar bound_L = Scalar(0);    // ||xi|| <= L
  bool cancel_known = true;      // include -g^{-1}(f + C x2)
};

/// The switching gain actually applied: fixed k, or L + rho (2.6).
template <class Scalar>
Scalar compute_smc_gain(const ConventionalSmcParams<Scalar>& p) {
  return p.gain_from_bound ? p.bound_L + p.k : p.k;
}

/// u of (2.4)/(2.6) given f = drift, g = input matrix at the current state.
template <class Scalar>
VecN<Scalar> compute_conventional_smc(const ConventionalSmcParams<Scalar>& p,
                                      const VecN<Scalar>& x1, const VecN<Scalar>& x2,
                                      const VecN<Scalar>& f, const MatN<Scalar>& g) {
  const VecN<Scalar> sigma = compute_sigma(x1, x2, p.c, p.x1_target);
  VecN<Scalar> v = compute_smc_gain(p) * compute_sign(sigma);
  if (p.cancel_known) v += f + p.c.cwiseProduct(x2);
  return -(g.partialPivLu().solve(v));
}

/// Sat(z) componentwise: the boundary-layer replacement of Sign.
template <class Scalar>
VecN<Scalar> compute_sat(const VecN<Scalar>& z) {
  VecN<Scalar> out(z.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) out(i) = sat(z(i));
  return out;
}

/// The state-dependent gain of (2.6) without cancellation of the known part:
/// k(x) = ||f + C x2|| + L + rho >= ||h(x)|| + rho, h = f + C x2 + xi (see the note on (2.3)).
template <class Scalar>
Scalar compute_state_norm_gain(const VecN<Scalar>& f, const VecN<Scalar>& c, const VecN<Scalar>& x2,
                               const Scalar& bound_L, const Scalar& rho) {
  return (f + c.cwiseProduct(x2)).norm() + bound_L + rho;
}

/// Boundary-layer (saturation) baseline of (2.4)/(2.6): Sign(sigma) replaced by
/// Sat(sigma / phi), phi > 0 the layer width. Outside the layer it is (2.4); inside, sigma
/// obeys sigma' = -(k/phi) sigma + xi, so |sigma_i| settles below phi L / k (no sliding).
template <class Scalar>
VecN<Scalar> compute_boundary_layer_smc(const ConventionalSmcParams<Scalar>& p, const Scalar& phi,
                                        const VecN<Scalar>& x1, const VecN<Scalar>& x2,
                                        const VecN<Scalar>& f, const MatN<Scalar>& g) {
  const VecN<Scalar> sigma = compute_sigma(x1, x2, p.c, p.x1_target);
  VecN<Scalar> v = compute_smc_gain(p) * compute_sat(VecN<Scalar>(sigma / phi));
  if (p.cancel_known) v += f + p.c.cwiseProduct(x2);
  return -(g.partialPivLu().solve(v));
}

/// Reaching-time bound (2.5): t_reach <= ||sigma(0)|| / rho.
template <class Scalar>
Scalar compute_reaching_time_bound(const VecN<Scalar>& sigma0, const Scalar& rho) {
  return sigma0.norm() / rho;
}

}  // namespace asmc
