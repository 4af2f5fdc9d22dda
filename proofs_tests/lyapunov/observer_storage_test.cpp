// SPDX-License-Identifier: GPL-3.0-or-later
// Property 5 of issue 6: theorem 3.2.1's storage function (3.14) decreases at rate gamma
// sqrt(V) outside the mu-zone (3.19)-(3.27), under the adaptive gains (3.12)-(3.13).
#include "asmc/lyapunov/observer_storage.hpp"
#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc_test/rc.hpp"

using namespace asmc;
using namespace asmc::lyapunov;

namespace {

struct DoubleIntegrator {  // x2' = u + xi: f = 0, so L_f = 0 is exact
  template <class S>
  LinearAffinePlantTpl<S> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    MatN<S> z = MatN<S>::Zero(1, 1), g(1, 1);
    g(0, 0) = S(1);
    return LinearAffinePlantTpl<S>(z, z, g);
  }
};

SuperTwistingParams<double> small_zone() {
  SuperTwistingParams<double> p;
  p.c = Eigen::VectorXd::Constant(1, 1.0);
  p.x1_target = Eigen::VectorXd::Zero(1);
  p.p0 = p.p1 = p.p2 = 1.0;
  p.alpha = 1.0;
  p.gamma = 2.0;
  p.rho = std::sqrt(0.5) * (1 + 1e-9);  // rho >= sqrt(p0/2)
  p.eps = 0.1;
  p.e2_plus = 0.1;
  p.L_f = 0.0;
  p.xi_plus = 0.1;
  return p;
}

MarginProperty<ObserverStorageMargins<DoubleIntegrator>> problem(double claim_gamma) {
  ObserverStorageMargins<DoubleIntegrator> f;
  f.n = 1;
  f.law.params = small_zone();
  f.mu = f.law.mu_zone();
  f.claim_gamma = claim_gamma;
  IntervalVector d(5);
  d << Interval(-1.0, 1.0), Interval(-1.0, 1.0), Interval(-1.0, 1.0), Interval(-0.1, 0.1),
      Interval(-0.1, 0.1);
  return {f, "(3.14)", {"x1_hat", "x2_hat", "e1", "e2", "xi"}, d, false};
}

}  // namespace

TEST_CASE("(3.19)-(3.27) mu-zone radius: Table 1 gives mu = 24623 (sqrt(V) units)",
          "[eq3.17][eq3.27][lyapunov]") {
  // By hand from the re-derived eta0, eta1 (docs/errata/control.md 12-13), Table 1:
  // eta1 = 90 sqrt(1/2) + (1 + sqrt(40)) 40, eta0 = 40 (200 sqrt 2 + 10 sqrt 2 + sqrt(40) 40)
  // + 90 sqrt(1/2) 40, mu = eta0 + sqrt(1/2) 40 + (4/27)(eta1 + sqrt(1/2)).
  SuperTwistingParams<double> p;
  p.p0 = 0.2, p.p1 = 1, p.p2 = 1, p.alpha = 200, p.gamma = 90, p.eps = 1, p.e2_plus = 40;
  p.L_f = 20, p.xi_plus = 10;
  const double h = std::sqrt(0.5), eta1 = 90 * h + (1 + std::sqrt(40.0)) * 40,
               eta0 = 40 * (200 * std::sqrt(2.0) + 10 * std::sqrt(2.0) + std::sqrt(40.0) * 40) +
                      90 * h * 40;
  CHECK(compute_mu_zone(p, 2) == Approx(eta0 + h * 40 + 4.0 / 27.0 * (eta1 + h)));
  CHECK(compute_mu_zone(p, 2) > 24000);
}

TEST_CASE("(3.14) storage function outside the mu-zone: no counterexample, a part certified",
          "[eq3.14][eq3.27][lyapunov]") {
  // By hand (f = 0, g = 1, p0 = p1 = p2 = 1): V' <= -2.12 (|sigma| + |e1|) + 0.11, and outside
  // the zone |sigma| + |e1| >= 0.455, so V' <= -gamma sqrt(V) holds with a margin of about
  // 0.2. The natural interval form (the laws do not yet compile on AutoDiff over intervals,
  // so no mean-value form) certifies only part of the box within the budget: the test pins
  // that nothing is refuted and that the certified part does not shrink.
  BnbSettings s;
  s.max_boxes = 20000;
  const auto r = verify(problem(2.0), s);
  INFO("certified " << r.certified_fraction << " undecided " << r.undecided_fraction << " boxes "
                    << r.boxes);
  CHECK(!r.counterexample);
  CHECK(r.refuted_fraction == 0.0);
  CHECK(r.certified_fraction > 0.2);
}

TEST_CASE("(3.14) a rate the theorem does not give (10 gamma) is refuted outside the zone",
          "[eq3.14][lyapunov]") {
  BnbSettings s;
  s.max_boxes = 20000;
  s.stop_at_counterexample = true;
  const auto prop = problem(20.0);
  const auto r = verify(prop, s);
  REQUIRE(r.verdict == Verdict::Refuted);
  REQUIRE(r.counterexample);
  CHECK(r.counterexample->rechecked);
  // the counterexample lies outside the zone: sqrt(V) > mu
  const double V = prop.functor().storage(Eigen::VectorXd(r.counterexample->point));
  CHECK(std::sqrt(V) > compute_mu_zone(small_zone(), 1));
}
