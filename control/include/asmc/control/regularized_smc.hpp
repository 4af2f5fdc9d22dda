// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Regularized SMC for a near-singular input matrix g, (2.21)-(2.26):
///   u = -g^T (g g^T + eps^2 I)^{-1} [ k Sign(sigma) + C delta_2 + f ]              (2.23)
/// g g^T (g g^T + e I)^{-1} = I - Xi(e), Xi(e) = T diag(e / (lambda_i + e)) T^T      (2.25)
/// with T^T g g^T T = Lambda; ||Xi(e)|| = m(e) = e / (lambda_min + e). The law uses e = eps^2.
/// The closed loop is sigma' = -(I - Xi)(k s + C d2 + f) + C d2 + f + xi, so
///   V' <= -||sigma|| ( k [1 - sqrt(n) m] - m ||C d2 + f|| - xi^+ )                    (2.26)
/// (||Sign(sigma)|| <= sqrt(n); the seed writes 6, docs/errata/control.md) and the gain
///   k = ( m ||C d2 + f|| + xi^+ + rho ) / (1 - sqrt(n) m),   valid while sqrt(n) m < 1,
/// gives V' <= -rho ||sigma||: sigma = 0 after ||sigma(0)|| / rho.
#include <Eigen/Eigenvalues>
#include <functional>
#include <limits>

#include "asmc/control/sliding_surface.hpp"

namespace asmc {

/// u of (2.23) for any scalar: s = Sign(sigma) (or a discretized switching value),
/// `known` = C delta_2 + f, `e` = eps^2.
template <class Scalar>
VecN<Scalar> compute_regularized_smc(const MatN<Scalar>& g, const Scalar& e, const Scalar& k,
                                     const VecN<Scalar>& s, const VecN<Scalar>& known) {
  const Eigen::Index n = g.rows();
  const MatN<Scalar> A = g * g.transpose() + e * MatN<Scalar>::Identity(n, n);
  return -(g.transpose() * A.llt().solve(VecN<Scalar>(k * s + known)));
}

/// The eigen-decomposition of g g^T (double): lambda ascending, T orthogonal.
struct GramSpectrum {
  Eigen::VectorXd lambda;
  Eigen::MatrixXd T;
};
inline GramSpectrum compute_gram_spectrum(const MatN<double>& g) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(g * g.transpose()));
  return {es.eigenvalues(), es.eigenvectors()};
}

/// Xi(e) of (2.25) from the actual eigenvalues.
inline Eigen::MatrixXd compute_xi_matrix(const GramSpectrum& sp, double e) {
  Eigen::VectorXd d(sp.lambda.size());
  for (Eigen::Index i = 0; i < d.size(); ++i) d(i) = e / (std::max(sp.lambda(i), 0.0) + e);
  return sp.T * d.asDiagonal() * sp.T.transpose();
}

/// m(e) = e / (lambda_min + e) of (2.25): the exact spectral norm of Xi(e).
template <class Scalar>
Scalar compute_m_eps(const Scalar& lambda_min, const Scalar& e) {
  return e / (lambda_min + e);
}
inline double compute_m_eps(const GramSpectrum& sp, double e) {
  return compute_m_eps(std::max(sp.lambda(0), 0.0), e);
}

/// The gain of (2.26) for n degrees of freedom; +infinity when sqrt(n) m >= 1 (no guarantee).
template <class Scalar>
Scalar compute_regularized_gain(const Scalar& m, const Scalar& known_norm, const Scalar& xi_plus,
                                const Scalar& rho, int n) {
  using std::sqrt;
  const Scalar margin = Scalar(1) - sqrt(Scalar(n)) * m;
  if (!certainly(is_positive(margin))) return Scalar(std::numeric_limits<double>::infinity());
  return (m * known_norm + xi_plus + rho) / margin;
}

/// eps(x1, g, t): the regularization policy. Constant now; singularity/ provides policies
/// driven by the smallest singular value of the hexapod line matrix.
using EpsilonPolicy =
    std::function<double(const VecN<double>& x1, const MatN<double>& g, double t)>;

inline EpsilonPolicy constant_epsilon(double eps) {
  return [eps](const VecN<double>&, const MatN<double>&, double) { return eps; };
}

}  // namespace asmc
