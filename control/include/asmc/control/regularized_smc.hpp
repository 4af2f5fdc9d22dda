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
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "asmc/common/errors.hpp"
#include "asmc/common/names.hpp"
#include "asmc/control/law.hpp"
#include "asmc/control/sliding_surface.hpp"
#include "asmc/control/switching.hpp"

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
template <class Scalar>
using EpsilonPolicyTpl =
    std::function<Scalar(const VecN<Scalar>& x1, const MatN<Scalar>& g, Scalar t)>;
using EpsilonPolicy = EpsilonPolicyTpl<double>;

template <class Scalar = double>
EpsilonPolicyTpl<Scalar> constant_epsilon(Scalar eps) {
  return [eps](const VecN<Scalar>&, const MatN<Scalar>&, Scalar) { return eps; };
}

/// The regularized SMC law (2.23) with the gain of (2.26) (capped at k_max, used when
/// sqrt(n) m(eps) >= 1 leaves no guarantee), or a given gain k (`fixed_gain`: the verifier
/// certifies a law with a chosen k; (2.26) needs the spectrum of g g^T, double only). Static.
template <class Scalar>
struct RegularizedSmcLawTpl {
  VecN<Scalar> c, x1_target;
  Scalar xi_plus = Scalar(1), rho = Scalar(1);
  Scalar k_max = Scalar(1000000);  // gain used when sqrt(n) m(eps) >= 1 (no guarantee left)
  EpsilonPolicyTpl<Scalar> epsilon = constant_epsilon<Scalar>(Scalar(1) / Scalar(100));
  Discretization discretization = Discretization::Explicit;
  bool fixed_gain = false;  // k below instead of (2.26)
  Scalar k = Scalar(0);

  /// The same law in scalar S without an epsilon policy (a double policy does not convert:
  /// set `epsilon` of the result).
  template <class S>
  RegularizedSmcLawTpl<S> cast() const {
    return {c.template cast<S>(),
            x1_target.template cast<S>(),
            S(xi_plus),
            S(rho),
            S(k_max),
            nullptr,
            discretization,
            fixed_gain,
            S(k)};
  }
  std::string name() const { return "regularized_smc"; }
  int dof() const { return static_cast<int>(c.size()); }
  bool needs_drift() const { return true; }
  bool needs_input_matrix() const { return true; }
  PlantArguments<Scalar> plant_arguments(const LawPoint<Scalar>& p) const { return {p.x1, p.x2}; }

  void prepare(int n) const {
    law_check::size(name(), "c", c, n);
    law_check::size(name(), "x1_target", x1_target, n);
    law_check::positive(name(), "rho", rho);
    law_check::positive(name(), "k_max", k_max);
    if (xi_plus < 0.0) law_check::fail(name(), "xi_plus must be >= 0");
    if (!epsilon) law_check::fail(name(), "no epsilon policy");
    if (fixed_gain) law_check::positive(name(), "k", k);
  }
  VecZ<double> initial_state() const { return {}; }
  std::vector<std::string> state_names() const { return {}; }

  VecN<Scalar> sigma(const LawPoint<Scalar>& p) const {
    return compute_sigma(p.x1, p.x2, c, x1_target);
  }
  VecN<Scalar> switching(const LawPoint<Scalar>& p) const { return compute_sign(sigma(p)); }
  /// C x2 + f: the known part that (2.23) compensates.
  VecN<Scalar> known(const LawPoint<Scalar>& p) const { return p.f + c.cwiseProduct(p.x2); }
  /// eps of the policy at this point; NumericalFailure if it is negative or not finite.
  Scalar eps(const LawPoint<Scalar>& p) const {
    const Scalar e = epsilon(p.x1, p.g, p.t);
    if constexpr (std::is_same_v<Scalar, double>)
      if (!(e >= 0.0) || !std::isfinite(e))
        throw NumericalFailure("regularized_smc: epsilon policy returned " + std::to_string(e));
    return e;
  }
  /// m(eps^2) of (2.25) (double: from the spectrum of g g^T).
  Scalar m_eps(const LawPoint<Scalar>& p, const Scalar& e) const {
    if constexpr (std::is_same_v<Scalar, double>)
      return compute_m_eps(compute_gram_spectrum(p.g), e * e);
    else
      throw std::logic_error("regularized_smc: m(eps) needs the spectrum of g g^T (double)");
  }
  /// The switching gain: k, or min((2.26), k_max).
  Scalar gain(const LawPoint<Scalar>& p, const Scalar& e) const {
    if (fixed_gain) return k;
    if constexpr (std::is_same_v<Scalar, double>)
      return std::min(compute_regularized_gain(m_eps(p, e), known(p).norm(), xi_plus, rho, dof()),
                      k_max);
    else
      throw std::logic_error("regularized_smc: the gain (2.26) needs m(eps) (double)");
  }
  /// Implicit: s solves s in Sign(sigma_+) with sigma_+ = sigma + h Xi known - h k (I - Xi) s,
  /// the closed loop over one period (2.25) (compute_implicit_switching_coupled, double).
  VecN<Scalar> sampled_switching(const LawPoint<Scalar>& p, const Scalar& h) const {
    if (discretization != Discretization::Implicit) return switching(p);
    const Scalar e = eps(p);
    const Eigen::Index n = c.size();
    const VecN<Scalar> kn = known(p);
    const MatN<Scalar> Xi = compute_xi_matrix(compute_gram_spectrum(p.g), e * e);
    const MatN<Scalar> W = (h * gain(p, e)) * (MatN<Scalar>::Identity(n, n) - Xi);
    return compute_implicit_switching_coupled(VecN<Scalar>(sigma(p) + h * (Xi * kn)), W).s;
  }
  /// u of (2.23) for the switching value s.
  VecN<Scalar> control(const LawPoint<Scalar>& p, const VecN<Scalar>& s) const {
    const Scalar e = eps(p);
    return compute_regularized_smc(p.g, Scalar(e * e), gain(p, e), s, known(p));
  }
  VecZ<Scalar> rate(const LawPoint<Scalar>&, const VecN<Scalar>&, const VecN<Scalar>&) const {
    return {};
  }

  bool has_switching_form() const { return false; }
  std::vector<std::string> signal_names() const {
    return concat(numbered_names("sigma", dof()), {"k", "eps", "m_eps"});
  }
  VecZ<Scalar> signals(const LawPoint<Scalar>& p) const {
    const int n = dof();
    const Scalar e = eps(p);
    VecZ<Scalar> out(n + 3);
    out.head(n) = sigma(p);
    out(n) = gain(p, e);
    out(n + 1) = e;
    out(n + 2) = m_eps(p, e);
    return out;
  }
};
using RegularizedSmcLaw = RegularizedSmcLawTpl<double>;

}  // namespace asmc
