// SPDX-License-Identifier: GPL-3.0-or-later
// The super-twisting observer (3.11) with the adaptive lambda of (3.13), alone (no controller),
// fed y = x1 of a known smooth trajectory with the known input u = 0: x1 = a sin(w t + phi),
// x2 = a w cos(w t + phi). The observer's model is the double integrator (f = 0, g u = 0), so
// x1'' = -a w^2 sin(w t + phi) is the unknown term xi of the e2-equation, |xi_i| <= a_i w^2.
// Super-twisting theory: with alpha above that bound the error (e1, e2) reaches 0 in finite
// time; integrated by explicit Euler at step h (what sampled mode does) it reaches a set of size
// e1 = O((lambda h)^2), e2 = O(lambda h) instead (docs/control.md, "The observer alone").
#include <cmath>

#include "asmc/control/super_twisting.hpp"
#include "asmc_test/rc.hpp"

using asmc_test::in_range;
using asmc_test::vector_in;

namespace {

struct Sinusoid {
  Eigen::VectorXd a, phi;
  double w;
  asmc::VecN<double> x1(double t) const {
    return a.cwiseProduct((phi.array() + w * t).sin().matrix());
  }
  asmc::VecN<double> x2(double t) const {
    return w * a.cwiseProduct((phi.array() + w * t).cos().matrix());
  }
};

struct ErrorTrace {
  std::vector<double> t, e1, e2;  // ||e1||, ||e2|| at each step
};

/// Explicit Euler of (3.11) with lambda of (3.13), step h, y = x1(t_k) exactly.
ErrorTrace run_observer(const asmc::SuperTwistingParams<double>& p, const Sinusoid& s,
                        asmc::VecN<double> x1h, asmc::VecN<double> x2h, double t_end, double h) {
  const auto n = x1h.size();
  const asmc::VecN<double> zero = asmc::VecN<double>::Zero(n);
  ErrorTrace tr;
  const long steps = std::lround(t_end / h);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * h;
    const asmc::VecN<double> e1 = s.x1(t) - x1h;
    tr.t.push_back(t);
    tr.e1.push_back(e1.norm());
    tr.e2.push_back((s.x2(t) - x2h).norm());
    const double lambda = asmc::compute_observer_lambda(p, e1);
    asmc::VecN<double> d1, d2;
    asmc::compute_observer_rate<double>(p, x2h, zero, zero, e1, lambda, d1, d2);
    x1h += h * d1;
    x2h += h * d2;
  }
  return tr;
}

/// First time after which ||e1|| <= tol1 and ||e2|| <= tol2 for the rest of the run (inf if
/// never).
double convergence_time(const ErrorTrace& tr, double tol1, double tol2) {
  double tc = INFINITY;
  for (std::size_t j = tr.t.size(); j-- > 0;) {
    if (tr.e1[j] > tol1 || tr.e2[j] > tol2) break;
    tc = tr.t[j];
  }
  return tc;
}

double max_after(const std::vector<double>& t, const std::vector<double>& v, double t0) {
  double m = 0;
  for (std::size_t j = 0; j < t.size(); ++j)
    if (t[j] >= t0) m = std::max(m, v[j]);
  return m;
}

asmc::SuperTwistingParams<double> table1(int n) {
  asmc::SuperTwistingParams<double> p;
  p.c = Eigen::VectorXd::Ones(n);
  p.x1_target = Eigen::VectorXd::Zero(n);
  p.p0 = 0.2;
  p.p1 = 1;
  p.p2 = 1;
  p.alpha = 200;
  p.gamma = 90;
  p.rho = 1;
  p.eps = 1;
  p.e2_plus = 40;
  p.L_f = 20;
  p.xi_plus = 10;
  return p;
}

}  // namespace

TEST_CASE(
    "(3.11)/(3.13) observer alone: the estimation error of a known trajectory reaches "
    "the O(h) set in finite time",
    "[eq3.11][eq3.13][control]") {
  asmc_test::prop_cases("random sinusoids, observer errors, weights and gains", 12, [] {
    const int n = *rc::gen::inRange(1, 3);
    const Sinusoid s{*vector_in(n, 0.5, 2), *vector_in(n, -3, 3), *in_range(0.5, 2)};
    const double xi_bound = s.a.maxCoeff() * s.w * s.w;  // |xi_i| <= a_i w^2
    asmc::SuperTwistingParams<double> p = table1(n);
    const Eigen::VectorXd wts = *vector_in(3, 0.2, 1);
    p.p0 = wts(0) / wts.sum();
    p.p1 = wts(1) / wts.sum();
    p.p2 = wts(2) / wts.sum();
    p.alpha = *in_range(2, 4) * xi_bound + *in_range(1, 4);  // above the xi bound
    p.gamma = *in_range(5, 30);
    p.eps = *in_range(0.3, 1);
    p.L_f = 0;  // the model (double integrator) is exact apart from xi
    p.xi_plus = xi_bound;
    const asmc::VecN<double> x1h0 = s.x1(0) + asmc::VecN<double>(*vector_in(n, -1, 1));
    const asmc::VecN<double> x2h0 = s.x2(0) + asmc::VecN<double>(*vector_in(n, -2, 2));
    p.e2_plus = (s.x2(0) - x2h0).norm();
    const double lambda_floor =
        asmc::compute_observer_lambda<double>(p, asmc::VecN<double>(asmc::VecN<double>::Zero(n)));
    // lambda_floor^2 well above alpha: the super-twisting gain condition (Levant) holds
    RC_PRE(lambda_floor * lambda_floor >= 4 * p.alpha);
    // e2 is driven down at a rate of at least alpha - |xi|: a time bound for the reaching of the
    // set (plus 1 s for the e1-relay phase and the second-order sliding to settle)
    const double t_bound = 1 + 2 * p.e2_plus / (p.alpha - xi_bound), t_end = t_bound + 1;
    const double h = 2e-5;
    const double tol1 = 2 * (lambda_floor * h) * (lambda_floor * h), tol2 = 50 * lambda_floor * h;
    const ErrorTrace tr = run_observer(p, s, x1h0, x2h0, t_end, h);
    RC_ASSERT(tr.e1[0] > tol1);  // it starts outside the set: the claim is not vacuous
    const double tc = convergence_time(tr, tol1, tol2);
    RC_ASSERT(tc <= t_bound);  // reached in finite time, and stays for the rest of the run
  });
}

TEST_CASE(
    "(3.11) sampled by explicit Euler at period h, the observer error is (lambda h)^2 in "
    "e1: Table 1's lambda = 357 at h = 1e-3 cannot estimate x1 better than ~0.1 rad",
    "[eq3.11][eq3.13][control]") {
  const asmc::SuperTwistingParams<double> p = table1(2);
  const double lambda =
      asmc::compute_observer_lambda<double>(p, asmc::VecN<double>(asmc::VecN<double>::Zero(2)));
  // (3.13) at Table 1: eta1 = 90 sqrt(1/2) + (1 + sqrt(40)) 40, lambda = eta1 + sqrt(1/2)
  CHECK(lambda == Approx(91 * std::sqrt(0.5) + (1 + std::sqrt(40.0)) * 40).epsilon(1e-12));
  Eigen::VectorXd a(2), phi(2);
  a << 1.0, 0.5;
  phi << 0.0, 1.0;
  const Sinusoid s{a, phi, 2.0};
  double e1_amp[2], e2_amp[2];
  const double hs[2] = {1e-3, 1e-4};
  for (int i = 0; i < 2; ++i) {
    const ErrorTrace tr = run_observer(p, s, s.x1(0), s.x2(0), 6.0, hs[i]);
    e1_amp[i] = max_after(tr.t, tr.e1, 3.0);
    e2_amp[i] = max_after(tr.t, tr.e2, 3.0);
    const double lh = lambda * hs[i];
    // the discrete super-twisting's e1 limit cycle: ||e1|| = (lambda h)^2 (one step of
    // lambda sqrt(e1) h jumps e1 from +e1 to -e1 when sqrt(e1) = lambda h)
    CHECK(e1_amp[i] >= 0.5 * lh * lh);
    CHECK(e1_amp[i] <= 1.5 * lh * lh);
  }
  CHECK(e1_amp[0] >= 0.1);             // Table 1 at h = 1e-3: 0.1 rad of position error
  CHECK(e2_amp[0] >= 1.0);             // and > 1 rad/s of velocity error, for ever
  CHECK(e1_amp[0] / e1_amp[1] >= 50);  // O(h^2)
  CHECK(e2_amp[0] / e2_amp[1] >= 2);   // and e2 shrinks with h: the sampling is the cause
}
