// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The adaptive law's condition of section 2.3.2 (the "(2.13)"; in the seed it is the
/// unnumbered step after (2.20)): with the equivalent-control adaptation (2.17)-(2.18),
///   V(theta) = theta^2 / 2,   V' <= -kappa |theta|   when   gamma0 > k_plus h_der_plus / (varrho
///   mu^2),
/// where h is the part of sigma' the switching term must dominate and h_der_plus bounds
/// d||h||/dt along the sliding motion. As a margin property over a box of states,
/// disturbances, disturbance rates and parameters:
///
///   h       = xi                       (known f cancelled, the law of
///   control/equivalent_adaptation.hpp)
///           = C x2 + f(x1, x2) + xi    (pure form, errata (2.3): h = f + C x2 + xi)
///   dh/dt   along the sliding motion sigma = 0: x1' = x2, x2' = -C x2 (from sigma' = 0), so
///           dh/dt = D(C x2 + f) . (x2, -C x2) + xi'  (a directional derivative by AutoDiff)
///
/// Per-component adaptation (theta_i = |v_i| - varrho, gains k_i in [mu, k_i_plus]):
///   m_i = k_i_plus |dh_i/dt| / (varrho mu^2) - gamma0 < 0   for every i   (certify and refute).
/// Norm adaptation (theta = ||v|| - varrho, one gain):
///   certify with ||dh/dt|| >= |d||h||/dt|, refute with the exact |h . dh/dt| / ||h|| (where h !=
///   0).
/// The claim holds on the box exactly when sup_box k_plus h_der / (varrho mu^2) < gamma0, so
/// a point where a margin is >= 0 is a counterexample to the seed's condition for those
/// parameters, and `required_gamma0` is the smallest gamma0 it asks for.
///
/// Variables, in this order: x1 (n), x2 (n), xi (n), xi' (n), then gamma0, mu (the gain
/// floor k_min of (2.17)), varrho (2.18). The derivative is taken inside the functor, so it
/// is evaluated in double and Interval only (natural form).
#include <type_traits>

#include "asmc/control/equivalent_adaptation.hpp"
#include "asmc/control/sliding_surface.hpp"
#include "asmc/lyapunov/property.hpp"
#include "asmc/scalar/autodiff.hpp"

namespace asmc::lyapunov {

template <class PlantFactory>
struct AdaptiveConditionMargins {
  static constexpr bool natural_only = true;
  int n = 0;
  Eigen::VectorXd c;      // surface slopes (2.2)
  Eigen::VectorXd k_max;  // k_plus per component (per_component) or one entry
  bool cancel_known = true;
  bool per_component = true;
  PlantFactory plant;

  static constexpr int gamma0_param = 0, mu_param = 1, varrho_param = 2;

  /// The simulator's law (equivalent_adaptation.hpp) in scalar S, as far as h needs it.
  template <class S>
  EquivalentAdaptiveSmcLawTpl<S> law() const {
    EquivalentAdaptiveSmcLawTpl<S> l;
    l.c = c.cast<S>();
    l.x1_target = VecN<S>::Zero(n);
    l.cancel_known = cancel_known;
    return l;
  }
  /// The part of sigma' the law leaves to the switching term besides xi, at (x1, x2).
  template <class S>
  VecN<S> uncancelled(const VecN<S>& x1, const VecN<S>& x2,
                      const Eigen::Matrix<S, Eigen::Dynamic, 1>& params) const {
    const auto& pl = plant(params);
    return law<S>().uncancelled(LawPoint<S>{x1, x2, {}, S(0), pl.drift(x1, x2, S(0)), {}});
  }

  /// h of (2.3) (errata 1) at the point or box.
  template <class S>
  VecN<S> h(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v) const {
    const VecN<S> xi = v.segment(2 * n, n);
    if (cancel_known) return xi;
    const VecN<S> x1 = v.segment(0, n), x2 = v.segment(n, n);
    return uncancelled(x1, x2, Eigen::Matrix<S, Eigen::Dynamic, 1>(v.tail(v.size() - 4 * n))) + xi;
  }

  /// dh/dt along the sliding motion (x1' = x2, x2' = -C x2, xi' given).
  template <class S>
  VecN<S> h_rate(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v) const {
    const VecN<S> xi_rate = v.segment(3 * n, n);
    if (cancel_known) return xi_rate;
    // one direction, stored in place: every constant of the plant carries it too (a heap
    // derivative would leave a constant's empty, interval.hpp's IntervalGradient)
    using D = std::conditional_t<std::is_same_v<S, double>,
                                 Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>,
                                 IntervalAutoDiffN<1>>;
    using Der = typename D::DerType;
    Eigen::Matrix<D, Eigen::Dynamic, 1> w(v.size());
    for (Eigen::Index i = 0; i < v.size(); ++i) w(i) = D(v(i), Der::Zero());
    for (int i = 0; i < n; ++i) {
      w(i).derivatives()(0) = v(n + i);                 // x1' = x2
      w(n + i).derivatives()(0) = S(-c(i)) * v(n + i);  // x2' = -C x2
    }
    const VecN<D> x1 = w.segment(0, n), x2 = w.segment(n, n);
    const VecN<D> known =
        uncancelled(x1, x2, Eigen::Matrix<D, Eigen::Dynamic, 1>(w.tail(w.size() - 4 * n)));
    VecN<S> out(n);
    for (int i = 0; i < n; ++i) out(i) = S(known(i).derivatives()(0)) + xi_rate(i);
    return out;
  }

  /// k_plus |dh/dt| / (varrho mu^2) per entry (the gamma0 each component asks for); the
  /// norm form's certifying entry, then its exact entry (0 where h may vanish).
  template <class S>
  std::vector<S> required(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v, Tri* exact_applies) const {
    using std::abs;
    using std::sqrt;
    const Eigen::Matrix<S, Eigen::Dynamic, 1> P = v.tail(v.size() - 4 * n);
    const S scale = P(varrho_param) * P(mu_param) * P(mu_param);
    const VecN<S> rate = h_rate(v);
    std::vector<S> out;
    if (per_component) {
      for (int i = 0; i < n; ++i) out.push_back(S(k_max(i)) * abs(rate(i)) / scale);
      return out;
    }
    out.push_back(S(k_max(0)) * sqrt(rate.squaredNorm()) / scale);
    const VecN<S> hv = h(v);
    const S norm2 = hv.squaredNorm();
    *exact_applies = is_positive(norm2);
    out.push_back(certainly(*exact_applies) ? S(k_max(0)) * abs(hv.dot(rate)) / sqrt(norm2) / scale
                                            : S(0));
    return out;
  }

  template <class S>
  void operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v, MarginSet<S>& out) const {
    const S gamma0 = v(4 * n + gamma0_param);
    Tri exact = Tri::False;
    const std::vector<S> r = required(v, &exact);
    if (per_component) {
      for (const S& ri : r) out.add(ri - gamma0, Tri::True, Role::Both);
      return;
    }
    out.add(r[0] - gamma0, Tri::True, Role::Certify);
    out.add(r[1] - gamma0, certainly(exact) ? Tri::True : Tri::False, Role::Refute);
  }
};

/// Variable names: x1 names, their rates, xi_i, dxi_i, gamma0, mu, varrho.
std::vector<std::string> adaptive_condition_variable_names(
    int n, const std::vector<std::string>& coordinates = {});

}  // namespace asmc::lyapunov
