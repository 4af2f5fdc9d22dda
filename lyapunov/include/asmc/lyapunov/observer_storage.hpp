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
/// mu is the re-derived zone radius (compute_mu_zone, docs/errata/control.md 12-13). The
/// law is control/'s ObserverSmcLawTpl, the same struct the simulated controller runs.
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

template <class PlantFactory>
struct ObserverStorageMargins {
  int n = 0;
  ObserverSmcLaw law;      // the law the simulator runs (law.params: its constants)
  double mu = 0;           // zone radius for sqrt(V); set with law.mu_zone()
  double claim_gamma = 0;  // the rate claimed; <= 0: the theorem's gamma
  PlantFactory plant;

  template <class S>
  S storage(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v) const {
    const auto q = law.template cast<S>().params;
    const VecN<S> x1h = v.segment(0, n), x2h = v.segment(n, n);
    return compute_storage(q, compute_sigma(x1h, x2h, q.c, q.x1_target),
                           VecN<S>(v.segment(2 * n, n)), VecN<S>(v.segment(3 * n, n)));
  }

  /// The closed loop at (x_hat, e, xi): the law (u and the observer rate z') evaluated at
  /// y = x1 = x1_hat + e1 with z = x_hat as LawController does (its e1 passed as the
  /// variable, not recomputed), and the plant at the true state x = x_hat + e.
  template <class S>
  void operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v, MarginSet<S>& out) const {
    using std::sqrt;
    const ObserverSmcLawTpl<S> l = law.template cast<S>();
    const auto& q = l.params;
    const VecN<S> x1h = v.segment(0, n), x2h = v.segment(n, n), e1 = v.segment(2 * n, n),
                  e2 = v.segment(3 * n, n), xi = v.segment(4 * n, n);
    const VecN<S> x1 = x1h + e1, x2 = x2h + e2;
    VecZ<S> z(2 * n);
    z << x1h, x2h;
    const auto& pl = plant(Eigen::Matrix<S, Eigen::Dynamic, 1>());
    const S t(0);
    const LawPoint<S> p = make_law_point(l, pl, x1, x2, z, t);
    const VecN<S> u = l.control_at(p, l.switching(p), e1);  // e1: the variable (see the law)
    const VecZ<S> dz = l.rate_at(p, u, e1);
    const VecN<S> dx1h = dz.head(n), dx2h = dz.tail(n);
    const VecN<S> dx2 = pl.drift(x1, x2, t) + pl.input_matrix(x1, t) * u + xi;
    const VecN<S> de1 = x2 - dx1h, de2 = dx2 - dx2h;
    const VecN<S> sigma = l.sigma(p);
    const S V = compute_storage(q, sigma, e1, e2);
    const S vdot = q.p0 * sigma.dot(VecN<S>(dx2h + q.c.cwiseProduct(dx1h))) + q.p1 * e1.dot(de1) +
                   q.p2 * e2.dot(de2);
    const S m(mu);
    const S rate(claim_gamma > 0 ? claim_gamma : law.params.gamma);
    out.add(vdot + rate * sqrt(V), is_positive(S(V - m * m)), Role::Both);
  }

  /// Split where Sign jumps: sigma_hat_i = 0 (on x2_hat_i), else e1_i = 0.
  SplitHint hint(const IntervalVector& box) const {
    const SplitHint h = sigma_sign_hint(box, n, law.params.c, law.params.x1_target);
    if (h.index >= 0) return h;
    for (int i = 0; i < n; ++i)
      if (box(2 * n + i).lower() < 0.0 && box(2 * n + i).upper() > 0.0) return {2 * n + i, 0.0};
    return {};
  }
};

}  // namespace asmc::lyapunov
