// SPDX-License-Identifier: GPL-3.0-or-later
// sim's ideal mode: conventional SMC as a Filippov system, integrated event-driven.
// Closed forms: with f and C x2 cancelled, sigma' = -k Sign(sigma) + xi (2.3)-(2.4), k = L + rho.
//  - double integrator, constant xi = d, |d| <= L: sigma reaches 0 at |sigma0| / (k - d
//  sign(sigma0))
//    (<= |sigma0| / rho, the (2.5) bound), then sigma = 0 with the equivalent control u = -c x2 - d
//    and x1 = x1(t_r) exp(-c (t - t_r)).
//  - TSS, xi_i = sin(10 t): every sigma_i reaches 0 before ||sigma(0)|| / rho (2.5); on the
//    intersection u_eq = -g^{-1} (f + C x2 + xi).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "asmc/control/controllers.hpp"
#include "asmc/model/tss.hpp"
#include "asmc/sim/simulate.hpp"
#include "asmc_test/rc.hpp"

using namespace asmc;

namespace {

PlantAdapter<LinearAffinePlant> double_integrator() {
  MatN<double> K = MatN<double>::Zero(1, 1), B = MatN<double>::Zero(1, 1),
               g = MatN<double>::Identity(1, 1);
  return {LinearAffinePlant(K, B, g), {"q"}};
}

SmcConfig smc_config(int n, double c, double rho, double L) {
  SmcConfig cfg;
  cfg.c = Eigen::VectorXd::Constant(n, c);
  cfg.x1_target = Eigen::VectorXd::Zero(n);
  cfg.gain_mode = SmcGainMode::Bound;
  cfg.rho = rho;
  cfg.bound_L = L;
  return cfg;
}

SimSettings ideal_settings(double t_end, double h) {
  SimSettings s;
  s.mode = SimMode::Ideal;
  s.t_end = t_end;
  s.h = h;
  s.abs_tol = s.rel_tol = 1e-12;
  return s;
}

/// Events after time t (strictly) of a kind that means the motion left the surfaces.
long long switching_events_after(const SimResult& r, double t) {
  long long n = 0;
  for (const auto& e : r.ideal.events)
    if (e.t > t &&
        (e.kind == filippov::EventKind::Crossing || e.kind == filippov::EventKind::SlidingExit ||
         e.kind == filippov::EventKind::Grazing))
      ++n;
  return n;
}

/// The (2.5) reaching claim of an ideal run: the surface is reached within `bound`, then
/// no event leaves it and the motion stays on it to 1e-9.
void assert_reaches_within_and_slides(const SimResult& r, double bound) {
  RC_ASSERT(!r.diverged);
  RC_ASSERT(r.ideal.reaching_time >= 0.0);
  RC_ASSERT(r.ideal.reaching_time <= bound * (1 + 1e-9));
  RC_ASSERT(switching_events_after(r, r.ideal.reaching_time) == 0);
  RC_ASSERT(r.ideal.max_surface_drift <= 1e-9);
}

}  // namespace

TEST_CASE("(2.5) ideal mode: double integrator reaches sigma = 0 at the closed-form time",
          "[eq2.5][sim][ideal]") {
  const auto plant = double_integrator();
  rc::prop("t_r = |sigma0| / (k - d sign sigma0) <= |sigma0| / rho, then sigma = 0 exactly", [&] {
    const double c = *asmc_test::in_range(0.5, 3.0);
    const double rho = *asmc_test::in_range(0.5, 3.0);
    const double L = *asmc_test::in_range(0.0, 2.0);
    const double d = L * *asmc_test::in_range(-1.0, 1.0);
    const Eigen::VectorXd x0 = *asmc_test::vector_in(2, -3.0, 3.0);
    const double sigma0 = x0(1) + c * x0(0);
    RC_PRE(std::abs(sigma0) > 1e-3);
    ConventionalSmcController smc(plant, smc_config(1, c, rho, L));
    ConstantDisturbance dist{Eigen::VectorXd::Constant(1, d)};
    SimProblem p{&plant, &smc, dist, {}, x0};
    const double k = L + rho, tr = std::abs(sigma0) / (k - d * (sigma0 > 0 ? 1 : -1));
    const double bound = std::abs(sigma0) / rho;
    const SimResult r = simulate(p, ideal_settings(bound + 2.0, 1e-2));
    RC_ASSERT(!r.diverged);
    RC_ASSERT(r.ideal.status == std::string("completed"));
    RC_ASSERT(std::abs(r.ideal.reaching_time - tr) <= 1e-9 * (1.0 + tr));
    RC_ASSERT(r.ideal.reaching_time <= bound * (1 + 1e-12));
    RC_ASSERT(r.ideal.counters.entries == 1);
    RC_ASSERT(switching_events_after(r, tr) == 0);  // zero chattering
    const auto& rec = r.recording;
    const auto ts = rec.column("t"), x1 = rec.column("q"), x2 = rec.column("dq"),
               sig = rec.column("sigma1"), u = rec.column("u1"), sl = rec.column("sliding");
    const double x1r = [&] {  // x1 at the entry, from the event list
      for (const auto& e : r.ideal.events)
        if (e.kind == filippov::EventKind::SlidingEntry) return e.x(0);
      return 0.0;
    }();
    for (Eigen::Index i = 0; i < ts.size(); ++i) {
      if (std::abs(ts(i) - tr) <= 1e-9) continue;  // the row at the entry itself
      if (ts(i) < tr) {
        RC_ASSERT(sl(i) == 0.0);
        RC_ASSERT(std::abs(u(i) - (-c * x2(i) - k * (sigma0 > 0 ? 1 : -1))) <= 1e-9 * (1 + k));
        continue;
      }
      RC_ASSERT(sl(i) == 1.0);
      RC_ASSERT(std::abs(sig(i)) <= 1e-9);
      RC_ASSERT(std::abs(u(i) - (-c * x2(i) - d)) <= 1e-8);  // equivalent control
      RC_ASSERT(std::abs(x1(i) - x1r * std::exp(-c * (ts(i) - tr))) <= 1e-8);
    }
  });
}

TEST_CASE("(2.5) ideal mode: conventional SMC on the TSS slides on both surfaces in time",
          "[eq2.5][sim][ideal][tss]") {
  const auto plant = make_tss_plant(Tss(TssParameters{}));
  SinusoidDisturbance xi;  // xi_i = sin(10 t), ||xi|| <= sqrt 2
  const double L = xi.bound(2), rho = 5.0;
  SmcConfig cfg = smc_config(2, 1.0, rho, L);
  cfg.x1_target = Eigen::Vector2d(5.0, 0.0);
  ConventionalSmcController smc(*plant, cfg);
  rc::prop("reaching <= ||sigma(0)|| / rho, |sigma| <= 1e-9 after, u = u_eq", [&] {
    const Eigen::VectorXd q0 = *asmc_test::vector_in(2, -1.0, 6.0);
    const Eigen::VectorXd dq0 = *asmc_test::vector_in(2, -2.0, 2.0);
    Eigen::VectorXd x0(4);
    x0 << q0, dq0;
    const Eigen::VectorXd sigma0 = dq0 + (q0 - cfg.x1_target);
    const double bound = sigma0.norm() / rho;
    SimProblem p{plant.get(), &smc, xi, {}, x0};
    const SimResult r = simulate(p, ideal_settings(bound + 1.0, 1e-2));
    assert_reaches_within_and_slides(r, bound);
    const auto& rec = r.recording;
    for (std::size_t i = 0; i < rec.rows(); ++i) {
      const double t = rec.at(i, rec.index("t"));
      if (t <= r.ideal.reaching_time) continue;
      Eigen::Vector2d x1(rec.at(i, rec.index("alpha")), rec.at(i, rec.index("beta")));
      Eigen::Vector2d x2(rec.at(i, rec.index("dalpha")), rec.at(i, rec.index("dbeta")));
      Eigen::Vector2d u(rec.at(i, rec.index("u1")), rec.at(i, rec.index("u2")));
      RC_ASSERT(std::abs(rec.at(i, rec.index("sigma1"))) <= 1e-9);
      RC_ASSERT(std::abs(rec.at(i, rec.index("sigma2"))) <= 1e-9);
      RC_ASSERT(rec.at(i, rec.index("sliding")) == 3.0);
      const Eigen::VectorXd xi_t = evaluate(Disturbance(xi), VecN<double>(x1), VecN<double>(x2), t);
      const Eigen::Vector2d ueq =
          -plant->input_matrix(x1, t).lu().solve(plant->drift(x1, x2, t) + x2 + xi_t);
      RC_ASSERT((u - ueq).norm() <= 1e-6 * (1.0 + ueq.norm()));
    }
  });
}

TEST_CASE("ideal mode is the h -> 0 limit of the sampled mode", "[sim][ideal]") {
  const auto plant = double_integrator();
  SinusoidDisturbance xi;
  ConventionalSmcController smc(plant, smc_config(1, 2.0, 1.0, xi.bound(1)));
  rc::prop("|x_sampled(T) - x_ideal(T)| <= 10 h for h = 1e-3 and 1e-4", [&] {
    const Eigen::VectorXd x0 = *asmc_test::vector_in(2, -2.0, 2.0);
    SimProblem p{&plant, &smc, xi, {}, x0};
    const SimResult ideal = simulate(p, ideal_settings(8.0, 1e-2));
    RC_ASSERT(!ideal.diverged);
    double err[2];
    const double hs[2] = {1e-3, 1e-4};
    for (int i = 0; i < 2; ++i) {
      SimSettings s;
      s.mode = SimMode::Sampled;
      s.stepper = Stepper::Rk4;
      s.t_end = 8.0;
      s.h = hs[i];
      s.substeps = 1;
      s.record_every = 100;
      err[i] = (simulate(p, s).x_final - ideal.x_final).norm();
      // sampled sliding: |sigma| <= h (k + L) = 3 h, x1' = -c x1 + sigma: |dx1| <= 3 h / c,
      // |dx2| <= |dsigma| + c |dx1| <= 6 h: the sampled final state is within 10 h
      RC_ASSERT(err[i] <= 10.0 * hs[i]);
    }
  });
}

TEST_CASE("ideal mode refuses laws without a Sign(sigma) switching form", "[sim][ideal]") {
  const auto plant = double_integrator();
  SmcConfig bl = smc_config(1, 1.0, 1.0, 0.0);
  bl.boundary_layer = 0.1;
  ConventionalSmcController layer(plant, bl);
  PidController pid(plant, {{},
                            Eigen::VectorXd::Ones(1),
                            Eigen::VectorXd::Ones(1),
                            Eigen::VectorXd::Ones(1),
                            Eigen::VectorXd::Zero(1)});
  for (const Controller* c :
       {static_cast<const Controller*>(&layer), static_cast<const Controller*>(&pid)}) {
    SimProblem p{&plant, c, NoDisturbance{}, {}, Eigen::Vector2d(1.0, 0.0)};
    CHECK_THROWS_WITH(simulate(p, ideal_settings(1.0, 1e-2)),
                      Catch::Contains("ideal mode needs") && Catch::Contains(c->name()));
  }
  ConventionalSmcController smc(plant, smc_config(1, 1.0, 1.0, 0.0));
  SimProblem noisy{&plant, &smc, NoDisturbance{}, {0.01, 1e-3, 7}, Eigen::Vector2d(1.0, 0.0)};
  CHECK_THROWS_WITH(simulate(noisy, ideal_settings(1.0, 1e-2)), Catch::Contains("noise"));
}

// ---- the equivalent-control adaptation (2.17)-(2.18) in ideal mode -------------------------
// Double integrator, u = -c x2 - k s (f and C x2 cancelled, lambda = 0), xi = A sin(w t):
// sigma' = -k s + xi. With mu > A ((2.13): mu > sup |h|) sliding exists for every k in
// [mu, k_plus]; the reaching phase obeys (2.5) with rho = mu - A. On the surface the filter
// v' = (s - v)/tau is driven by the equivalent value s_eq = xi / k (2.14), |s_eq| < 1.

namespace {

struct AdaptiveCase {
  double c, A, w, mu, k_plus, k0, gamma0, varrho, tau;
  Eigen::VectorXd x0;
};

EquivalentAdaptiveConfig adaptive_config(const AdaptiveCase& a) {
  EquivalentAdaptiveConfig cfg;
  cfg.c = Eigen::VectorXd::Constant(1, a.c);
  cfg.x1_target = Eigen::VectorXd::Zero(1);
  cfg.gamma0 = a.gamma0;
  cfg.k_min = Eigen::VectorXd::Constant(1, a.mu);
  cfg.k_max = Eigen::VectorXd::Constant(1, a.k_plus);
  cfg.k0 = Eigen::VectorXd::Constant(1, a.k0);
  cfg.varrho = a.varrho;
  cfg.tau = a.tau;
  return cfg;
}

SinusoidDisturbance sinusoid(double A, double w) {
  SinusoidDisturbance xi;
  xi.amplitude = A;
  xi.frequency = w;
  return xi;
}

}  // namespace

TEST_CASE("(2.17)-(2.18) ideal mode: adaptive SMC slides exactly, k stays in [mu, k_plus]",
          "[eq2.17][eq2.18][eq2.13][sim][ideal][adaptive]") {
  const auto plant = double_integrator();
  asmc_test::prop_cases(
      "after reaching (<= |sigma0| / (mu - A)): |sigma| <= 1e-9, u = u_eq, no exit", 25, [&] {
        AdaptiveCase a;
        a.c = *asmc_test::in_range(0.5, 2.0);
        a.A = *asmc_test::in_range(0.2, 1.5);
        a.w = *asmc_test::in_range(1.0, 10.0);
        a.mu = a.A + *asmc_test::in_range(0.5, 2.0);
        a.k_plus = a.mu * *asmc_test::in_range(1.5, 4.0);
        a.k0 = *asmc_test::in_range(a.mu, a.k_plus);
        a.gamma0 = *asmc_test::in_range(0.5, 10.0);
        a.varrho = *asmc_test::in_range(0.5, 0.95);
        a.tau = *asmc_test::in_range(0.01, 0.1);
        a.x0 = *asmc_test::vector_in(2, -1.0, 1.0);
        const double sigma0 = a.x0(1) + a.c * a.x0(0);
        RC_PRE(std::abs(sigma0) > 1e-3);
        EquivalentAdaptiveSmcController law(plant, adaptive_config(a));
        const SinusoidDisturbance xi = sinusoid(a.A, a.w);
        SimProblem p{&plant, &law, xi, {}, a.x0};
        const double bound = std::abs(sigma0) / (a.mu - a.A);
        const SimResult r = simulate(p, ideal_settings(bound + 1.0, 1e-2));
        assert_reaches_within_and_slides(r, bound);
        const auto& rec = r.recording;
        const Eigen::Index ik = rec.index("k1"), iv = rec.index("v1");  // the states k, v
        for (std::size_t i = 0; i < rec.rows(); ++i) {
          const double t = rec.at(i, rec.index("t")), k = rec.at(i, ik);
          // rows between step ends are dense-output interpolants across the projection's
          // kink of k' (docs/simulate.md): 1e-7, not the tolerance (seen: 5e-9 relative)
          RC_ASSERT(k >= a.mu * (1 - 1e-7));
          RC_ASSERT(k <= a.k_plus * (1 + 1e-7));
          RC_ASSERT(std::abs(rec.at(i, iv)) <= 1.0 + 1e-9);
          if (t <= r.ideal.reaching_time + 1e-9) continue;
          RC_ASSERT(std::abs(rec.at(i, rec.index("sigma1"))) <= 1e-9);
          RC_ASSERT(rec.at(i, rec.index("sliding")) == 1.0);
          const double ueq = -a.c * rec.at(i, rec.index("dq")) - a.A * std::sin(a.w * t);
          RC_ASSERT(std::abs(rec.at(i, rec.index("u1")) - ueq) <= 1e-7 * (1.0 + a.k_plus));
        }
      });
}

TEST_CASE("(2.17)-(2.18) ideal mode is the h -> 0 limit of the sampled adaptive loop",
          "[eq2.17][sim][ideal][adaptive]") {
  // the distance of the final closed-loop state (x, k, v) to the ideal one decreases with h
  const auto plant = double_integrator();
  AdaptiveCase a{1.0, 1.0, 3.0, 1.5, 4.0, 2.0, 3.0, 0.8, 0.05, Eigen::Vector2d(1.0, 0.5)};
  EquivalentAdaptiveSmcController law(plant, adaptive_config(a));
  SimProblem p{&plant, &law, sinusoid(a.A, a.w), {}, a.x0};
  const double T = 4.0;
  const SimResult ideal = simulate(p, ideal_settings(T, 1e-2));
  REQUIRE(!ideal.diverged);
  auto last_row = [](const SimResult& r) {
    const auto& rec = r.recording;
    Eigen::VectorXd v(4);
    for (int j = 0; j < 4; ++j) v(j) = rec.at(rec.rows() - 1, 1 + j);  // q, dq, k1, v1
    return v;
  };
  const Eigen::VectorXd xi = last_row(ideal);
  double previous = std::numeric_limits<double>::infinity();
  for (double h : {1e-2, 1e-3, 1e-4}) {
    SimSettings s;
    s.mode = SimMode::Sampled;
    s.stepper = Stepper::Rk4;
    s.t_end = T;
    s.h = h;
    s.substeps = 1;
    s.record_every = 1000;
    const SimResult r = simulate(p, s);
    REQUIRE(!r.diverged);
    const double d = (last_row(r) - xi).norm();
    INFO("h = " << h << ": distance " << d);
    CHECK(d < previous);
    previous = d;
  }
}
