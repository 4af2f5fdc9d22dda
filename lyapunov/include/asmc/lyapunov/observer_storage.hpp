// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Property 5 of issue 6: the observer-controller of section 3.2 (theorem 3.2.1). With the
/// super-twisting observer (3.11), the adaptive gains k (3.12) and lambda (3.13) and the
/// storage function (3.14)
///   V = p0/2 ||sigma(x_hat)||^2 + p1/2 ||e1||^2 + p2/2 ||e2||^2,   e = x - x_hat,
/// the proof (3.19)-(3.27) gives W' <= -gamma sqrt(W) for W = [sqrt(V) - mu]_+^2, i.e.
///   outside the mu-zone (sqrt(V) > mu):   V' <= -gamma sqrt(V),
/// while ||e2|| <= e2+ (3.18) and ||xi|| <= xi+. The margin V' + gamma sqrt(V) <= 0 is
/// evaluated on the closed loop itself (plant f, g at the true state; the observer and the
/// controller through control/include/asmc/control/super_twisting.hpp), not on the proof's
/// bounds, so a certificate is a certificate of the claim and a counterexample refutes it.
/// mu is the re-derived zone radius (compute_mu_zone, docs/errata/control.md 12-13).
///
/// Variables, in this order: x1_hat (n), x2_hat (n), e1 (n), e2 (n), xi (n). The set-valued
/// signs Sign(sigma_hat) and Sign(e1) enter as the interval hull [-1, 1] where they are not
/// definite (a superset of the Filippov set: sound). Enclosures: natural and mean-value
/// forms, the tighter per box (the laws compile on AutoDiff over intervals: where Sign or
/// sqrt||e1|| is not differentiable on a box its derivative enclosure is unbounded and only
/// the natural form is used there); the engine splits on sigma_hat_i = 0 and e1_i = 0.
#include "asmc/control/super_twisting.hpp"
#include "asmc/lyapunov/property.hpp"
#include "asmc/lyapunov/smc_properties.hpp"

namespace asmc::lyapunov {

template <class S>
SuperTwistingParams<S> cast_params(const SuperTwistingParams<double>& p) {
  SuperTwistingParams<S> q;
  q.c = p.c.cast<S>();
  q.x1_target = p.x1_target.cast<S>();
  q.p0 = S(p.p0), q.p1 = S(p.p1), q.p2 = S(p.p2);
  q.alpha = S(p.alpha), q.gamma = S(p.gamma), q.rho = S(p.rho), q.eps = S(p.eps);
  q.e2_plus = S(p.e2_plus), q.L_f = S(p.L_f), q.xi_plus = S(p.xi_plus);
  q.seed_gain = p.seed_gain;
  return q;
}

template <class PlantFactory>
struct ObserverStorageMargins {
  int n = 0;
  SuperTwistingParams<double> params;
  double mu = 0;           // zone radius for sqrt(V); set with compute_mu_zone(params, n)
  double claim_gamma = 0;  // the rate claimed; <= 0: params.gamma (the theorem's)
  PlantFactory plant;

  template <class S>
  S storage(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v) const {
    const auto q = cast_params<S>(params);
    const VecN<S> x1h = v.segment(0, n), x2h = v.segment(n, n);
    return compute_storage(q, compute_sigma(x1h, x2h, q.c, q.x1_target),
                           VecN<S>(v.segment(2 * n, n)), VecN<S>(v.segment(3 * n, n)));
  }

  template <class S>
  void operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v, MarginSet<S>& out) const {
    using std::sqrt;
    const auto q = cast_params<S>(params);
    const VecN<S> x1h = v.segment(0, n), x2h = v.segment(n, n), e1 = v.segment(2 * n, n),
                  e2 = v.segment(3 * n, n), xi = v.segment(4 * n, n);
    const VecN<S> x1 = x1h + e1, x2 = x2h + e2;
    const auto pl = plant(Eigen::Matrix<S, Eigen::Dynamic, 1>());
    const S t(0);
    const VecN<S> f_hat = pl.drift(x1h, x2h, t);
    const MatN<S> g_hat = pl.input_matrix(x1h, t);
    const S lambda = compute_observer_lambda(q, e1);
    const S k = compute_observer_smc_gain(q, compute_kappa(q, f_hat, x2h, e1, lambda));
    const VecN<S> sigma = compute_sigma(x1h, x2h, q.c, q.x1_target);
    const VecN<S> u = -(g_hat.partialPivLu().solve(VecN<S>(k * compute_sign(sigma))));
    VecN<S> dx1h, dx2h;
    compute_observer_rate(q, x2h, f_hat, VecN<S>(g_hat * u), e1, lambda, dx1h, dx2h);
    const VecN<S> dx2 = pl.drift(x1, x2, t) + pl.input_matrix(x1, t) * u + xi;
    const VecN<S> de1 = x2 - dx1h, de2 = dx2 - dx2h;
    const S V = compute_storage(q, sigma, e1, e2);
    const S vdot = q.p0 * sigma.dot(VecN<S>(dx2h + q.c.cwiseProduct(dx1h))) + q.p1 * e1.dot(de1) +
                   q.p2 * e2.dot(de2);
    const S m(mu);
    const S rate(claim_gamma > 0 ? claim_gamma : params.gamma);
    out.add(vdot + rate * sqrt(V), is_positive(S(V - m * m)), Role::Both);
  }

  /// Split where Sign jumps: sigma_hat_i = 0 (on x2_hat_i), else e1_i = 0.
  SplitHint hint(const IntervalVector& box) const {
    const SplitHint h = sigma_sign_hint(box, n, params.c, params.x1_target);
    if (h.index >= 0) return h;
    for (int i = 0; i < n; ++i)
      if (box(2 * n + i).lower() < 0.0 && box(2 * n + i).upper() > 0.0) return {2 * n + i, 0.0};
    return {};
  }
};

}  // namespace asmc::lyapunov
