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
#include <stdexcept>
#include <string>
#include <vector>

#include "asmc/common/names.hpp"
#include "asmc/control/law.hpp"
#include "asmc/control/sliding_surface.hpp"
#include "asmc/control/switching.hpp"

namespace asmc {

/// How the switching gain of conventional SMC is chosen.
enum class SmcGainMode {
  Fixed,     // k given; f + C x2 cancelled
  Bound,     // k = L + rho; f + C x2 cancelled (reaching time (2.5))
  StateNorm  // k = ||f + C x2|| + L + rho; nothing cancelled: the pure form (2.4)/(2.6)
};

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

/// Reaching-time bound (2.5): t_reach <= ||sigma(0)|| / rho.
template <class Scalar>
Scalar compute_reaching_time_bound(const VecN<Scalar>& sigma0, const Scalar& rho) {
  return sigma0.norm() / rho;
}

/// The conventional SMC law (2.4)/(2.6), with its boundary-layer baseline (Sign(sigma)
/// replaced by Sat(sigma / phi), phi = `boundary_layer` > 0: inside the layer sigma obeys
/// sigma' = -(k/phi) sigma + xi, so |sigma_i| settles below phi L / k, no sliding) and the
/// implicit discretization of its switching term (switching.hpp). Static: no internal state.
/// The law is affine in the switching value s: u(s) = -g^{-1} [k s + (f + C x2 if cancelled)].
template <class Scalar>
struct ConventionalSmcLawTpl {
  VecN<Scalar> c;          // surface slopes C = diag(c) (2.2)
  VecN<Scalar> x1_target;  // x1*
  SmcGainMode gain_mode = SmcGainMode::Bound;
  Scalar k = Scalar(1);               // Fixed
  Scalar rho = Scalar(1);             // Bound, StateNorm
  Scalar bound_L = Scalar(0);         // ||xi|| <= L
  Scalar boundary_layer = Scalar(0);  // phi > 0: Sat(sigma/phi) instead of Sign
  Discretization discretization = Discretization::Explicit;
  bool cancel_known = true;  // Fixed, Bound: include -g^{-1}(f + C x2); false: the pure form

  /// The same law in scalar S (parameters converted, flags kept).
  template <class S>
  ConventionalSmcLawTpl<S> cast() const {
    return {c.template cast<S>(),
            x1_target.template cast<S>(),
            gain_mode,
            S(k),
            S(rho),
            S(bound_L),
            S(boundary_layer),
            discretization,
            cancel_known};
  }
  bool has_layer() const { return certainly(is_positive(boundary_layer)); }
  std::string name() const { return has_layer() ? "smc_boundary_layer" : "smc"; }
  /// Whether f + C x2 is cancelled (never in StateNorm mode).
  bool cancels_known() const { return gain_mode != SmcGainMode::StateNorm && cancel_known; }
  bool needs_drift() const {
    return gain_mode == SmcGainMode::StateNorm || cancels_known() ||
           discretization == Discretization::Implicit;
  }
  bool needs_input_matrix() const { return true; }
  PlantArguments<Scalar> plant_arguments(const LawPoint<Scalar>& p) const { return {p.x1, p.x2}; }

  /// Fills defaults and checks the parameters for n degrees of freedom (double).
  void prepare(int n) const {
    law_check::size(name(), "c", c, n);
    law_check::size(name(), "x1_target", x1_target, n);
    if (gain_mode == SmcGainMode::Fixed)
      law_check::positive(name(), "k", k);
    else
      law_check::positive(name(), "rho", rho);
  }
  VecZ<double> initial_state() const { return {}; }
  std::vector<std::string> state_names() const { return {}; }

  /// sigma of (2.2) at the plant state.
  VecN<Scalar> sigma(const LawPoint<Scalar>& p) const {
    return compute_sigma(p.x1, p.x2, c, x1_target);
  }
  Eigen::MatrixXd sigma_gradient() const { return compute_sigma_gradient(c); }

  /// The switching gain: fixed k, L + rho (2.6), or ||f + C x2|| + L + rho.
  Scalar gain(const LawPoint<Scalar>& p) const {
    switch (gain_mode) {
      case SmcGainMode::Fixed:
        return k;
      case SmcGainMode::Bound:
        return bound_L + rho;
      case SmcGainMode::StateNorm:
        return compute_state_norm_gain(p.f, c, p.x2, bound_L, rho);
    }
    return k;
  }

  /// Sign(sigma), or Sat(sigma / phi) with a boundary layer.
  VecN<Scalar> switching(const LawPoint<Scalar>& p) const {
    const VecN<Scalar> s = sigma(p);
    if (has_layer()) return compute_sat(VecN<Scalar>(s / boundary_layer));
    return compute_sign(s);
  }

  /// The switching value of sampled mode at period h: explicit Sign(sigma_k), or the
  /// implicit sat(sigma_tilde / (h k)) with sigma_tilde = sigma_k + h (f + C x2 if not
  /// cancelled) (switching.hpp). A boundary layer is continuous and stays explicit.
  VecN<Scalar> sampled_switching(const LawPoint<Scalar>& p, const Scalar& h) const {
    if (discretization == Discretization::Explicit || has_layer()) return switching(p);
    VecN<Scalar> sigma_tilde = sigma(p);
    if (!cancels_known()) sigma_tilde += h * (p.f + c.cwiseProduct(p.x2));
    return compute_implicit_switching(sigma_tilde, Scalar(h * gain(p)));
  }

  /// u(s) = -g^{-1} [k s + (f + C x2 if cancelled)] of (2.4)/(2.6).
  VecN<Scalar> control(const LawPoint<Scalar>& p, const VecN<Scalar>& s) const {
    VecN<Scalar> v = gain(p) * s;
    if (cancels_known()) v += p.f + c.cwiseProduct(p.x2);
    return -solve_input_matrix(p.g, v);
  }
  VecZ<Scalar> rate(const LawPoint<Scalar>&, const VecN<Scalar>&, const VecN<Scalar>&) const {
    return {};
  }

  /// Ideal form: Sign without boundary layer.
  bool has_switching_form() const { return !has_layer(); }
  std::string no_switching_form_reason() const {
    return "the boundary layer Sat(sigma/phi) is continuous: there is no sliding to construct";
  }

  std::vector<std::string> signal_names() const {
    return concat(numbered_names("sigma", static_cast<int>(c.size())), {"k"});
  }
  VecZ<Scalar> signals(const LawPoint<Scalar>& p) const {
    const Eigen::Index n = c.size();
    VecZ<Scalar> out(n + 1);
    out.head(n) = sigma(p);
    out(n) = gain(p);
    return out;
  }
};
using ConventionalSmcLaw = ConventionalSmcLawTpl<double>;

/// u of the law at the plant state (x1, x2) with f, g there and s = Sign(sigma) (or the
/// boundary layer's Sat): `law.control(p, law.switching(p))`, a shorthand for tests and
/// verifiers that hold no LawPoint.
template <class Scalar>
VecN<Scalar> compute_conventional_smc(const ConventionalSmcLawTpl<Scalar>& law,
                                      const VecN<Scalar>& x1, const VecN<Scalar>& x2,
                                      const VecN<Scalar>& f, const MatN<Scalar>& g) {
  const LawPoint<Scalar> p{x1, x2, {}, Scalar(0), f, g};
  return law.control(p, law.switching(p));
}

}  // namespace asmc
