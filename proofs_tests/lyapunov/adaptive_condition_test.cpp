// SPDX-License-Identifier: GPL-3.0-or-later
// The adaptive law's condition of section 2.3.2 (issue 6's "(2.13)"):
// gamma0 > k_plus h_der_plus / (varrho mu^2), on problems whose boundary is known by hand.
#include "asmc/lyapunov/adaptive_condition.hpp"
#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc/model/tss.txx"
// after tss.txx: TssTpl for Interval and AutoDiff over Interval
#include "asmc/model/tss.hxx"
#include "asmc_test/rc.hpp"

using namespace asmc;
using namespace asmc::lyapunov;

namespace {

struct Linear1 {
  double K = 0, B = 0;
  template <class S>
  LinearAffinePlantTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    MatN<S> k(1, 1), b(1, 1), g(1, 1);
    k(0, 0) = S(K);
    b(0, 0) = S(B);
    g(0, 0) = S(1);
    return LinearAffinePlantTpl<S>(k, b, g);
  }
};

struct TssFactory {
  template <class S>
  TssTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    return TssTpl<S>(TssParameters().template cast<S>());
  }
};

// x2 in [-a, a]; everything else a point: x1 = 0, xi = 0, xi' = 0.
MarginProperty<AdaptiveConditionMargins<Linear1>> scalar_problem(double c, double a, double k_plus,
                                                                 double varrho, double mu,
                                                                 double gamma0) {
  AdaptiveConditionMargins<Linear1> f;
  f.n = 1;
  f.c = Eigen::VectorXd::Constant(1, c);
  f.k_max = Eigen::VectorXd::Constant(1, k_plus);
  f.cancel_known = false;
  IntervalVector d(7);
  d << Interval(0.0), Interval(-a, a), Interval(0.0), Interval(0.0), Interval(gamma0), Interval(mu),
      Interval(varrho);
  return {f, "(2.13)", adaptive_condition_variable_names(1), d, true};
}

}  // namespace

TEST_CASE("(2.13) h' along sliding of x2' = -K x1 - B x2 + u + xi is -(K + c (c - B)) x2 + xi'",
          "[eq2.13][lyapunov]") {
  rc::prop("closed form, in double and enclosed by intervals", [] {
    const double K = *asmc_test::in_range(-3.0, 3.0), B = *asmc_test::in_range(-3.0, 3.0),
                 c = *asmc_test::in_range(0.1, 4.0);
    AdaptiveConditionMargins<Linear1> f;
    f.n = 1;
    f.c = Eigen::VectorXd::Constant(1, c);
    f.k_max = Eigen::VectorXd::Constant(1, 1.0);
    f.cancel_known = false;
    f.plant = Linear1{K, B};
    Eigen::VectorXd v(7);
    v << *asmc_test::in_range(-2.0, 2.0), *asmc_test::in_range(-2.0, 2.0),
        *asmc_test::in_range(-1.0, 1.0), *asmc_test::in_range(-5.0, 5.0), 1.0, 1.0, 0.5;
    const double expected = -(K + c * (c - B)) * v(1) + v(3);
    const double got = f.h_rate(v)(0);
    RC_ASSERT(std::abs(got - expected) <= 1e-12 * (1 + std::abs(expected)));
    const Interval enc = f.h_rate(IntervalVector(point_box(v)))(0);
    RC_ASSERT(enc.lower() <= got);
    RC_ASSERT(got <= enc.upper());
  });
}

TEST_CASE("(2.13) TSS h' along sliding equals the finite difference of h along (x2, -C x2)",
          "[eq2.13][lyapunov][tss]") {
  rc::prop("central difference agrees", [] {
    AdaptiveConditionMargins<TssFactory> f;
    f.n = 2;
    f.c = Eigen::Vector2d(*asmc_test::in_range(0.1, 6.0), *asmc_test::in_range(0.1, 6.0));
    f.k_max = Eigen::Vector2d(1, 1);
    f.cancel_known = false;
    Eigen::VectorXd v(11);
    for (int i = 0; i < 8; ++i) v(i) = *asmc_test::in_range(-1.0, 1.0);
    v(0) += 5.0;
    v.tail(3) << 1.0, 1.0, 0.5;
    const double step = 1e-6;
    Eigen::VectorXd dir = Eigen::VectorXd::Zero(11);
    dir.segment(0, 2) = v.segment(2, 2);
    dir.segment(2, 2) = -f.c.cwiseProduct(v.segment(2, 2));
    dir.segment(4, 2) = v.segment(6, 2);  // xi' moves xi
    const Eigen::VectorXd vp = v + step * dir, vm = v - step * dir;
    const Eigen::VectorXd fd = (f.h(vp) - f.h(vm)) / (2 * step);
    const Eigen::VectorXd ad = f.h_rate(v);
    RC_ASSERT((fd - ad).norm() <= 1e-5 * (1 + ad.norm()));
  });
}

TEST_CASE("(2.13) adaptive gain condition: certified iff gamma0 > k_plus c^2 a / (varrho mu^2)",
          "[eq2.13][lyapunov]") {
  // h = c x2 + xi (nothing cancelled, K = B = 0, xi' = 0): h' = -c^2 x2 on the sliding motion,
  // so h_der_plus over |x2| <= a is c^2 a and the condition's boundary is known in closed form.
  rc::prop("certified 10% above the boundary, refuted 10% below with |x2| >= 0.9 a", [] {
    const double c = *asmc_test::in_range(0.5, 3.0), a = *asmc_test::in_range(0.2, 2.0),
                 varrho = *asmc_test::in_range(0.3, 0.95), mu = *asmc_test::in_range(0.2, 1.0),
                 k_plus = mu + *asmc_test::in_range(0.0, 4.0);
    const double boundary = k_plus * c * c * a / (varrho * mu * mu);
    BnbSettings s;
    s.threads = 1;
    s.max_boxes = 2000;
    s.stop_at_counterexample = true;
    const auto above = verify(scalar_problem(c, a, k_plus, varrho, mu, 1.1 * boundary), s);
    RC_ASSERT(above.verdict == Verdict::Certified);
    const auto below = verify(scalar_problem(c, a, k_plus, varrho, mu, 0.9 * boundary), s);
    RC_ASSERT(below.verdict == Verdict::Refuted);
    RC_ASSERT(below.counterexample.has_value());
    RC_ASSERT(below.counterexample->rechecked);
    RC_ASSERT(std::abs(below.counterexample->point(1)) >= 0.9 * a * (1 - 1e-12));
  });
}

TEST_CASE("(2.13) study 5.1.1.1 parameters violate the condition: gamma0 = 3 against 65789",
          "[eq2.13][lyapunov][tss]") {
  // Known part cancelled: h = xi, h' = xi', |xi_1'| <= 10 (xi = sin(10 t)), k1+ = 10,
  // varrho = 0.95, mu = 0.04: the condition needs gamma0 > 10 * 10 / (0.95 * 0.0016).
  AdaptiveConditionMargins<TssFactory> f;
  f.n = 2;
  f.c = Eigen::Vector2d(1, 1);
  f.k_max = Eigen::Vector2d(10, 1);
  IntervalVector d(11);
  auto domain = [&](double gamma0) {
    d << Interval(4.5, 5.5), Interval(-0.5, 0.5), Interval(-1.0, 1.0), Interval(-1.0, 1.0),
        Interval(-1.0, 1.0), Interval(-1.0, 1.0), Interval(-10.0, 10.0), Interval(-10.0, 10.0),
        Interval(gamma0), Interval(0.04), Interval(0.95);
    return d;
  };
  const double needed = 10.0 * 10.0 / (0.95 * 0.04 * 0.04);
  BnbSettings s;
  s.max_boxes = 5000;
  s.stop_at_counterexample = true;
  const auto seed =
      verify(MarginProperty<AdaptiveConditionMargins<TssFactory>>(
                 f, "(2.13)", adaptive_condition_variable_names(2), domain(3.0), true),
             s);
  REQUIRE(seed.verdict == Verdict::Refuted);
  REQUIRE(seed.counterexample);
  const Eigen::VectorXd& x = seed.counterexample->point;
  // the counterexample's own rate asks for more than gamma0 = 3
  CHECK(std::max(10 * std::abs(x(6)), std::abs(x(7))) / (0.95 * 0.04 * 0.04) >= 3.0);
  Tri exact = Tri::False;
  const auto enc = f.required(IntervalVector(domain(3.0)), &exact);
  CHECK(enc[0].upper() == Approx(needed).epsilon(1e-12));
  CHECK(enc[0].lower() == 0.0);
  const auto fixed =
      verify(MarginProperty<AdaptiveConditionMargins<TssFactory>>(
                 f, "(2.13)", adaptive_condition_variable_names(2), domain(1.01 * needed), true),
             s);
  CHECK(fixed.verdict == Verdict::Certified);
}
