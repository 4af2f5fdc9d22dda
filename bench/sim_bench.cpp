// SPDX-License-Identifier: GPL-3.0-or-later
// The shared simulator: a 10 s closed-loop TSS run (conventional SMC (2.4), xi = sin(10 t))
// at sampling period h = 1e-4, for each stepper. Target: <= 100 ms (issue 2).
// Ideal versus sampled (issue 4): the 5.1.1 closed loop (scenarios/chapter5/tss_5_1_1_smc.toml:
// c = (1, 1), x1* = (5, 0), k = L + rho, rho = 5, x(0) = 0, T = 10 s) in ideal mode at
// tolerance 10^-n and in sampled mode (rk4, one substep) at period h; the counter `error` is
// the final-state distance to the ideal run at 1e-12 (the h -> 0 limit of both). Compare rows
// of equal error: RHS calls and time.
// Per right-hand-side call (issue 17): the continuous closed loop of
// bench/scipy_tss_side_by_side.py (boundary-layer SMC, k = L + rho, xi = sin(10 t)) against the
// same loop with u = 0 (the plant's right-hand side through the same simulator), fixed-step RK4,
// counter `ns_per_rhs`.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "asmc/control/controllers.hpp"
#include "asmc/model/tss.hpp"
#include "asmc/sim/closed_loop.hpp"
#include "asmc/sim/simulate.hpp"

namespace {

void closed_loop_tss(benchmark::State& state, asmc::Stepper stepper, int substeps) {
  const auto plant = asmc::make_tss_plant(asmc::Tss());
  asmc::SmcConfig cfg;
  cfg.c = Eigen::Vector2d(1.0, 1.0);
  cfg.x1_target = Eigen::Vector2d::Zero();
  cfg.gain_mode = asmc::SmcGainMode::Bound;
  cfg.rho = 1.0;
  cfg.bound_L = std::sqrt(2.0);
  const asmc::ConventionalSmcController smc(*plant, cfg);
  asmc::SimProblem p{plant.get(),
                     &smc,
                     asmc::SinusoidDisturbance{},
                     {},
                     (Eigen::VectorXd(4) << 0.5, 0.3, 0.0, 0.0).finished()};
  asmc::SimSettings s;
  s.t_end = 10.0;
  s.h = 1e-4;
  s.stepper = stepper;
  s.substeps = substeps;
  s.abs_tol = s.rel_tol = 1e-8;
  s.record_every = 100;
  long long rhs = 0;
  for (auto _ : state) {
    const auto r = asmc::simulate(p, s);
    rhs = r.counters.rhs_calls;
    benchmark::DoNotOptimize(r.x_final.data());
  }
  state.counters["rhs_calls"] = static_cast<double>(rhs);
}

struct Tss511 {
  std::unique_ptr<asmc::Plant> plant = asmc::make_tss_plant(asmc::Tss());
  asmc::ConventionalSmcController smc{*plant, config()};
  asmc::SimProblem problem() const {
    return {plant.get(), &smc, asmc::SinusoidDisturbance{}, {}, Eigen::VectorXd::Zero(4)};
  }
  static asmc::SmcConfig config() {
    asmc::SmcConfig cfg;
    cfg.c = Eigen::Vector2d(1.0, 1.0);
    cfg.x1_target = Eigen::Vector2d(5.0, 0.0);
    cfg.gain_mode = asmc::SmcGainMode::Bound;
    cfg.rho = 5.0;
    cfg.bound_L = asmc::SinusoidDisturbance{}.bound(2);
    return cfg;
  }
};

asmc::SimSettings ideal_settings(double tol) {
  asmc::SimSettings s;
  s.mode = asmc::SimMode::Ideal;
  s.t_end = 10.0;
  s.h = 1e-2;  // the recording grid
  s.abs_tol = s.rel_tol = tol;
  return s;
}

const Eigen::VectorXd& reference_5_1_1() {
  static const Eigen::VectorXd x = [] {
    const Tss511 loop;
    return asmc::simulate(loop.problem(), ideal_settings(1e-12)).x_final;
  }();
  return x;
}

void run_5_1_1(benchmark::State& state, const asmc::SimSettings& s) {
  const Tss511 loop;
  const Eigen::VectorXd& ref = reference_5_1_1();
  asmc::SimResult r;
  for (auto _ : state) {
    r = asmc::simulate(loop.problem(), s);
    benchmark::DoNotOptimize(r.x_final.data());
  }
  state.counters["rhs_calls"] = static_cast<double>(r.counters.rhs_calls);
  state.counters["steps"] = static_cast<double>(r.counters.steps);
  state.counters["error"] = (r.x_final - ref).norm();
}

void ideal_5_1_1(benchmark::State& state) {
  run_5_1_1(state, ideal_settings(std::pow(10.0, -static_cast<double>(state.range(0)))));
}

void sampled_5_1_1(benchmark::State& state) {
  asmc::SimSettings s;
  s.mode = asmc::SimMode::Sampled;
  s.stepper = asmc::Stepper::Rk4;
  s.substeps = 1;
  s.t_end = 10.0;
  s.h = std::pow(10.0, -static_cast<double>(state.range(0)));
  s.record_every = static_cast<int>(std::llround(1e-2 / s.h));
  run_5_1_1(state, s);
}

/// Time per right-hand-side call of a 1-s continuous-mode run (RK4, h = 1e-4: 40000 calls,
/// recording only the first and last sample).
void per_rhs_call(benchmark::State& state, bool closed) {
  const auto plant = asmc::make_tss_plant(asmc::Tss());
  asmc::SmcConfig cfg;
  cfg.c = Eigen::Vector2d(1.0, 1.0);
  cfg.x1_target = Eigen::Vector2d::Zero();
  cfg.gain_mode = asmc::SmcGainMode::Bound;
  cfg.rho = 1.0;
  cfg.bound_L = std::sqrt(2.0);
  cfg.boundary_layer = 0.05;
  const asmc::ConventionalSmcController smc(*plant, cfg);
  const asmc::ZeroController zero(2);
  asmc::SimProblem p{plant.get(),
                     closed ? static_cast<const asmc::Controller*>(&smc) : &zero,
                     asmc::SinusoidDisturbance{},
                     {},
                     (Eigen::VectorXd(4) << 0.5, 0.3, 0.0, 0.0).finished()};
  asmc::SimSettings s;
  s.mode = asmc::SimMode::Continuous;
  s.stepper = asmc::Stepper::Rk4;
  s.t_end = 1.0;
  s.h = 1e-4;
  s.record_every = 1 << 30;
  long long rhs = 0;
  for (auto _ : state) {
    const auto r = asmc::simulate(p, s);
    rhs += r.counters.rhs_calls;
    benchmark::DoNotOptimize(r.x_final.data());
  }
  state.counters["ns_per_rhs"] = benchmark::Counter(
      static_cast<double>(rhs) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// One call of the right-hand side itself (asmc/sim/closed_loop.hpp), at a state that moves a
/// little every iteration: the closed loop of per_rhs_call against the plant with u held.
struct RhsFixture {
  std::unique_ptr<asmc::Plant> plant = asmc::make_tss_plant(asmc::Tss());
  asmc::ConventionalSmcController smc{*plant, config()};
  asmc::SimProblem problem{plant.get(),
                           &smc,
                           asmc::SinusoidDisturbance{},
                           {},
                           (Eigen::VectorXd(4) << 0.5, 0.3, 0.0, 0.0).finished()};
  static asmc::SmcConfig config() {
    asmc::SmcConfig cfg;
    cfg.c = Eigen::Vector2d(1.0, 1.0);
    cfg.x1_target = Eigen::Vector2d::Zero();
    cfg.rho = 1.0;
    cfg.bound_L = std::sqrt(2.0);
    cfg.boundary_layer = 0.05;
    return cfg;
  }
};

void BM_ClosedLoopRhs(benchmark::State& state) {
  RhsFixture s;
  long long calls = 0;
  asmc::ClosedLoopRhs rhs(s.problem, &calls);
  Eigen::VectorXd x = s.problem.x0, dx(4);
  double t = 0;
  for (auto _ : state) {
    rhs(x, dx, t);
    benchmark::DoNotOptimize(dx.data());
    x(0) += 1e-9;
    t += 1e-9;
  }
}

void BM_PlantRhs(benchmark::State& state) {
  RhsFixture s;
  long long calls = 0;
  const Eigen::VectorXd u = Eigen::Vector2d(120.0, -80.0);
  const asmc::PlantRhs rhs(s.problem, u, &calls);
  Eigen::VectorXd x = s.problem.x0, dx(4);
  double t = 0;
  for (auto _ : state) {
    rhs(x, dx, t);
    benchmark::DoNotOptimize(dx.data());
    x(0) += 1e-9;
    t += 1e-9;
  }
}

}  // namespace

BENCHMARK(BM_ClosedLoopRhs);
BENCHMARK(BM_PlantRhs);
BENCHMARK_CAPTURE(per_rhs_call, plant_u_zero, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(per_rhs_call, closed_loop_smc_boundary_layer, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(ideal_5_1_1)->DenseRange(4, 10, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(sampled_5_1_1)->DenseRange(3, 5, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(closed_loop_tss, rk4_1_substep, asmc::Stepper::Rk4, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(closed_loop_tss, dopri5, asmc::Stepper::Dopri5, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
