// SPDX-License-Identifier: GPL-3.0-or-later
// Soundness of asmc::Interval: for random boxes and random points inside them, the value
// at the point lies in the interval result over the box (and the point's own interval
// enclosure lies inside the box's: inclusion isotonicity). Zero misses are allowed.
// autodiff.hpp first: the generic laws find sign/pos/is_negative of AutoDiff at definition
#include "asmc/scalar/autodiff.hpp"
// (keep the block above first)
#include <boost/numeric/interval.hpp>
#include <boost/numeric/interval/io.hpp>
#include <functional>
#include <random>

#include "asmc/control/conventional_smc.hpp"
#include "asmc/control/super_twisting.hpp"
#include "asmc/model/disturbance.hpp"
#include "asmc/model/tss.txx"
// after tss.txx: TssTpl<Interval> is instantiated from the definitions
#include "asmc/model/tss.hxx"
#include "asmc/scalar/interval.hpp"
#include "asmc_test/rc.hpp"

using asmc::Interval;
using asmc::IntervalVector;

namespace {

// 100 RapidCheck cases x 5000 points x 3 properties = 1.5 10^6 points (corners included).
constexpr int kPointsPerBox = 5000;

bool encloses(const Interval& outer, double v) {
  return outer.lower() <= v && v <= outer.upper();
}
bool encloses(const Interval& outer, const Interval& inner) {
  return outer.lower() <= inner.lower() && inner.upper() <= outer.upper();
}

// A box [lo_i, lo_i + w_i] and kPointsPerBox points drawn inside it (deterministic from seed).
struct BoxAndPoints {
  IntervalVector box;
  std::vector<Eigen::VectorXd> points;
};

rc::Gen<BoxAndPoints> box_and_points(int n, double lo, double hi, double max_width,
                                     int points = kPointsPerBox) {
  return rc::gen::apply(
      [=](const Eigen::VectorXd& low, const Eigen::VectorXd& frac, std::uint32_t seed) {
        BoxAndPoints bp;
        bp.box.resize(n);
        for (int i = 0; i < n; ++i) bp.box(i) = Interval(low(i), low(i) + frac(i) * max_width);
        std::mt19937_64 rng(seed);
        for (int k = 0; k < points; ++k) {
          Eigen::VectorXd p(n);
          for (int i = 0; i < n; ++i) {
            // corners are included on purpose: k = 0 and k = 1 take the two extreme ends
            const double u =
                k == 0 ? 0.0 : (k == 1 ? 1.0 : std::uniform_real_distribution<double>(0, 1)(rng));
            p(i) = bp.box(i).lower() + u * (bp.box(i).upper() - bp.box(i).lower());
            if (p(i) > bp.box(i).upper()) p(i) = bp.box(i).upper();
          }
          bp.points.push_back(p);
        }
        return bp;
      },
      asmc_test::vector_in(n, lo, hi), asmc_test::vector_in(n, 0.0, 1.0),
      rc::gen::arbitrary<std::uint32_t>());
}

IntervalVector point_box(const Eigen::VectorXd& p) {
  IntervalVector b(p.size());
  for (Eigen::Index i = 0; i < p.size(); ++i) b(i) = Interval(p(i));
  return b;
}

// Checks f (vector-valued, generic) on a box against every point; returns the misses.
template <class F>
int count_misses(const F& f, const BoxAndPoints& bp) {
  const auto enclosure = f(bp.box);
  int misses = 0;
  for (const auto& p : bp.points) {
    const auto value = f(Eigen::VectorXd(p));
    const auto at_point = f(point_box(p));
    for (Eigen::Index j = 0; j < enclosure.size(); ++j) {
      const bool ok = encloses(enclosure(j), value(j)) && encloses(enclosure(j), at_point(j)) &&
                      encloses(at_point(j), value(j));
      if (!ok) {
        if (misses == 0)
          RC_LOG() << "miss: output " << j << " box " << bp.box.transpose() << " point "
                   << p.transpose() << " value " << value(j) << " point enclosure ["
                   << at_point(j).lower() << ", " << at_point(j).upper() << "] box enclosure ["
                   << enclosure(j).lower() << ", " << enclosure(j).upper() << "]\n";
        ++misses;
      }
    }
  }
  return misses;
}

// The gradient enclosure of f over the box (AutoDiff over intervals) against the AutoDiff
// gradient at each point, wherever the enclosure is finite (where it is unbounded the
// verifier drops the mean-value form); returns the misses and counts the finite checks.
template <class F>
int count_gradient_misses(const F& f, const BoxAndPoints& bp, int points, long& finite) {
  const auto enclosure = f(asmc::make_independent(bp.box));
  int misses = 0;
  for (int k = 0; k < points && k < static_cast<int>(bp.points.size()); ++k) {
    const auto at = f(asmc::make_independent(Eigen::VectorXd(bp.points[k])));
    for (Eigen::Index j = 0; j < enclosure.size(); ++j) {
      const auto& G = enclosure(j).derivatives();
      const auto& g = at(j).derivatives();
      for (Eigen::Index i = 0; i < G.size(); ++i) {
        if (!asmc::isfinite(G(i))) continue;
        ++finite;
        const double gi = g.size() ? g(i) : 0.0;
        if (!encloses(G(i), gi)) {
          if (misses == 0)
            RC_LOG() << "gradient miss: output " << j << " direction " << i << " point "
                     << bp.points[k].transpose() << " value " << gi << " enclosure ["
                     << G(i).lower() << ", " << G(i).upper() << "]\n";
          ++misses;
        }
      }
    }
  }
  return misses;
}

// The super-twisting observer-controller law (3.10)-(3.13) on the TSS with Table 1 values
// (ObserverSmcLawTpl, the struct the simulator runs), as functions of (x1_hat, x2_hat, e1,
// e2): lambda (3.13), the injection, k (3.12), u, the observer rates (3.11), V (3.14) and
// W (3.15).
template <class S>
Eigen::Matrix<S, Eigen::Dynamic, 1> observer_laws(const Eigen::Matrix<S, Eigen::Dynamic, 1>& x) {
  asmc::ObserverSmcLawTpl<S> law;
  auto& p = law.params;
  p.c = asmc::VecN<S>::Constant(2, S(1) / S(10));
  p.x1_target = asmc::VecN<S>::Constant(2, S(1) / S(2));
  p.p0 = S(1) / S(5), p.p1 = S(1), p.p2 = S(1), p.alpha = S(200), p.gamma = S(90);
  p.rho = S(1), p.eps = S(1) / S(4), p.e2_plus = S(40), p.L_f = S(20), p.xi_plus = S(10);
  const asmc::TssTpl<S> model(asmc::TssParameters{}.cast<S>());
  const asmc::VecN<S> x1h = x.segment(0, 2), x2h = x.segment(2, 2), e1 = x.segment(4, 2),
                      e2 = x.segment(6, 2);
  asmc::VecZ<S> z(4);
  z << x1h, x2h;
  const auto pt =
      asmc::make_law_point(law, model, asmc::VecN<S>(x1h + e1), asmc::VecN<S>(x2h + e2), z, S(0));
  const S lambda = law.lambda(pt);
  const asmc::VecN<S> inj = asmc::compute_injection(lambda, e1);
  const asmc::VecN<S> u = law.control(pt, law.switching(pt));
  const asmc::VecZ<S> dz = law.rate(pt, law.switching(pt), u);
  const S V = asmc::compute_storage(p, law.sigma(pt), e1, e2);
  Eigen::Matrix<S, Eigen::Dynamic, 1> out(13);
  out << lambda, inj(0), inj(1), law.gain(pt), u(0), u(1), dz(0), dz(1), dz(2), dz(3), V,
      asmc::compute_zone_distance(V, S(3)), e1.norm();
  return out;
}

// Elementary functions, each in the generic form the models use.
template <class S>
Eigen::Matrix<S, Eigen::Dynamic, 1> elementary(const Eigen::Matrix<S, Eigen::Dynamic, 1>& x) {
  using std::abs;
  using std::atan;
  using std::cos;
  using std::exp;
  using std::log;
  using std::pow;
  using std::sin;
  using std::sqrt;
  using std::tanh;
  Eigen::Matrix<S, Eigen::Dynamic, 1> y(9);
  y(0) = sin(x(0) * S(7));
  y(1) = cos(x(1) * S(3) + x(0));
  y(2) = exp(x(0) - x(1));
  y(3) = log(abs(x(1)) + S(1));
  y(4) = sqrt(x(0) * x(0) + x(1) * x(1) + S(1) / S(8));
  y(5) = atan(x(0) / (abs(x(1)) + S(1)));
  y(6) = pow(x(0) - x(1), 3);
  y(7) = tanh(x(1) * S(2));
  y(8) = asmc::sat(x(0)) + asmc::pos(x(1)) + asmc::sign(x(0) - x(1));
  return y;
}

}  // namespace

TEST_CASE("interval self-test: directed rounding is honoured", "[interval][control]") {
  REQUIRE_NOTHROW(asmc::check_interval_rounding());
  const Interval third = Interval(1.0) / Interval(3.0);
  CHECK(third.lower() < third.upper());
  CHECK(third.lower() * 3.0 <= 1.0);
  // Double code after interval work runs in round-to-nearest again.
  volatile double a = 1.0, b = 3.0;
  CHECK(a / b == 1.0 / 3.0);
  const Interval tenth = asmc::interval_from_decimal("0.1");
  CHECK(tenth.lower() < 0.1);
  CHECK(0.1 < tenth.upper());
  CHECK_THROWS_AS(asmc::interval_from_decimal("0.1x"), asmc::InputError);
}

TEST_CASE("interval customization points: set-valued sign and three-valued predicates",
          "[eq2.4][interval][control]") {
  CHECK(asmc::sign(Interval(-2.0, 3.0)).lower() == -1.0);
  CHECK(asmc::sign(Interval(-2.0, 3.0)).upper() == 1.0);
  CHECK(asmc::sign(Interval(0.0)).lower() == -1.0);
  CHECK(asmc::sign(Interval(1e-300, 1.0)).lower() == 1.0);
  CHECK(asmc::is_positive(Interval(-1.0, 1.0)) == asmc::Tri::Unknown);
  CHECK(asmc::is_positive(Interval(0.5, 1.0)) == asmc::Tri::True);
  CHECK(asmc::is_negative(Interval(0.0, 1.0)) == asmc::Tri::False);
  CHECK(asmc::is_less(Interval(0.0, 1.0), Interval(0.5, 2.0)) == asmc::Tri::Unknown);
  CHECK(asmc::is_less(Interval(0.0, 1.0), Interval(1.5, 2.0)) == asmc::Tri::True);
  CHECK(asmc::value_of(Interval(1.0, 3.0)) == 2.0);
  // Raw comparisons of overlapping intervals never throw.
  CHECK_NOTHROW(Interval(0.0, 1.0) < Interval(0.5, 2.0));
  CHECK_FALSE(Interval(0.0, 1.0) < Interval(0.5, 2.0));
  const Interval h = asmc::if_then_else(asmc::Tri::Unknown, Interval(1.0), Interval(3.0));
  CHECK(h.lower() == 1.0);
  CHECK(h.upper() == 3.0);
}

TEST_CASE(
    "interval soundness: elementary functions (sin, cos, exp, log, sqrt, atan, pow, tanh, sat, "
    "pos, sign)",
    "[interval][control]") {
  rc::prop("every point value lies in the box enclosure", [] {
    const auto bp = *box_and_points(2, -4.0, 4.0, 3.0);
    const int misses = count_misses([](const auto& x) { return elementary(x); }, bp);
    RC_ASSERT(misses == 0);
  });
}

TEST_CASE("interval soundness: (2.2) sigma and (2.4)-(2.6) conventional SMC on a linear plant",
          "[eq2.2][eq2.4][eq2.6][interval][control]") {
  rc::prop("every point value lies in the box enclosure", [] {
    const auto bp = *box_and_points(4, -2.0, 2.0, 1.0);
    const auto cl = [](const auto& x) {
      using S = typename std::decay_t<decltype(x)>::Scalar;
      asmc::MatN<S> K(2, 2), B(2, 2), G(2, 2);
      K << S(2), S(1) / S(2), S(0), S(3);
      B << S(1) / S(4), S(0), S(1), S(1);
      G << S(2), S(1), S(-1), S(3);
      const asmc::LinearAffinePlantTpl<S> plant(K, B, G);
      asmc::ConventionalSmcLawTpl<S> p;
      p.c = asmc::VecN<S>::Constant(2, S(3) / S(2));
      p.x1_target = asmc::VecN<S>::Zero(2);
      p.rho = S(1);
      p.gain_mode = asmc::SmcGainMode::Bound;
      p.bound_L = S(2);
      const asmc::VecN<S> x1 = x.head(2), x2 = x.tail(2);
      const S t(0);
      const asmc::VecN<S> u = asmc::compute_conventional_smc(p, x1, x2, plant.drift(x1, x2, t),
                                                             plant.input_matrix(x1, t));
      asmc::SinusoidDisturbance dist;
      dist.argument = asmc::SinusoidArgument::Position;
      const asmc::VecN<S> xi = dist.evaluate(x1, x2, t);
      const asmc::VecN<S> acc = asmc::compute_acceleration(plant, x1, x2, t, u, xi);
      const asmc::VecN<S> sigma = asmc::compute_sigma(x1, x2, p.c, p.x1_target);
      Eigen::Matrix<S, Eigen::Dynamic, 1> out(6);
      out << sigma(0), sigma(1), u(0), u(1), acc(0), acc(1);
      return out;
    };
    const int misses = count_misses(cl, bp);
    RC_ASSERT(misses == 0);
  });
}

TEST_CASE("interval soundness: TSS (4.1)-(4.4) drift f and input matrix g with Table 1 parameters",
          "[eq4.3][interval][control]") {
  rc::prop("every point value lies in the box enclosure", [] {
    const auto bp = *box_and_points(4, -1.5, 1.5, 0.5);
    const auto tss = [](const auto& x) {
      using S = typename std::decay_t<decltype(x)>::Scalar;
      const asmc::TssTpl<S> model(asmc::TssParameters{}.cast<S>());
      const asmc::VecN<S> x1 = x.head(2), x2 = x.tail(2);
      const S t(0);
      const asmc::VecN<S> f = model.drift(x1, x2, t);
      const asmc::MatN<S> g = model.input_matrix(x1, t);
      Eigen::Matrix<S, Eigen::Dynamic, 1> out(6);
      out << f(0), f(1), g(0, 0), g(0, 1), g(1, 0), g(1, 1);
      return out;
    };
    const int misses = count_misses(tss, bp);
    RC_ASSERT(misses == 0);
  });
}

TEST_CASE(
    "interval soundness: (3.11)-(3.15) super-twisting observer laws, values and gradient "
    "enclosures (AutoDiff over intervals)",
    "[eq3.11][eq3.12][eq3.13][eq3.14][eq3.15][interval][control]") {
  long finite_total = 0;
  rc::prop("every point value and gradient lies in the box enclosure", [&] {
    // e1 near 0 and sqrt||e1|| across eps = 1/4 on purpose: the floor of (3.13) and Sign(e1)
    const auto bp = *box_and_points(8, -0.3, 0.3, 0.4, 1500);
    const int misses = count_misses([](const auto& x) { return observer_laws(x); }, bp);
    RC_ASSERT(misses == 0);
    long finite = 0;
    const int gmisses =
        count_gradient_misses([](const auto& x) { return observer_laws(x); }, bp, 200, finite);
    RC_ASSERT(gmisses == 0);
    finite_total += finite;
  });
  // not vacuous: most gradient entries were finite enclosures that had to contain the point's
  CHECK(finite_total > 100000);
}
