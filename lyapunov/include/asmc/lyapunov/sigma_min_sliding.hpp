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
/// the closed loop itself, sigma' = known + g u + xi with u the simulator's law
/// (ConventionalSmcLawTpl / RegularizedSmcLawTpl in S, control(p, s)), margins s_i sigma_i' for s =
/// sign(sigma). Over a wide box these entries do not apply (an interval LU of g over a box is not
/// attempted).
///
/// Variables: x1 (n), x2 (n), xi (n), then the parameters: conventional (rho, L) with
/// k = L + rho, or (k); regularized (k, eps).
#include <Eigen/SVD>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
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

/// Is x exactly 0? (double: asked only when x is neither certainly positive nor negative.)
template <class S>
bool is_exact_zero(const S& x) {
  if constexpr (std::is_same_v<S, Interval>)
    return x.lower() == 0.0 && x.upper() == 0.0;
  else
    return std::is_same_v<S, double>;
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

/// The hexapod of section 4.2 as a plant factory. The law uses the nominal parameters
/// (`nominal`); the true platform mass and principal inertia may be interval parameters of
/// the box (`mass_param`: P index of m, `inertia_param`: P index of Jx, then Jy, Jz; -1:
/// the nominal value), so the box also covers a mass/inertia mismatch. G = M^-1 L^T
/// (4.9) with L independent of m and J, so G G0^-1 = M^-1 M0 =
/// diag((m0 / m) I, E^-1 diag(J0 / J) E) exactly (`input_ratio`), and sigma_min(G0) over a
/// pose box comes from singularity::enclose_input_matrix_sigma_min (mean-value form,
/// preconditioned Cholesky, product bound).
struct HexapodPlant {
  Hexapod nominal;
  int mass_param = -1, inertia_param = -1;

  bool has_mismatch() const { return mass_param >= 0 || inertia_param >= 0; }

  /// The true plant (parameters from P where given).
  template <class S>
  HexapodTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>& P) const {
    const HexapodTpl<S> h = nominal.template cast<S>();
    const S m = mass_param >= 0 ? P(mass_param) : h.mass();
    Eigen::Matrix<S, 3, 1> J = h.inertia();
    if (inertia_param >= 0)
      for (int i = 0; i < 3; ++i) J(i) = P(inertia_param + i);
    return HexapodTpl<S>(h.base_joints(), h.platform_joints(), m, J, h.gravity(), h.orientation());
  }
  /// The controller's model.
  template <class S>
  HexapodTpl<S> law_plant() const {
    return nominal.template cast<S>();
  }
  /// G G0^-1 = M^-1 M0 at x1 (true over nominal).
  template <class S>
  MatN<S> input_ratio(const Eigen::Matrix<S, Eigen::Dynamic, 1>& P, const VecN<S>& x1) const {
    const HexapodTpl<S> t = (*this)(P), n0 = law_plant<S>();
    const Eigen::Matrix<S, 3, 1> phi = x1.template tail<3>();
    const Eigen::Matrix<S, 3, 3> E = hexapod_rate_map<S>(t.orientation(), phi);
    MatN<S> r = MatN<S>::Zero(6, 6);
    for (int i = 0; i < 3; ++i) r(i, i) = n0.mass() / t.mass();
    for (int j = 0; j < 3; ++j) {
      const Eigen::Matrix<S, 3, 1> col =
          E.col(j).cwiseProduct(n0.inertia()).cwiseQuotient(t.inertia());
      r.template block<3, 1>(3, 3 + j) = hexapod_inverse_rate_map<S>(t.orientation(), phi, col);
    }
    return r;
  }
  /// sigma_min(G0) over the pose box x1 (the law's input matrix). The last result per
  /// thread is kept (the search asks twice per box: for the split hint and the margins).
  Interval law_input_sigma_min(const IntervalVector& x1) const {
    struct Last {
      std::uint64_t id = 0;
      IntervalVector x1;
      Interval value;
    };
    thread_local Last last;
    if (last.id == id && last.x1.size() == x1.size()) {
      bool same = true;
      for (Eigen::Index i = 0; i < x1.size() && same; ++i)
        same = last.x1(i).lower() == x1(i).lower() && last.x1(i).upper() == x1(i).upper();
      if (same) return last.value;
    }
    const Interval v = singularity::enclose_input_matrix_sigma_min(nominal, x1);
    last = Last{id, x1, v};
    return v;
  }

  /// Identifies `nominal` for the cache above (copies share it: `nominal` is not to be
  /// changed after construction).
  std::uint64_t id = next_id();

 private:
  static std::uint64_t next_id() {
    static std::atomic<std::uint64_t> counter{0};
    return ++counter;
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
  /// SlidingExistence: s_i sigma_i' < 0. LyapunovDecrease (2.3)-(2.5): V' <= -rate sqrt(2V),
  /// certified by s_i sigma_i' + rate <= 0 for every i (the seed's proof), refuted by
  /// V' + rate ||sigma|| > 0 at a point; rate = P(smc.rate_param), or k.
  SmcClaim claim = SmcClaim::SlidingExistence;
  SmcLawData smc;      // c, x1_target, gain (conventional), cancel_known
  int eps_param = -1;  // regularized: eps = P(eps_param), k = P(smc.gain_param)
  PlantFactory plant;

  static constexpr bool has_law_plant = requires(const PlantFactory& p) { p.has_mismatch(); };

  /// The law's model at the parameters P (the true plant unless the factory separates them).
  template <class S>
  decltype(auto) law_model(const Eigen::Matrix<S, Eigen::Dynamic, 1>& P) const {
    if constexpr (has_law_plant)
      return plant.template law_plant<S>();
    else
      return plant(P);
  }
  bool mismatch() const {
    if constexpr (has_law_plant)
      return plant.has_mismatch();
    else
      return false;
  }

  /// sigma_min of the law's input matrix over the box's poses: the enclosure of the
  /// interval matrix g0 (natural, cheap) when its lower end exceeds `enough`, else
  /// intersected with the factory's pose-box enclosure (hexapod: mean-value form,
  /// preconditioned Cholesky, product bound; about 20 times the cost).
  Interval law_sigma_min(const IntervalVector& box,
                         double enough = std::numeric_limits<double>::infinity()) const {
    const IntervalVector P = box.tail(box.size() - 3 * n);
    const VecN<Interval> x1 = box.head(n);
    const MatN<Interval> g0 = law_model<Interval>(P).input_matrix(x1, Interval(0.0));
    Interval s = enclose_sigma_min(g0);
    if constexpr (requires { plant.law_input_sigma_min(IntervalVector(x1)); }) {
      if (s.lower() > enough) return s;
      const Interval t = plant.law_input_sigma_min(IntervalVector(x1));
      const double lo = std::max(s.lower(), t.lower()), hi = std::min(s.upper(), t.upper());
      s = lo <= hi ? Interval(lo, hi) : Interval(lo);
    }
    return s;
  }

  /// The sigma_min(g0) lower bound above which the certificate's sigma_min terms pass on
  /// the box: 0 for the conventional law (g0 invertible), for the regularized law the
  /// sigma_min with m (k sqrt(n) + ||known||) < k - max|xi_i| - rate; -1 when no bound can
  /// make the certificate pass (then the cheap enclosure is enough).
  double sigma_min_enough(const IntervalVector& box) const {
    if (law != SmcLaw::Regularized) return 0.0;
    try {
      const IntervalVector P = box.tail(box.size() - 3 * n);
      const VecN<Interval> x1 = box.head(n), x2 = box.segment(n, n);
      const Interval k = P(smc.gain_param), e = boost::numeric::square(P(eps_param));
      const Interval rate = claim == SmcClaim::LyapunovDecrease
                                ? (smc.rate_param >= 0 ? P(smc.rate_param) : k)
                                : Interval(0.0);
      const VecN<Interval> known = VecN<Interval>(smc.c.cast<Interval>()).cwiseProduct(x2) +
                                   plant(P).drift(x1, x2, Interval(0.0));
      Interval xi_max(0.0);
      for (int i = 0; i < n; ++i)
        xi_max = Interval(std::max(xi_max.upper(), boost::numeric::norm(box(2 * n + i))));
      const Interval slack = k - xi_max - rate;
      if (!(slack.lower() > 0.0)) return -1.0;
      const Interval m =
          Interval(slack.lower()) / (k * boost::numeric::sqrt(Interval(n)) + known.norm());
      if (!(m.lower() > 0.0) || !(m.lower() < 1.0)) return m.lower() >= 1.0 ? 0.0 : -1.0;
      const Interval need = boost::numeric::sqrt(e * (Interval(1.0) / Interval(m.lower()) - 1.0));
      return std::nextafter(need.upper(), std::numeric_limits<double>::infinity());
    } catch (const std::exception&) {
      return std::numeric_limits<double>::infinity();
    }
  }

  template <class S>
  void operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v, MarginSet<S>& out) const {
    using std::sqrt;
    const auto& [at, xi, P] = unpack_smc_point(v, n, plant);
    const VecN<S>&x1 = at.x1, &x2 = at.x2, &f = at.f;
    const MatN<S>& g = at.g;
    const auto& model0 = law_model<S>(P);
    const VecN<S> f0 = model0.drift(x1, x2, S(0));
    const MatN<S> g0 = model0.input_matrix(x1, S(0));
    const VecN<S> cc = smc.c.cast<S>();
    const VecN<S> known = cc.cwiseProduct(x2) + f;    // the plant's
    const VecN<S> known0 = cc.cwiseProduct(x2) + f0;  // the law's
    const VecN<S> sigma = compute_sigma(x1, x2, cc, VecN<S>(smc.x1_target.cast<S>()));
    const bool regularized = law == SmcLaw::Regularized;
    const S k = regularized || !smc.gain_from_bound ? P(smc.gain_param)
                                                    : S(P(smc.gain_param) + P(smc.bound_param));
    const S e = regularized ? S(P(eps_param) * P(eps_param)) : S(0);
    if (regularized && mismatch())
      throw std::invalid_argument("a mass/inertia mismatch is verified for the conventional law");
    const bool decrease = claim == SmcClaim::LyapunovDecrease;
    const S rate = !decrease ? S(0) : (smc.rate_param >= 0 ? P(smc.rate_param) : k);
    S smin;
    if constexpr (std::is_same_v<S, Interval>)
      smin = law_sigma_min(v, sigma_min_enough(v));
    else
      smin = enclose_sigma_min(g0);
    // the law is defined: g0 g0^T + eps^2 I invertible (conventional: g0 invertible)
    out.add(-(smin * smin + e), Tri::True, Role::Certify);
    S coupling(0);  // m (k sqrt(n) + ||known||) of (2.26), or 0
    if (regularized) coupling = e / (smin * smin + e) * (k * sqrt(S(n)) + known.norm());
    // mismatch (conventional): sigma' = -k s + (I - M^-1 M0)(k s + a known0)
    //   + (known - a known0) + xi, a = 1 when the law cancels the known part
    MatN<S> delta;
    VecN<S> rest, sgn;
    const bool mis = mismatch() && !regularized;
    if (mis) {
      if constexpr (has_law_plant) {
        delta = MatN<S>::Identity(n, n) - plant.input_ratio(P, x1);
        rest = smc.cancel_known ? VecN<S>(f - f0) : known;
        sgn = compute_sign(sigma);
      }
    }
    for (int i = 0; i < n; ++i) {
      for (const int si : {1, -1}) {
        const S s(si);
        S m = -k + s * xi(i) + coupling + rate;
        if (mis) {
          VecN<S> ks = k * sgn;
          ks(i) = k * s;
          if (smc.cancel_known) ks += known0;
          m += s * (delta.row(i).dot(ks) + rest(i));
        } else if (!regularized && !smc.cancel_known) {
          m += s * known(i);
        }
        out.add(m, si > 0 ? is_positive(sigma(i)) : is_negative(sigma(i)), Role::Certify);
      }
    }
    add_closed_loop(x1, x2, xi, f0, g0, g, known, sigma, k, regularized ? P(eps_param) : S(0), rate,
                    out);
  }

  /// Domain widths of x1 and x2 (2n), to compare sides; empty: unit widths.
  Eigen::VectorXd scale;

  /// Where to split: while sigma_min(g) > 0 is not certain, the widest x1 (g depends on x1
  /// only). For the regularized law, also while the coupling m (k sqrt(n) + ||known||) of
  /// (2.26) would pass with sigma_min(g) at its enclosure's upper end (then only a tighter
  /// sigma_min bound, i.e. a smaller pose box, can certify: velocities enter through
  /// ||C x2 + f|| alone, and splitting them too costs a factor 2^n of boxes for nothing);
  /// else the widest x1 or x2. The conventional law then splits where sigma_i = 0 crosses
  /// the box (cancel_known = false makes the margins sign-dependent). With a mass or
  /// inertia mismatch each parameter range is halved once before that, and once no
  /// sigma_i = 0 is left the widest of x1, x2 and the parameters is split.
  SplitHint hint(const IntervalVector& box) const {
    const bool regularized = law == SmcLaw::Regularized;
    bool invertible = false, poses_only = false;
    try {
      const IntervalVector P = box.tail(box.size() - 3 * n);
      const auto& pl = plant(P);
      const VecN<Interval> x1 = box.head(n), x2 = box.segment(n, n);
      const Interval smin = law_sigma_min(box, sigma_min_enough(box));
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
    if (mismatch()) {  // halve each mass/inertia range once first: the box midpoints then
      // try true values off the nominal one, where a mismatch counterexample lies
      for (Eigen::Index j = 0; j < param_scale.size(); ++j) {
        const Eigen::Index i = 3 * n + j;
        if (param_scale(j) > 0 && boost::numeric::width(box(i)) > 0.75 * param_scale(j))
          return {static_cast<int>(i), value_of(box(i))};
      }
    }
    const SplitHint h = sigma_sign_hint(box, n, smc.c, smc.x1_target);
    if (h.index >= 0 || !mismatch()) return h;
    return widest_with_params(box);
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
  /// The widest of x1, x2 and the mass/inertia parameters (normalized by `param_scale`).
  SplitHint widest_with_params(const IntervalVector& box) const {
    SplitHint h = widest(box, 2 * n);
    double best = h.index >= 0
                      ? boost::numeric::width(box(h.index)) / (scale.size() ? scale(h.index) : 1.0)
                      : 0.0;
    bool param = false;  // a parameter wins a tie with the states: it holds the failure
    for (Eigen::Index j = 0; j < param_scale.size(); ++j) {
      if (!(param_scale(j) > 0)) continue;
      const Eigen::Index i = 3 * n + j;
      const double w = boost::numeric::width(box(i)) / param_scale(j);
      if (std::isfinite(w) && (w > best || (!param && w >= best)))
        best = w, param = true, h.index = static_cast<int>(i), h.value = value_of(box(i));
    }
    return h;
  }

 public:
  /// Domain widths of the parameters that may be split (0: never split), per parameter.
  Eigen::VectorXd param_scale;

 private:
  template <class S>
  void add_closed_loop(const VecN<S>& x1, const VecN<S>& x2, const VecN<S>& xi, const VecN<S>& f0,
                       const MatN<S>& g0, const MatN<S>& g, const VecN<S>& known,
                       const VecN<S>& sigma, const S& k, const S& eps, const S& rate,
                       MarginSet<S>& out) const {
    using std::sqrt;
    const bool decrease = claim == SmcClaim::LyapunovDecrease;
    const int entries = decrease ? 1 : n;
    // the law at a point needs Sign(sigma) single-valued: every sigma_i certainly nonzero;
    // for V' of the conventional law without mismatch a sigma_j that is exactly 0 may take
    // s_j = 0 (sigma_i' = -k s_i + xi_i does not depend on s_j, and sigma_j sigma_j' = 0)
    const bool zero_ok = decrease && law == SmcLaw::Conventional && !mismatch();
    bool definite = is_point(x1) && is_point(x2);
    VecN<S> s(n);
    for (int i = 0; i < n && definite; ++i) {
      if (certainly(is_positive(sigma(i))))
        s(i) = S(1);
      else if (certainly(is_negative(sigma(i))))
        s(i) = S(-1);
      else if (zero_ok && is_exact_zero(sigma(i)))
        s(i) = S(0);
      else
        definite = false;
    }
    if (!definite) {
      for (int i = 0; i < entries; ++i) out.add(S(0), Tri::False, Role::Refute);
      return;
    }
    // the simulator's laws, instantiated with S, at the law model's f0, g0
    const LawPoint<S> point{x1, x2, {}, S(0), f0, g0};
    VecN<S> u;
    if (law == SmcLaw::Regularized) {
      RegularizedSmcLawTpl<S> reg;
      reg.c = smc.c.cast<S>();
      reg.x1_target = smc.x1_target.cast<S>();
      reg.fixed_gain = true;
      reg.k = k;
      reg.epsilon = constant_epsilon<S>(eps);
      u = reg.control(point, s);
    } else {  // s_j = 0 allowed (see above): the law is affine in s
      ConventionalSmcLawTpl<S> conv;
      conv.c = smc.c.cast<S>();
      conv.x1_target = smc.x1_target.cast<S>();
      conv.gain_mode = SmcGainMode::Fixed;
      conv.k = k;
      conv.cancel_known = smc.cancel_known;
      u = conv.control(point, s);
    }
    const VecN<S> sigma_dot = known + g * u + xi;
    if (!decrease) {
      for (int i = 0; i < n; ++i) out.add(s(i) * sigma_dot(i), Tri::True, Role::Refute);
      return;
    }
    S vdot(0), norm2(0);
    for (int i = 0; i < n; ++i) vdot += sigma(i) * sigma_dot(i), norm2 += sigma(i) * sigma(i);
    out.add(vdot + rate * sqrt(norm2), Tri::True, Role::Refute);
  }
};

}  // namespace asmc::lyapunov
