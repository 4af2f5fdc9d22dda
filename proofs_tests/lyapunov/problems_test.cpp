// SPDX-License-Identifier: GPL-3.0-or-later
// The problem builders of asmc/lyapunov/problems.hpp (the problems `asmc verify` runs) on
// configurations whose answer is known by hand.
#include "asmc/lyapunov/problems.hpp"

#include "asmc_test/rc.hpp"
#include "double_integrator.hpp"

using namespace asmc;
using namespace asmc::lyapunov;
using asmc_test::box1;
using asmc_test::double_integrator;

namespace {

/// The conventional law u = -k sign(sigma), sigma = x2 + c x1, on |x1| <= 1, |x2| <= a.
SmcProblemConfig fixed_gain(double c, double a, double L, double k) {
  SmcProblemConfig cfg;
  cfg.name = "double integrator";
  cfg.c = Eigen::VectorXd::Constant(1, c);
  cfg.x1_target = Eigen::VectorXd::Zero(1);
  cfg.gain_from_bound = false;
  cfg.cancel_known = false;
  cfg.k = Interval(k);
  cfg.x1 = box1(-1, 1);
  cfg.x2 = box1(-a, a);
  cfg.xi = box1(-L, L);
  return cfg;
}

}  // namespace

TEST_CASE("(2.4) the built double-integrator problem is certified for k > c a + L, refuted below",
          "[eq2.4][lyapunov]") {
  rc::prop("the threshold of the hand derivation separates the verdicts", [] {
    const double c = *asmc_test::in_range(0.5, 3.0);
    const double a = *asmc_test::in_range(0.5, 2.0);
    const double L = *asmc_test::in_range(0.0, 1.0);
    const double delta = *asmc_test::in_range(0.05, 1.0);
    const double threshold = c * a + L;
    BnbSettings s;
    s.max_boxes = 20000;
    s.stop_at_counterexample = true;
    s.keep_leaves = false;
    const SmcProblem above =
        build_smc_problem(fixed_gain(c, a, L, threshold + delta), double_integrator());
    RC_ASSERT(verify(*above.property, s).verdict == Verdict::Certified);
    const SmcProblem below =
        build_smc_problem(fixed_gain(c, a, L, threshold - delta), double_integrator());
    const BnbResult r = verify(*below.property, s);
    RC_ASSERT(r.verdict == Verdict::Refuted);
    RC_ASSERT(r.counterexample.has_value());
    RC_ASSERT(r.counterexample->point(3) == threshold - delta);  // k, after x1, x2, xi
  });
}

TEST_CASE("(2.4) a bound gain k = L + rho: the default disturbance box is [-L, L]",
          "[eq2.4][lyapunov]") {
  SmcProblemConfig cfg = fixed_gain(1.0, 1.0, 0.0, 1.0);
  cfg.gain_from_bound = true;
  cfg.rho = Interval(0.5);
  cfg.L = Interval(0.2, 0.3);
  cfg.xi.reset();
  const SmcProblem p = build_smc_problem(cfg, double_integrator());
  const IntervalVector d = p.property->domain();
  REQUIRE(d.size() == 5);  // x1, x2, xi, rho, L
  CHECK(d(2).lower() == -0.3);
  CHECK(d(2).upper() == 0.3);
  CHECK(p.law.gain_param == 0);
  CHECK(p.law.bound_param == 1);
  CHECK(p.rate.lower() == 0.5);  // no claimed rate: the law's rho
  CHECK(p.equations == "(2.4)-(2.6)");
  CHECK(!p.sigma_min);
}

TEST_CASE("(2.3) a Lyapunov-decrease problem appends the claimed rate and reports it",
          "[eq2.3][eq2.5][lyapunov]") {
  SmcProblemConfig cfg = fixed_gain(1.0, 0.5, 0.1, 2.0);
  cfg.claim = SmcClaim::LyapunovDecrease;
  cfg.rate = Interval(0.25);
  const SmcProblem p = build_smc_problem(cfg, double_integrator());
  REQUIRE(p.property->domain().size() == 5);  // x1, x2, xi, k, rate
  CHECK(p.law.rate_param == 1);
  CHECK(p.rate.upper() == 0.25);
  CHECK(p.equations == "(2.3)-(2.5)");
  CHECK(!p.property->strict());
}

TEST_CASE("(2.23) the regularized law's problem: k and eps after the state", "[eq2.23][lyapunov]") {
  SmcProblemConfig cfg = fixed_gain(1.0, 0.5, 0.1, 2.0);
  cfg.regularized = true;
  cfg.eps = Interval(0.0, 0.01);
  const SmcProblem closed = build_smc_problem(cfg, double_integrator());
  CHECK(closed.equations == "(2.23)-(2.26)");
  CHECK(closed.property->domain()(4).upper() == 0.01);
  CHECK(!closed.sigma_min);
  cfg.sigma_min = true;
  const SmcProblem bounded = build_smc_problem(cfg, double_integrator());
  CHECK(bounded.sigma_min);
  CHECK(bounded.eps_param == 1);
  cfg.claim = SmcClaim::LyapunovDecrease;
  cfg.sigma_min = false;
  CHECK_THROWS_AS(build_smc_problem(cfg, double_integrator()), std::invalid_argument);
}

TEST_CASE("the adaptive and observer problems name their variables by the plant's coordinates",
          "[lyapunov]") {
  const ProblemPlant tss = TssParameters{};
  CHECK(plant_dof(tss) == 2);
  const IntervalVector b = IntervalVector::Constant(2, Interval(-0.1, 0.1));
  AdaptiveProblemConfig a;
  a.c = Eigen::VectorXd::Ones(2);
  a.gamma0 = Interval(1.0);
  a.k_min = Interval(0.1);
  a.varrho = Interval(0.5);
  a.k_max = Eigen::VectorXd::Constant(2, 5.0);
  a.x1 = a.x2 = b;
  const AdaptiveProblem ap = build_adaptive_problem(a, tss);
  CHECK(ap.property->domain().size() == 4 * 2 + 3);
  CHECK(ap.property->domain()(4).upper() == 0.0);  // xi defaults to 0
  ObserverProblemConfig o;
  o.law.c = Eigen::VectorXd::Ones(2);
  o.law.x1_target = Eigen::VectorXd::Zero(2);
  o.law.p0 = o.law.p1 = o.law.p2 = o.law.alpha = o.law.rho = o.law.L_f = 1;
  o.law.gamma = 2;
  o.law.eps = 0.1;
  o.law.e2_plus = o.law.xi_plus = 0.5;
  o.rate = 1;
  o.x1_hat = o.x2_hat = o.e1 = o.e2 = b;
  const ObserverProblem op = build_observer_problem(o, tss);
  CHECK(op.mu == compute_mu_zone(o.law, 2));
  REQUIRE(op.property->variables().size() == 10);
  CHECK(op.property->variables()[0] == "x1_hat_alpha");
  CHECK(op.property->variables()[9] == "xi_beta");
  CHECK_THROWS_AS(build_observer_problem(o, HexapodParameters{}), std::invalid_argument);
}

TEST_CASE("sup_norm is the norm of a box's farthest corner", "[lyapunov]") {
  IntervalVector b(2);
  b << Interval(-3.0, 1.0), Interval(2.0, 4.0);
  CHECK(sup_norm(b) == 5.0);
}
