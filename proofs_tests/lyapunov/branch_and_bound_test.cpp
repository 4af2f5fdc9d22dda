// SPDX-License-Identifier: GPL-3.0-or-later
// Branch and bound on problems whose answer is known by hand.
#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc/lyapunov/smc_properties.hpp"
#include "asmc_test/rc.hpp"
#include "double_integrator.hpp"

using namespace asmc;
using namespace asmc::lyapunov;

namespace {

using LinearFactory = asmc_test::LinearFactory1;

// Domain (x1, x2, xi, k) of the double integrator with the pure law u = -k sign(sigma).
IntervalVector double_integrator_box(double a, double L, double k) {
  IntervalVector d(4);
  d << Interval(-1.0, 1.0), Interval(-a, a), Interval(-L, L), Interval(k);
  return d;
}

MarginProperty<SmcMargins<LinearFactory>> double_integrator(double c, double a, double L,
                                                            double k) {
  SmcMargins<LinearFactory> f;
  f.n = 1;
  f.claim = SmcClaim::SlidingExistence;
  f.law.c = Eigen::VectorXd::Constant(1, c);
  f.law.x1_target = Eigen::VectorXd::Zero(1);
  f.law.gain_from_bound = false;
  f.law.cancel_known = false;
  f.law.gain_param = 0;
  return MarginProperty<SmcMargins<LinearFactory>>(f, "(2.4) sliding existence, double integrator",
                                                   smc_variable_names(1, {"k"}),
                                                   double_integrator_box(a, L, k), true);
}

// The scalar system x' = -x + x^3 with V = x^2/2: V' = x^2 (x^2 - 1) changes sign at |x| = 1.
struct CubicMargins {
  template <class S>
  void operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v, MarginSet<S>& out) const {
    const S x = v(0);
    out.add(x * (-x + x * x * x), Tri::True, Role::Both);
  }
};

}  // namespace

TEST_CASE("(2.4) sliding existence: the certifying gains of the double integrator are k > c a + L",
          "[eq2.4][eq2.5][lyapunov]") {
  rc::prop("certified above the threshold, refuted below with a counterexample on the right side",
           [] {
             const double c = *asmc_test::in_range(0.5, 3.0);
             const double a = *asmc_test::in_range(0.5, 2.0);
             const double L = *asmc_test::in_range(0.0, 1.0);
             const double delta = *asmc_test::in_range(0.05, 1.0);
             const double threshold = c * a + L;
             BnbSettings s;
             s.max_boxes = 20000;
             s.stop_at_counterexample = true;
             s.keep_leaves = false;
             const auto above = verify(double_integrator(c, a, L, threshold + delta), s);
             RC_ASSERT(above.verdict == Verdict::Certified);
             RC_ASSERT(above.certified_fraction == 1.0);
             const auto below = verify(double_integrator(c, a, L, threshold - delta), s);
             RC_ASSERT(below.verdict == Verdict::Refuted);
             RC_ASSERT(below.counterexample.has_value());
             const Eigen::VectorXd p = below.counterexample->point;
             RC_ASSERT(below.counterexample->rechecked);
             // on the right side: sigma != 0 and s (c x2 + xi) >= k, i.e. the drift beats the gain
             const double sigma = p(1) + c * p(0);
             RC_ASSERT(sigma != 0.0);
             const double s_ = sigma > 0 ? 1.0 : -1.0;
             RC_ASSERT(s_ * (c * p(1) + p(2)) >= p(3));
             RC_ASSERT(p(3) == threshold - delta);
           });
}

TEST_CASE("(2.3) V' of x' = -x + x^3 changes sign at |x| = 1: certified inside, refuted outside",
          "[eq2.3][lyapunov]") {
  rc::prop("b < 1 certified on [1/2, b]; b > 1 refuted with a counterexample in (1, b]", [] {
    const double b = *asmc_test::in_range(0.6, 1.6);
    RC_PRE(std::abs(b - 1.0) > 0.02);
    IntervalVector d(1);
    d << Interval(0.5, b);
    MarginProperty<CubicMargins> prop({}, "cubic", {"x"}, d, true);
    BnbSettings s;
    s.max_boxes = 5000;
    s.keep_leaves = false;
    const auto r = verify(prop, s);
    if (b < 1.0) {
      RC_ASSERT(r.verdict == Verdict::Certified);
    } else {
      RC_ASSERT(r.verdict == Verdict::Refuted);
      RC_ASSERT(r.counterexample->point(0) > 1.0);
      RC_ASSERT(r.counterexample->point(0) <= b);
      RC_ASSERT(r.counterexample->rechecked);
      // the refuted part is (1, b]: its fraction of [1/2, b] is (b - 1)/(b - 1/2), up to the
      // undecided boxes next to x = 1
      const double exact = (b - 1.0) / (b - 0.5);
      RC_ASSERT(r.refuted_fraction <= exact + 1e-12);
      RC_ASSERT(r.refuted_fraction + r.undecided_fraction >= exact - 1e-12);
    }
  });
}

TEST_CASE(
    "(2.6) known-f SMC on a linear plant: the mean-value form certifies where the natural form "
    "cannot",
    "[eq2.6][lyapunov]") {
  // sigma' = C x2 + f - g g^{-1} (f + C x2) - k s + xi: the cancellation is exact for the
  // mean-value form (linear with point coefficients), but the natural extension sees the
  // two copies of f + C x2 as independent and needs many splits.
  SmcMargins<LinearFactory> f;
  f.n = 1;
  f.law.c = Eigen::VectorXd::Constant(1, 2.0);
  f.law.x1_target = Eigen::VectorXd::Zero(1);
  f.law.gain_from_bound = true;
  f.law.cancel_known = true;
  f.law.gain_param = 0;   // rho
  f.law.bound_param = 1;  // L
  f.plant = LinearFactory{3.0, 1.0, 2.0};
  IntervalVector d(5);
  d << Interval(-2.0, 2.0), Interval(-2.0, 2.0), Interval(-1.0, 1.0), Interval(0.5), Interval(1.0);
  MarginProperty<SmcMargins<LinearFactory>> prop(f, "(2.6)", smc_variable_names(1, {"rho", "L"}), d,
                                                 true);
  BnbSettings one;
  one.max_boxes = 1;
  one.form = EnclosureForm::Natural;
  CHECK(verify(prop, one).verdict == Verdict::Undecided);
  one.form = EnclosureForm::MeanValue;
  const auto mv = verify(prop, one);
  CHECK(mv.verdict == Verdict::Certified);
  CHECK(mv.boxes == 1);
  one.form = EnclosureForm::Best;
  CHECK(verify(prop, one).verdict == Verdict::Certified);
  // the natural form gets there too, with splitting
  BnbSettings many;
  many.form = EnclosureForm::Natural;
  many.max_boxes = 200000;
  many.min_width = 1e-4;
  many.keep_leaves = false;
  const auto nat = verify(prop, many);
  CHECK(nat.verdict == Verdict::Certified);
  CHECK(nat.boxes > 100);
}

TEST_CASE(
    "(2.5) Lyapunov decrease V' <= -rho sqrt(2V): certified for k = L + rho, refuted for a smaller "
    "gain",
    "[eq2.5][lyapunov]") {
  auto make = [](double rho_claim, double k) {
    SmcMargins<LinearFactory> f;
    f.n = 1;
    f.claim = SmcClaim::LyapunovDecrease;
    f.law.c = Eigen::VectorXd::Constant(1, 1.0);
    f.law.x1_target = Eigen::VectorXd::Zero(1);
    f.law.gain_from_bound = false;
    f.law.cancel_known = true;
    f.law.gain_param = 0;
    f.law.rate_param = 1;
    f.plant = LinearFactory{1.0, 0.5, 1.0};
    IntervalVector d(5);
    d << Interval(-2.0, 2.0), Interval(-2.0, 2.0), Interval(-1.0, 1.0), Interval(k),
        Interval(rho_claim);
    return MarginProperty<SmcMargins<LinearFactory>>(f, "(2.5)",
                                                     smc_variable_names(1, {"k", "rho"}), d, false);
  };
  BnbSettings s;
  s.max_boxes = 20000;
  s.keep_leaves = false;
  // k = L + rho with L = 1: sigma' = -k s + xi, so s sigma' + rho = -k + s xi + rho <= 0.
  CHECK(verify(make(0.5, 1.5), s).verdict == Verdict::Certified);
  // k = 1.2 < L + rho = 1.5: refuted where xi = s L (the claim fails by up to 0.3 |sigma|)
  const auto r = verify(make(0.5, 1.2), s);
  REQUIRE(r.verdict == Verdict::Refuted);
  const Eigen::VectorXd p = r.counterexample->point;
  const double sigma = p(1) + p(0);
  CHECK(sigma != 0.0);
  CHECK((sigma > 0 ? p(2) : -p(2)) > 0.7);  // s xi > k - rho
  CHECK(r.counterexample->rechecked);
}

TEST_CASE("branch and bound is deterministic whatever the thread count", "[lyapunov]") {
  const auto prop = double_integrator(1.0, 1.0, 0.5, 1.3);
  BnbSettings s;
  s.max_boxes = 3000;
  s.threads = 1;
  const auto a = verify(prop, s);
  s.threads = 2;
  const auto b = verify(prop, s);
  s.threads = 5;
  const auto c = verify(prop, s);
  REQUIRE(a.leaves.size() == b.leaves.size());
  REQUIRE(a.leaves.size() == c.leaves.size());
  CHECK(a.boxes == b.boxes);
  CHECK(a.certified_fraction == b.certified_fraction);
  CHECK(a.refuted_fraction == c.refuted_fraction);
  for (std::size_t i = 0; i < a.leaves.size(); ++i) {
    CHECK(a.leaves[i].verdict == c.leaves[i].verdict);
    CHECK(a.leaves[i].box(1).lower() == c.leaves[i].box(1).lower());
  }
  REQUIRE(a.counterexample.has_value());
  CHECK(a.counterexample->point == c.counterexample->point);
}

TEST_CASE("(2.4) the conventional law is affine in the switching value (the margins' branches)",
          "[eq2.4][lyapunov]") {
  // SmcMargins certifies each sign branch s in {-1, 1}^n and covers sigma_j = 0 (Filippov:
  // s_j a convex combination) because u(s), hence sigma'(s), is affine in s.
  rc::prop("u(a s + (1 - a) s') = a u(s) + (1 - a) u(s')", [] {
    const Eigen::VectorXd x = *asmc_test::vector_in(4, -2.0, 2.0);
    const Eigen::VectorXd s1 = *asmc_test::vector_in(2, -1.0, 1.0);
    const Eigen::VectorXd s2 = *asmc_test::vector_in(2, -1.0, 1.0);
    const double a = *asmc_test::in_range(0.0, 1.0);
    ConventionalSmcLaw p;
    p.c = Eigen::Vector2d(1.5, 0.5);
    p.x1_target = Eigen::Vector2d(0.25, -0.5);
    p.rho = *asmc_test::in_range(0.1, 2.0);
    p.gain_mode = SmcGainMode::Bound;
    p.bound_L = 0.75;
    p.cancel_known = *rc::gen::arbitrary<bool>();
    MatN<double> g(2, 2);
    g << 2, 1, -1, 3;
    const VecN<double> x1 = x.head(2), x2 = x.tail(2);
    const LawPoint<double> pt{x1, x2, {}, 0.0, Eigen::Vector2d(x1(0) * x2(1), -x1(1)), g};
    const VecN<double> mix = p.control(pt, VecN<double>(a * s1 + (1 - a) * s2));
    const VecN<double> split = a * p.control(pt, s1) + (1 - a) * p.control(pt, s2);
    RC_ASSERT((split - mix).norm() <= 1e-12 * (1 + mix.norm()));
  });
}

TEST_CASE(
    "(2.23)-(2.26) regularized SMC sliding existence: k > (eps^2 c a + L (g^2 + eps^2)) / g^2",
    "[eq2.23][eq2.26][lyapunov]") {
  // Double integrator with input gain g: sigma' = e/(g^2+e) c x2 - g^2/(g^2+e) k s + xi,
  // e = eps^2, so s sigma' < 0 on the box |x2| <= a, |xi| <= L exactly when
  // k g^2 > e c a + L (g^2 + e).
  rc::prop("certified above the threshold, refuted below", [] {
    const double gain = *asmc_test::in_range(0.2, 2.0);
    const double eps = *asmc_test::in_range(0.1, 1.0);
    const double c = *asmc_test::in_range(0.5, 2.0);
    const double a = 1.0, L = 0.5;
    const double e = eps * eps;
    const double threshold = (e * c * a + L * (gain * gain + e)) / (gain * gain);
    const double delta = 0.05 * threshold;
    auto make = [&](double k) {
      RegularizedSmcMargins<LinearFactory> f;
      f.n = 1;
      f.c = Eigen::VectorXd::Constant(1, c);
      f.x1_target = Eigen::VectorXd::Zero(1);
      f.plant = LinearFactory{0.0, 0.0, gain};
      IntervalVector d(5);
      d << Interval(-1.0, 1.0), Interval(-a, a), Interval(-L, L), Interval(k), Interval(eps);
      return MarginProperty<RegularizedSmcMargins<LinearFactory>>(
          f, "(2.23)", smc_variable_names(1, {"k", "eps"}), d, true);
    };
    BnbSettings s;
    s.max_boxes = 20000;
    s.stop_at_counterexample = true;
    s.keep_leaves = false;
    const auto above = verify(make(threshold + delta), s);
    RC_ASSERT(above.verdict == Verdict::Certified);
    const auto below = verify(make(threshold - delta), s);
    RC_ASSERT(below.verdict == Verdict::Refuted);
    RC_ASSERT(below.counterexample->rechecked);
    const Eigen::VectorXd p = below.counterexample->point;
    const double sg = p(1) + c * p(0) > 0 ? 1.0 : -1.0;
    // on the right side: the unregularized part of the drift plus xi beats the shrunk gain
    RC_ASSERT(sg * (e * c * p(1) + (gain * gain + e) * p(2)) >= gain * gain * p(3) * (1 - 1e-9));
  });
}

TEST_CASE("branch and bound: the fractions of the domain lie in [0, 1] and sum to 1",
          "[lyapunov]") {
  // each fraction is a sum of box volumes rounded one by one: thousands of them can add up to
  // a hair above 1 (1.0000000000000029 was seen), which no fraction of a domain can be
  rc::prop("any domain, budget and stop rule", [] {
    const double lo = *asmc_test::in_range(-3.0, 0.9), width = *asmc_test::in_range(0.01, 4.0);
    IntervalVector d(1);
    d << Interval(lo, lo + width);
    MarginProperty<CubicMargins> prop({}, "cubic", {"x"}, d, true);
    BnbSettings s;
    s.max_boxes = *rc::gen::inRange(1, 3000);
    s.min_width = *asmc_test::in_range(1e-9, 1e-2);
    s.stop_at_counterexample = *rc::gen::arbitrary<bool>();
    s.keep_leaves = false;
    const auto r = verify(prop, s);
    for (double f : {r.certified_fraction, r.refuted_fraction, r.undecided_fraction}) {
      RC_ASSERT(f >= 0.0);
      RC_ASSERT(f <= 1.0);
    }
    RC_ASSERT(std::abs(r.certified_fraction + r.refuted_fraction + r.undecided_fraction - 1) <
              1e-12);
  });
}
