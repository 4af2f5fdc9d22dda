// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Property 1 of issue 6 for plants whose input matrix g may be near singular (the hexapod
/// of section 4.2, G of (4.9)): sliding existence s_i sigma_i' < 0 off sigma = 0 for the
/// conventional SMC (2.4)-(2.6) and for the regularized SMC (2.23)-(2.26), certified with an
/// interval lower bound on sigma_min(g) over the box (singularity/singular_value_bound.hpp)
/// instead of an interval inverse of g (which over a 6x6 box is far too wide).
///
/// Certificate (Role::Certify, the proofs' sufficient conditions), with known = C x2 + f:
///   conventional (2.4), u = -g^-1 [k Sign(sigma) + known]: sigma' = -k s + xi exactly when g
///     is invertible, so   sigma_min(g) > 0   and   -k + s_i xi_i < 0;
///     (with cancel_known = false, u = -k g^-1 Sign(sigma): -k + s_i (xi_i + known_i) < 0);
///   regularized (2.23): sigma' = -k s + Xi (k s + known) + xi with ||Xi|| <= m of (2.25),
///     m = e / (sigma_min(g)^2 + e), e = eps^2, and ||k s + known|| <= k sqrt(n) + ||known||:
///       -k + s_i xi_i + m (k sqrt(n) + ||known||) < 0     (per coordinate: (2.26) per i).
/// Each entry applies on the half-space sign(sigma_i) = s_i (the engine splits there), and
/// since it does not depend on the other signs it also covers sigma_j = 0, j != i.
///
/// Refutation (Role::Refute): at a point (a degenerate box, and in double for the re-check)
/// the closed loop itself, sigma' = known + g u + xi with u from compute_conventional_smc /
/// compute_regularized_smc, margins s_i sigma_i' for s = sign(sigma). Over a wide box these
/// entries do not apply (an interval LU of g over a box is not attempted).
///
/// Variables: x1 (n), x2 (n), xi (n), then the parameters: conventional (rho, L) with
/// k = L + rho, or (k); regularized (k, eps).
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "asmc/control/conventional_smc.hpp"
#include "asmc/control/regularized_smc.hpp"
#include "asmc/lyapunov/smc_properties.hpp"
#include "asmc/singularity/singular_value_bound.hpp"

namespace asmc::lyapunov {

/// sigma_min(g): the double SVD (re-checks only), or the sound enclosure over an interval
/// matrix.
inline double enclose_sigma_min(const MatN<double>& g) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(g).singularValues().minCoeff();
}
inline Interval enclose_sigma_min(const MatN<Interval>& g) {
  return singularity::enclose_smallest_singular_value(g);
}

/// Is the box a single point? (double: always; AutoDiff over intervals: never asked.)
template <class S>
bool is_point(const VecN<S>& v) {
  if constexpr (std::is_same_v<S, Interval>) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (v(i).lower() != v(i).upper()) return false;
    return true;
  } else {
    return std::is_same_v<S, double>;
  }
}

/// A plant factory for a model without interval parameters: the model cast to each scalar
/// (e.g. CastPlant<Hexapod>{Hexapod(parameters)}).
template <class Model>
struct CastPlant {
  Model model;
  template <class S>
  auto operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    return model.template cast<S>();
  }
};

enum class SmcLaw { Conventional, Regularized };

template <class PlantFactory>
struct SigmaMinSlidingMargins {
  /// The sigma_min enclosure has no derivative: natural form only.
  static constexpr bool natural_only = true;
  explicit SigmaMinSlidingMargins(PlantFactory p) : plant(std::move(p)) {}
  int n = 0;
  SmcLaw law = SmcLaw::Conventional;
  SmcLawData smc;      // c, x1_target, gain (conventional), cancel_known
  int eps_param = -1;  // regularized: eps = P(eps_param), k = P(smc.gain_param)
  PlantFactory plant;

  template <class S>
  void operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v, MarginSet<S>& out) const {
    using std::sqrt;
    const auto [x1, x2, xi, P, f, g] = unpack_smc_point(v, n, plant);
    const VecN<S> cc = smc.c.cast<S>();
    const VecN<S> known = cc.cwiseProduct(x2) + f;
    const VecN<S> sigma = compute_sigma(x1, x2, cc, VecN<S>(smc.x1_target.cast<S>()));
    const bool regularized = law == SmcLaw::Regularized;
    const S k = regularized || !smc.gain_from_bound ? P(smc.gain_param)
                                                    : S(P(smc.gain_param) + P(smc.bound_param));
    const S e = regularized ? S(P(eps_param) * P(eps_param)) : S(0);
    const S smin = enclose_sigma_min(g);
    // the law is defined: g g^T + eps^2 I invertible (conventional: g invertible)
    out.add(-(smin * smin + e), Tri::True, Role::Certify);
    S coupling(0);  // m (k sqrt(n) + ||known||) of (2.26), or 0
    if (regularized) coupling = e / (smin * smin + e) * (k * sqrt(S(n)) + known.norm());
    for (int i = 0; i < n; ++i) {
      for (const int si : {1, -1}) {
        const S s(si);
        S m = -k + s * xi(i) + coupling;
        if (!regularized && !smc.cancel_known) m += s * known(i);
        out.add(m, si > 0 ? is_positive(sigma(i)) : is_negative(sigma(i)), Role::Certify);
      }
    }
    add_closed_loop(x1, x2, xi, f, g, known, sigma, k, e, out);
  }

  /// Domain widths of x1 and x2 (2n), to compare sides; empty: unit widths.
  Eigen::VectorXd scale;

  /// Where to split: while sigma_min(g) > 0 is not certain, the widest x1 (g depends on x1
  /// only). For the regularized law, also while the coupling m (k sqrt(n) + ||known||) of
  /// (2.26) would pass with sigma_min(g) at its enclosure's upper end (then only a tighter
  /// sigma_min bound, i.e. a smaller pose box, can certify: velocities enter through
  /// ||C x2 + f|| alone, and splitting them too costs a factor 2^n of boxes for nothing);
  /// else the widest x1 or x2. The conventional law then splits where sigma_i = 0 crosses
  /// the box (cancel_known = false makes the margins sign-dependent).
  SplitHint hint(const IntervalVector& box) const {
    const bool regularized = law == SmcLaw::Regularized;
    bool invertible = false, poses_only = false;
    try {
      const IntervalVector P = box.tail(box.size() - 3 * n);
      const auto pl = plant(P);
      const VecN<Interval> x1 = box.head(n), x2 = box.segment(n, n);
      const Interval smin = enclose_sigma_min(pl.input_matrix(x1, Interval(0.0)));
      invertible = smin.lower() > 0.0;
      if (regularized && invertible) {
        const Interval k = P(smc.gain_param), e = boost::numeric::square(P(eps_param));
        const VecN<Interval> known = VecN<Interval>(smc.c.cast<Interval>()).cwiseProduct(x2) +
                                     pl.drift(x1, x2, Interval(0.0));
        const Interval best(smin.upper());
        const Interval coupling =
            e / (best * best + e) * (k * boost::numeric::sqrt(Interval(n)) + known.norm());
        double xi_max = 0;
        for (int i = 0; i < n; ++i) xi_max = std::max(xi_max, boost::numeric::norm(box(2 * n + i)));
        poses_only = (-k + Interval(xi_max) + coupling).upper() < 0.0;
      }
    } catch (const std::exception&) {
    }
    if (!invertible || poses_only) return widest(box, n);
    if (regularized) return widest(box, 2 * n);
    return sigma_sign_hint(box, n, smc.c, smc.x1_target);
  }

 private:
  SplitHint widest(const IntervalVector& box, int count) const {
    SplitHint h;
    double best = 0;
    for (int i = 0; i < count; ++i) {
      const double w = boost::numeric::width(box(i)) / (scale.size() ? scale(i) : 1.0);
      if (std::isfinite(w) && w > best) best = w, h.index = i, h.value = value_of(box(i));
    }
    return h;
  }

  template <class S>
  void add_closed_loop(const VecN<S>& x1, const VecN<S>& x2, const VecN<S>& xi, const VecN<S>& f,
                       const MatN<S>& g, const VecN<S>& known, const VecN<S>& sigma, const S& k,
                       const S& e, MarginSet<S>& out) const {
    Tri definite = is_point(x1) && is_point(x2) ? Tri::True : Tri::False;
    for (int i = 0; i < n && definite == Tri::True; ++i)
      definite = tri(certainly(is_positive(sigma(i))) || certainly(is_negative(sigma(i))));
    if (definite == Tri::False) {
      for (int i = 0; i < n; ++i) out.add(S(0), Tri::False, Role::Refute);
      return;
    }
    const VecN<S> s = compute_sign(sigma);
    VecN<S> u;
    if (law == SmcLaw::Regularized) {
      u = compute_regularized_smc(g, e, k, s, known);
    } else {
      ConventionalSmcParams<S> p;
      p.c = smc.c.cast<S>();
      p.x1_target = smc.x1_target.cast<S>();
      p.k = k;
      p.cancel_known = smc.cancel_known;
      u = compute_conventional_smc(p, x1, x2, f, g);
    }
    const VecN<S> sigma_dot = known + g * u + xi;
    for (int i = 0; i < n; ++i) out.add(s(i) * sigma_dot(i), Tri::True, Role::Refute);
  }
};

}  // namespace asmc::lyapunov
