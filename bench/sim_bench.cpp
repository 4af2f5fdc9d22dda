// SPDX-License-Identifier: GPL-3.0-or-later
// The shared simulator: a 10 s closed-loop TSS run (conventional SMC (2.4), xi = sin(10 t))
// at sampling period h = 1e-4, for each stepper. Target: <= 100 ms (issue 2).
#include <benchmark/benchmark.h>

#include "asmc/control/controllers.hpp"
#include "asmc/model/tss.hpp"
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

}  // namespace

BENCHMARK_CAPTURE(closed_loop_tss, rk4_1_substep, asmc::Stepper::Rk4, 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(closed_loop_tss, dopri5, asmc::Stepper::Dopri5, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
