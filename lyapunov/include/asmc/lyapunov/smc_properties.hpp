// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Properties of the conventional SMC (2.4)-(2.6) on any SecondOrderAffinePlant, as margin
/// functors for MarginProperty (property.hpp).
///
/// Variables, in this order: x1 (n), x2 (n), xi (n) (the disturbance value, a box
/// [-L, L]^n contains the ball ||xi|| <= L of (2.1)), then the named parameters
/// (law gains k / rho, bound L, claimed rate rho, plant parameters: whatever the plant
/// factory reads).
///
/// The set-valued sign is handled by branching on the sign pattern s in {-1, 1}^n of sigma
/// (SPEC 6 "splitting on the sign of each sigma_i"): on the branch s, Sign(sigma) = s is a
/// constant and sigma-dynamics
///   sigma' = C x2 + f + g u(s) + xi,     u(s) = ConventionalSmcLawTpl<S>::control(p, s)
/// are smooth, so the mean-value form applies. u(s) is the law the simulator runs
/// (LawController<ConventionalSmcLaw>), instantiated with S; it is affine in s (a test pins
/// u(a s + (1 - a) s') = a u(s) + (1 - a) u(s')).
/// Entries of branch s apply where sign(sigma_j) = s_j for every j; at sigma_j = 0 the
/// Filippov value of sign is a convex combination of both branches and the margins are
/// affine in s_j, so both branches being certified covers the surface as well.
///
/// (1) Sliding existence, strict:   s_i sigma_i'(s) < 0            (sigma_i sigma_i' < 0).
/// (2) Lyapunov decrease, V = ||sigma||^2/2, claim V' <= -rho sqrt(2V) = -rho ||sigma||:
///     certified through the seed's proof, s_i sigma_i'(s) + rho <= 0 for every i
///     (then V' <= -rho (|sigma_1| + ... + |sigma_n|) <= -rho ||sigma||), refuted only by
///     the claim itself: sum_i sigma_i sigma_i'(s) + rho ||sigma|| > 0.
#include <functional>
#include <string>
#include <vector>

#include "asmc/control/conventional_smc.hpp"
#include "asmc/control/regularized_smc.hpp"
#include "asmc/lyapunov/property.hpp"

namespace asmc::lyapunov {

/// sigma restricted to the half-line of sign s (intervals), identity otherwise: on branch s
/// the point's sigma_i has sign s_i, so intersecting is sound and tighter.
inline double restrict_sign(double x, int) {
  return x;
}
inline Interval restrict_sign(const Interval& x, int s) {
  if (s > 0) return x.lower() >= 0.0 ? x : Interval(0.0, std::max(0.0, x.upper()));
  return x.upper() <= 0.0 ? x : Interval(std::min(0.0, x.lower()), 0.0);
}
template <int Max>
IntervalAutoDiffN<Max> restrict_sign(const IntervalAutoDiffN<Max>& x, int) {
  return x;
}

/// Split x2_i where sigma_i = x2_i + c_i (x1_i - x1*_i) = 0 crosses the box's middle (only
/// when sigma_i straddles 0); boxes are (x1, x2, ...) with n coordinates each.
inline SplitHint sigma_sign_hint(const IntervalVector& box, int n, const Eigen::VectorXd& c,
                                 const Eigen::VectorXd& x1_target) {
  for (int i = 0; i < n; ++i) {
    const Interval sig = box(n + i) + Interval(c(i)) * (box(i) - Interval(x1_target(i)));
    if (sig.lower() < 0.0 && sig.upper() > 0.0)
      return {n + i, -c(i) * (value_of(box(i)) - x1_target(i))};
  }
  return {};
}

/// A point of an SMC box v = (x1, x2, xi, P) (n coordinates each, then the parameters): the
/// law's point `at` (x1, x2 with the plant's drift f and input matrix g there; t = 0, the
/// verified plants are autonomous; no internal state), built in place once per evaluation
/// (a MatN of AutoDiff scalars is 36 of them to construct), the disturbance xi and P.
/// P refers to a per-thread buffer of unpack_smc_point (valid until its next call on the
/// thread): the parameters are copied without allocating once it has their size.
template <class S>
struct SmcBoxPoint {
  LawPoint<S> at;
  VecN<S> xi;
  const Eigen::Matrix<S, Eigen::Dynamic, 1>& P;
};
template <class S, class PlantFactory>
SmcBoxPoint<S> unpack_smc_point(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v, int n,
                                const PlantFactory& plant) {
  thread_local Eigen::Matrix<S, Eigen::Dynamic, 1> params;
  params = v.tail(v.size() - 3 * n);
  const auto& pl = plant(params);  // a reference when the factory keeps its plants
  const VecN<S> x1 = v.segment(0, n), x2 = v.segment(n, n);
  return {{x1, x2, {}, S(0), pl.drift(x1, x2, S(0)), pl.input_matrix(x1, S(0))},
          v.segment(2 * n, n),
          params};
}

enum class SmcClaim { SlidingExistence, LyapunovDecrease };

/// The law's data that are not variables (double coefficients, exact when written so).
struct SmcLawData {
  Eigen::VectorXd c;          // surface slopes (2.2)
  Eigen::VectorXd x1_target;  // x1*
  bool gain_from_bound = true;
  bool cancel_known = true;
  int gain_param = 0;    // parameter index of k (or of rho when gain_from_bound)
  int bound_param = -1;  // parameter index of L (used when gain_from_bound)
  int rate_param = -1;   // parameter index of the claimed rho of (2.5); -1: the law's k
};

/// PlantFactory: `template <class S> auto operator()(const Eigen::Matrix<S, -1, 1>& params)
/// const` returning a SecondOrderAffinePlant in scalar S.
template <class PlantFactory>
struct SmcMargins {
  int n = 0;
  SmcClaim claim = SmcClaim::SlidingExistence;
  SmcLawData law;
  PlantFactory plant;

  template <class S>
  void operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v, MarginSet<S>& out) const {
    using std::sqrt;
    const auto& [point, xi, P] = unpack_smc_point(v, n, plant);
    const MatN<S>& g = point.g;
    ConventionalSmcLawTpl<S> smc;
    smc.c = law.c.cast<S>();
    smc.x1_target = law.x1_target.cast<S>();
    smc.gain_mode = law.gain_from_bound ? SmcGainMode::Bound : SmcGainMode::Fixed;
    smc.k = smc.rho = P(law.gain_param);
    smc.bound_L = law.bound_param >= 0 ? P(law.bound_param) : S(0);
    smc.cancel_known = law.cancel_known;
    const S rho = law.rate_param >= 0 ? P(law.rate_param) : P(law.gain_param);
    const VecN<S> sigma = smc.sigma(point);
    const VecN<S> drift = smc.c.cwiseProduct(point.x2) + point.f + xi;

    const int patterns = 1 << n;
    for (int m = 0; m < patterns; ++m) {
      Tri applies = Tri::True;
      VecN<S> s(n);
      for (int j = 0; j < n; ++j) {
        const bool plus = (m >> j) & 1;
        s(j) = S(plus ? 1 : -1);
        applies = tri_and(applies, plus ? is_positive(sigma(j)) : is_negative(sigma(j)));
      }
      const int extra = claim == SmcClaim::LyapunovDecrease ? 1 : 0;
      if (applies == Tri::False && !out.evaluate_all) {
        for (int i = 0; i < n + extra; ++i) out.add(S(0), Tri::False);
        continue;
      }
      const VecN<S> sigma_dot = drift + g * smc.control(point, s);
      if (claim == SmcClaim::SlidingExistence) {
        for (int i = 0; i < n; ++i) out.add(s(i) * sigma_dot(i), applies, Role::Both);
      } else {
        S vdot = S(0), norm2 = S(0);
        for (int i = 0; i < n; ++i) {
          out.add(s(i) * sigma_dot(i) + rho, applies, Role::Certify);
          const int si = ((m >> i) & 1) ? 1 : -1;
          vdot += restrict_sign(sigma(i), si) * sigma_dot(i);
          norm2 += sigma(i) * sigma(i);
        }
        out.add(vdot + rho * sqrt(norm2), applies, Role::Refute);
      }
    }
  }

  SplitHint hint(const IntervalVector& box) const {
    return sigma_sign_hint(box, n, law.c, law.x1_target);
  }
};

/// (1) Sliding existence for the regularized SMC (2.23)-(2.26):
///   u = -g^T (g g^T + eps^2 I)^{-1} [k Sign(sigma) + C x2 + f]  (RegularizedSmcLawTpl<S> with
/// the gain k and a constant eps, the simulator's law), sigma' = C x2 + f + g u + xi, margins
/// s_i sigma_i'(s) < 0 per sign branch. Parameters: `gain_param` (k), `eps_param` (eps).
template <class PlantFactory>
struct RegularizedSmcMargins {
  int n = 0;
  Eigen::VectorXd c, x1_target;
  int gain_param = 0, eps_param = 1;
  PlantFactory plant;

  template <class S>
  void operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v, MarginSet<S>& out) const {
    const auto& [point, xi, P] = unpack_smc_point(v, n, plant);
    RegularizedSmcLawTpl<S> reg;
    reg.c = c.cast<S>();
    reg.x1_target = x1_target.cast<S>();
    reg.fixed_gain = true;
    reg.k = P(gain_param);
    reg.epsilon = constant_epsilon<S>(P(eps_param));
    const VecN<S> known = reg.known(point);
    const VecN<S> sigma = reg.sigma(point);
    for (int m = 0; m < (1 << n); ++m) {
      Tri applies = Tri::True;
      VecN<S> s(n);
      for (int j = 0; j < n; ++j) {
        const bool plus = (m >> j) & 1;
        s(j) = S(plus ? 1 : -1);
        applies = tri_and(applies, plus ? is_positive(sigma(j)) : is_negative(sigma(j)));
      }
      if (applies == Tri::False && !out.evaluate_all) {
        for (int i = 0; i < n; ++i) out.add(S(0), Tri::False);
        continue;
      }
      const VecN<S> sigma_dot = known + point.g * reg.control(point, s) + xi;
      for (int i = 0; i < n; ++i) out.add(s(i) * sigma_dot(i), applies, Role::Both);
    }
  }
};

/// Variable names x1_1.., x2_1.., xi_1.., then `params`.
std::vector<std::string> smc_variable_names(int n, const std::vector<std::string>& params,
                                            const std::vector<std::string>& coordinates = {});

/// Reaching-time bound (2.5) over a box of initial states: an enclosure [lo, hi] of
/// sup_{x0 in box} ||sigma(x0)|| / rho, hi from interval evaluation on a grid of
/// `2^refine` cells per non-degenerate side (at most 2^16 cells), lo the largest double
/// value at the grid's corners.
struct ReachingTimeBound {
  double lower = 0, upper = 0;
  long cells = 0;
};
ReachingTimeBound compute_reaching_time_bound(const IntervalVector& x1_box,
                                              const IntervalVector& x2_box,
                                              const Eigen::VectorXd& c,
                                              const Eigen::VectorXd& x1_target, const Interval& rho,
                                              int refine = 6);

}  // namespace asmc::lyapunov
