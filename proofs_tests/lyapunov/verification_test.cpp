// SPDX-License-Identifier: GPL-3.0-or-later
// A whole verification problem built from asmc/lyapunov/verification.hpp's config (no TOML)
// and certified, on problems whose answer is derived by hand.
#include "asmc/lyapunov/verification.hpp"

#include <stdexcept>

#include "asmc_test/rc.hpp"
#include "double_integrator.hpp"

using namespace asmc;
using namespace asmc::lyapunov;
using asmc_test::box1;
using asmc_test::double_integrator;

namespace {

/// An SMC problem on the double integrator, at most 20000 boxes.
VerificationConfig on_double_integrator(const SmcProblemConfig& smc) {
  VerificationConfig config;
  config.problem = smc;
  config.plant = double_integrator();
  config.settings.max_boxes = 20000;
  return config;
}

/// The pure SMC with the known part cancelled, u = -(k sign(sigma) + c x2), sigma = x2 + c x1:
/// sigma' = -k sign(sigma) + xi, so sigma sigma' < 0 off sigma = 0 for every |xi| <= L iff k > L.
VerificationConfig pure_smc(double k, double L) {
  SmcProblemConfig smc;
  smc.name = "pure SMC on the double integrator";
  smc.c = Eigen::VectorXd::Constant(1, 2.0);
  smc.x1_target = Eigen::VectorXd::Zero(1);
  smc.gain_from_bound = false;
  smc.cancel_known = true;
  smc.k = Interval(k);
  smc.x1 = box1(-1, 1);
  smc.x2 = box1(-3, 3);
  smc.xi = box1(-L, L);
  VerificationConfig config = on_double_integrator(smc);
  config.settings.stop_at_counterexample = true;
  return config;
}

/// k = L + rho = 0.8 (gain from the bound) against |xi| <= 0.1 < L: V' = sigma sigma' <=
/// -(k - 0.1)|sigma| < -rho |sigma| = -rho sqrt(2V) off sigma = 0 (strictly: the claim holds
/// with a margin), so from sigma(0) = x2 + c x1 = 0.5 (x1 = 0.5, x2 = 0, c = 1) sigma reaches
/// 0 within |sigma(0)| / rho = 0.5 / 0.5 = 1 s.
VerificationConfig reaching(double t_max) {
  SmcProblemConfig smc;
  smc.name = "reaching time";
  smc.claim = SmcClaim::LyapunovDecrease;
  smc.c = Eigen::VectorXd::Constant(1, 1.0);
  smc.x1_target = Eigen::VectorXd::Zero(1);
  smc.gain_from_bound = true;
  smc.rho = Interval(0.5);
  smc.L = Interval(0.3);
  smc.x1 = box1(-1, 1);
  smc.x2 = box1(-1, 1);
  smc.xi = box1(-0.1, 0.1);
  VerificationConfig config = on_double_integrator(smc);
  config.reaching = ReachingConfig{box1(0.5, 0.5), box1(0, 0), t_max};
  return config;
}

}  // namespace

TEST_CASE("(2.4) a pure SMC built from a VerificationConfig is certified iff k > L",
          "[eq2.4][lyapunov]") {
  rc::prop("certified above the disturbance bound, refuted with a re-checked point below", [] {
    const double L = *asmc_test::in_range(0.1, 2.0);
    const double delta = *asmc_test::in_range(0.05, 0.5);
    const VerificationOutcome above = certify(build_verification(pure_smc(L + delta, L)));
    RC_ASSERT(above.verdict == Verdict::Certified);
    RC_ASSERT(above.reason.empty());
    RC_ASSERT(above.run.result.certified_fraction == 1.0);
    const VerificationProblem problem = build_verification(pure_smc(L - delta, L));
    const VerificationOutcome below = certify(problem);
    RC_ASSERT(below.verdict == Verdict::Refuted);
    RC_ASSERT(below.run.result.counterexample.has_value());
    RC_ASSERT(below.run.result.counterexample->rechecked);
    RC_ASSERT(problem.property().domain().size() == 4);  // x1, x2, xi, k
  });
}

TEST_CASE("(2.5) the reaching-time bound of a built problem decides against t_max",
          "[eq2.5][lyapunov]") {
  const VerificationProblem within = build_verification(reaching(2.0));
  CHECK(within.equations == "(2.5)");
  const VerificationOutcome ok = certify(within, CertifyOptions{1, false, false, {}, {}});
  REQUIRE(ok.verdict == Verdict::Certified);
  REQUIRE(ok.reaching.has_value());
  CHECK(ok.reaching->upper >= 1.0);
  CHECK(ok.reaching->upper <= 1.0 + 1e-9);
  CHECK(ok.within_t_max);
  CHECK(ok.settings.threads == 1);
  CHECK(ok.settings.keep_leaves);
  // 1 s > t_max = 0.5 s: an upper bound beyond t_max proves nothing, so undecided
  const VerificationOutcome late = certify(build_verification(reaching(0.5)));
  CHECK(late.run.result.verdict == Verdict::Certified);
  CHECK(late.verdict == Verdict::Undecided);
  CHECK_FALSE(late.within_t_max);
  CHECK(late.reason.find("exceeds t_max = 0.5 s") != std::string::npos);
}

TEST_CASE("a reaching-time premise needs an SMC decrease problem and an initial box inside",
          "[lyapunov]") {
  VerificationConfig outside = reaching(2.0);
  outside.reaching->x1_0 = box1(0.5, 1.5);
  CHECK_THROWS_AS(build_verification(outside), std::invalid_argument);
  VerificationConfig sliding = pure_smc(1.0, 0.5);
  sliding.reaching = ReachingConfig{box1(0, 0), box1(0, 0), -1};
  CHECK_THROWS_AS(build_verification(sliding), std::invalid_argument);
}

TEST_CASE("a formula problem built from its config: x^2 < 2 on [-1, 1] holds, x^2 < 1/2 not",
          "[lyapunov][formula]") {
  const auto formula = [](const std::string& margin) {
    FormulaProblemConfig f;
    f.name = "square";
    f.variables = {"x"};
    f.box = box1(-1, 1);
    f.claims = {{margin, ""}};
    VerificationConfig config;
    config.problem = f;
    return build_verification(config);
  };
  const VerificationProblem holds = formula("x^2 - 2");
  CHECK(holds.equations == "user formulas");
  CHECK(certify(holds).verdict == Verdict::Certified);
  const VerificationOutcome fails = certify(formula("x^2 - 1/2"));
  REQUIRE(fails.verdict == Verdict::Refuted);
  REQUIRE(fails.run.result.counterexample.has_value());
  const double x = fails.run.result.counterexample->point(0);
  CHECK(x * x >= 0.5);  // the counterexample violates the claim
}

TEST_CASE("a domain point read as the closed loop it stands for: state, disturbance, gains",
          "[lyapunov]") {
  // pure_smc: x1, x2, xi, then k (gain = "fixed")
  const VerificationProblem fixed = build_verification(pure_smc(1.0, 0.5));
  const SmcLayout a = smc_layout(std::get<SmcProblem>(fixed.built));
  const SmcPoint p = a.point((Eigen::VectorXd(4) << 0.1, 0.2, 0.3, 1.5).finished());
  CHECK(p.x1(0) == 0.1);
  CHECK(p.x2(0) == 0.2);
  CHECK(p.xi(0) == 0.3);
  CHECK(p.k == 1.5);
  CHECK_FALSE(p.mass.has_value());
  // reaching: k = L + rho, the parameters rho then L
  const VerificationProblem bound = build_verification(reaching(2.0));
  REQUIRE(bound.property().variables().size() == 5);
  const SmcPoint q = smc_layout(std::get<SmcProblem>(bound.built))
                         .point((Eigen::VectorXd(5) << 0, 0, 0, 0.5, 0.3).finished());
  CHECK(q.rho == 0.5);
  CHECK(q.L == 0.3);
  // observer: x_hat, e and xi; the true state is x_hat + e
  const ObserverPoint o =
      observer_point((Eigen::VectorXd(5) << 1.0, 2.0, 0.25, -0.5, 0.125).finished());
  CHECK(o.x1(0) == 1.25);
  CHECK(o.x2(0) == 1.5);
  CHECK(o.x1_hat(0) == 1.0);
  CHECK(o.x2_hat(0) == 2.0);
  CHECK(o.xi(0) == 0.125);
}

TEST_CASE("(2.4) the problem of the law that runs: a ConventionalSmcLaw's gains as points",
          "[eq2.4][lyapunov]") {
  ConventionalSmcLaw law;
  law.c = Eigen::VectorXd::Constant(1, 2.0);
  law.x1_target = Eigen::VectorXd::Zero(1);
  law.gain_mode = SmcGainMode::Fixed;
  law.k = 0.75;
  law.cancel_known = true;
  const SmcProblemConfig from_law = smc_problem_config(law, SmcClaim::SlidingExistence);
  CHECK_FALSE(from_law.gain_from_bound);
  CHECK(from_law.k.lower() == 0.75);
  CHECK(from_law.k.upper() == 0.75);
  // the pure SMC's answer, sliding exists iff k > L, on pure_smc's box with the law's gains
  for (const double L : {0.5, 1.0}) {
    VerificationConfig config = pure_smc(0.0, L);
    auto& smc = std::get<SmcProblemConfig>(config.problem);
    const SmcProblemConfig box = smc;
    smc = from_law;
    smc.x1 = box.x1;
    smc.x2 = box.x2;
    smc.xi = box.xi;
    CHECK(certify(build_verification(config)).verdict ==
          (L < 0.75 ? Verdict::Certified : Verdict::Refuted));
  }
  law.gain_mode = SmcGainMode::StateNorm;
  CHECK_THROWS_AS(smc_problem_config(law, SmcClaim::SlidingExistence), std::invalid_argument);
}
