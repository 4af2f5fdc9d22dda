// SPDX-License-Identifier: GPL-3.0-or-later
// Cost of the TSS right-hand side x' = (x2, f(x1, x2) + g(x1) u) of (4.3) in double
// (drift + input_matrix + the product/solve; target <= 200 ns), and of its parts.
#include <benchmark/benchmark.h>

#include "asmc/model/affine_plant.hpp"
#include "asmc/model/tss.hpp"

namespace {

struct Fixture {
  asmc::Tss tss;
  asmc::VecN<double> x1{2}, x2{2}, u{2}, xi{2};
  Fixture() {
    x1 << 0.3, -0.2;
    x2 << 0.5, 0.4;
    u << 120.0, -80.0;
    xi.setZero();
  }
};

/// The full RHS through the SecondOrderAffinePlant interface: f + g u + xi.
void BM_TssRhs(benchmark::State& state) {
  Fixture s;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.x1.data());
    benchmark::DoNotOptimize(s.x2.data());
    asmc::VecN<double> a = asmc::compute_acceleration(s.tss, s.x1, s.x2, 0.0, s.u, s.xi);
    benchmark::DoNotOptimize(a.data());
  }
}

/// The same with g u solved as D a = tau (what a controller's g^{-1} costs).
void BM_TssRhsSolve(benchmark::State& state) {
  Fixture s;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.x1.data());
    benchmark::DoNotOptimize(s.x2.data());
    const asmc::VecN<double> f = s.tss.drift(s.x1, s.x2, 0.0);
    const asmc::MatN<double> g = s.tss.input_matrix(s.x1, 0.0);
    asmc::VecN<double> a = f + g.partialPivLu().solve(s.u);
    benchmark::DoNotOptimize(a.data());
  }
}

/// Through the type-erased Plant (what the simulator calls).
void BM_TssRhsVirtual(benchmark::State& state) {
  Fixture s;
  const auto plant = asmc::make_tss_plant(s.tss);
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.x1.data());
    benchmark::DoNotOptimize(s.x2.data());
    asmc::VecN<double> a = plant->drift(s.x1, s.x2, 0.0) + plant->input_matrix(s.x1, 0.0) * s.u;
    benchmark::DoNotOptimize(a.data());
  }
}

void BM_TssJacobiIntegral(benchmark::State& state) {
  Fixture s;
  const asmc::Tss::Vec2 q(0.3, -0.2), qd(0.5, 0.4);
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.data());
    double e = s.tss.jacobi_integral(q, qd);
    benchmark::DoNotOptimize(e);
  }
}

}  // namespace

BENCHMARK(BM_TssRhs);
BENCHMARK(BM_TssRhsSolve);
BENCHMARK(BM_TssRhsVirtual);
BENCHMARK(BM_TssJacobiIntegral);
BENCHMARK_MAIN();
