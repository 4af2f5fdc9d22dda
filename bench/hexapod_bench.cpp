// SPDX-License-Identifier: GPL-3.0-or-later
// Cost of the hexapod right-hand side x' = (x2, f(x1, x2) + G(x1) u) (target <= 1 us).
#include <benchmark/benchmark.h>

#include "asmc/model/affine_plant.hpp"
#include "asmc/model/hexapod.hpp"

namespace {

void run(benchmark::State& state, asmc::HexapodOrientation o) {
  asmc::HexapodParameters p;
  p.orientation = o;
  const asmc::Hexapod h(p);
  asmc::VecN<double> q(6), dq(6), u(6), xi(6);
  q << 0.01, -0.005, 0.41, 0.02, (o == asmc::HexapodOrientation::EulerZXZ ? 0.3 : 0.01), -0.01;
  dq << 0.001, 0.002, -0.001, 0.01, 0.02, -0.01;
  u << 800, 810, 790, 805, 795, 800;
  xi.setZero();
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.data());
    asmc::VecN<double> a = asmc::compute_acceleration(h, q, dq, 0.0, u, xi);
    benchmark::DoNotOptimize(a.data());
  }
}

void BM_HexapodRhsTaitBryan(benchmark::State& s) {
  run(s, asmc::HexapodOrientation::TaitBryanXYZ);
}
void BM_HexapodRhsEulerZXZ(benchmark::State& s) {
  run(s, asmc::HexapodOrientation::EulerZXZ);
}

void BM_HexapodLegLengths(benchmark::State& state) {
  const asmc::Hexapod h{asmc::HexapodParameters{}};
  asmc::VecN<double> q(6);
  q << 0.01, -0.005, 0.41, 0.02, 0.01, -0.01;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.data());
    auto l = h.leg_lengths(q);
    benchmark::DoNotOptimize(l.data());
  }
}

}  // namespace

BENCHMARK(BM_HexapodRhsTaitBryan);
BENCHMARK(BM_HexapodRhsEulerZXZ);
BENCHMARK(BM_HexapodLegLengths);
BENCHMARK_MAIN();
