// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Discretizations of the switching term k Sign(sigma) for sampled (digital) control.
///
/// Near the surface the sampled sigma-dynamics are, to first order in the period h,
///   sigma_{j+1} = sigma_j + h d_j - h k s_j,   s_j in Sign(.)          (from (2.3)/(2.4))
/// with d_j the known drift that the law does not cancel (0 when it cancels f + C x2).
///
/// - explicit (Euler): s_j = Sign(sigma_j). Once |sigma| <= h k it overshoots every step:
///   numerical chattering of amplitude ~ h k and u switching +-k at the sampling rate.
/// - implicit (Acary-Brogliato): s_j solves the inclusion s_j in Sign(sigma_{j+1}) with
///   sigma_{j+1} = sigma_tilde - h k s_j, sigma_tilde = sigma_j + h d_j. Its unique solution
///   componentwise is s_j = sat(sigma_tilde / (h k)): sigma_{j+1} = 0 exactly as soon as
///   |sigma_tilde_i| <= h k, and the control stops switching. (Acary & Brogliato, Systems &
///   Control Letters 59 (2010) 284-293.)
#include "asmc/control/sliding_surface.hpp"

namespace asmc {

/// Explicit switching value s_j = Sign(sigma_j).
template <class Scalar>
VecN<Scalar> compute_explicit_switching(const VecN<Scalar>& sigma) {
  return compute_sign(sigma);
}

/// Implicit switching value s_j = sat(sigma_tilde / (h k)) componentwise; `hk` = h k > 0
/// (a vector for per-component gains k_i).
template <class Scalar>
VecN<Scalar> compute_implicit_switching(const VecN<Scalar>& sigma_tilde, const VecN<Scalar>& hk) {
  VecN<Scalar> s(sigma_tilde.size());
  for (Eigen::Index i = 0; i < s.size(); ++i) s(i) = sat(sigma_tilde(i) / hk(i));
  return s;
}
template <class Scalar>
VecN<Scalar> compute_implicit_switching(const VecN<Scalar>& sigma_tilde, const Scalar& hk) {
  return compute_implicit_switching(sigma_tilde,
                                    VecN<Scalar>(VecN<Scalar>::Constant(sigma_tilde.size(), hk)));
}

/// The implicit switching value when the switching input reaches sigma through a symmetric
/// positive (semi)definite matrix W (sigma_{j+1} = sigma_tilde - W s_j, e.g. W = h k P with
/// P = g g^T (g g^T + eps^2 I)^{-1} = I - Xi of the regularized law (2.23)-(2.25)): s_j in
/// [-1, 1]^n with sigma_{j+1} in N_{[-1,1]^n}(s_j), i.e. s_j in Sign(sigma_{j+1}). It is the
/// minimizer of s^T W s / 2 - sigma_tilde^T s over the box (unique when W is definite),
/// found by a primal-dual active-set iteration with projected Gauss-Seidel as the fallback.
/// Diagonal W reduces to the componentwise sat() above. Throws NumericalFailure if W has a
/// non-positive diagonal entry or neither method meets the optimality conditions.
struct ImplicitSwitchingResult {
  VecN<double> s;
  int iterations = 0;
  bool fallback = false;  // projected Gauss-Seidel was needed
};
ImplicitSwitchingResult compute_implicit_switching_coupled(const VecN<double>& sigma_tilde,
                                                           const MatN<double>& W);

/// One step of the first-order sampled sigma-dynamics above (the discrete model on which the
/// two discretizations are compared): sigma_{j+1} given s_j and the drift (known + unknown).
template <class Scalar>
VecN<Scalar> step_sampled_sigma(const VecN<Scalar>& sigma, const VecN<Scalar>& drift,
                                const VecN<Scalar>& s, const Scalar& h, const Scalar& k) {
  return sigma + h * drift - (h * k) * s;
}

}  // namespace asmc
