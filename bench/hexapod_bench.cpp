// SPDX-License-Identifier: GPL-3.0-or-later
// Cost of the hexapod right-hand side x' = (x2, f(x1, x2) + G(x1) u) (target <= 1 us), and
// of f and G as the closed loop evaluates them (affine_terms, once per RHS call) against a
// hand-written evaluation of the same dynamics (issue 17: within 2x). The hand-written one is
// plain double arithmetic on arrays (Tait-Bryan x-y-z, docs/hexapod.md): one sincos per
// angle, R, E, E' phi' and E^-1 written out, f and the 36 entries of G = M^-1 L^T. It is a
// benchmark reference only; main() checks it against the model before timing.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "asmc/model/affine_plant.hpp"
#include "asmc/model/hexapod.hpp"
#include "asmc/model/plant.hpp"

namespace {

asmc::VecN<double> bench_pose(asmc::HexapodOrientation o) {
  asmc::VecN<double> q(6);
  q << 0.01, -0.005, 0.41, 0.02, (o == asmc::HexapodOrientation::EulerZXZ ? 0.3 : 0.01), -0.01;
  return q;
}
asmc::VecN<double> bench_rates() {
  asmc::VecN<double> dq(6);
  dq << 0.001, 0.002, -0.001, 0.01, 0.02, -0.01;
  return dq;
}

/// f (6) and G (6 x 6, row-major) of the Tait-Bryan hexapod, written out by hand.
struct HandWrittenHexapod {
  double a[6][3], b[6][3];  // base and platform joints
  double m, J[3], grav[3];

  explicit HandWrittenHexapod(const asmc::HexapodParameters& p) : m(p.mass) {
    for (int i = 0; i < 6; ++i)
      for (int k = 0; k < 3; ++k)
        a[i][k] = p.geometry.base(k, i), b[i][k] = p.geometry.platform(k, i);
    for (int k = 0; k < 3; ++k) J[k] = p.inertia(k), grav[k] = p.gravity(k);
  }

  void terms(const double* q, const double* dq, double* f, double* G) const {
    double s1, c1, s2, c2, s3, c3;
    sincos(q[3], &s1, &c1);
    sincos(q[4], &s2, &c2);
    sincos(q[5], &s3, &c3);
    const double R[3][3] = {{c2 * c3, -c2 * s3, s2},
                            {c1 * s3 + s1 * s2 * c3, c1 * c3 - s1 * s2 * s3, -s1 * c2},
                            {s1 * s3 - c1 * s2 * c3, s1 * c3 + c1 * s2 * s3, c1 * c2}};
    const double d1 = dq[3], d2 = dq[4], d3 = dq[5];
    const double w[3] = {c2 * c3 * d1 + s3 * d2, -c2 * s3 * d1 + c3 * d2, s2 * d1 + d3};
    const double Jw[3] = {J[0] * w[0], J[1] * w[1], J[2] * w[2]};
    const double rhs[3] = {
        (-(d1 * (s2 * d2 * c3 + c2 * s3 * d3)) + c3 * d3 * d2) +
            (w[1] * Jw[2] - w[2] * Jw[1]) / J[0],
        (d1 * (s2 * d2 * s3 - c2 * c3 * d3) - s3 * d3 * d2) + (w[2] * Jw[0] - w[0] * Jw[2]) / J[1],
        (c2 * d2 * d1) + (w[0] * Jw[1] - w[1] * Jw[0]) / J[2]};
    auto inverse_rate = [&](const double* v, double* out) {  // E^-1 v
      out[0] = (v[0] * c3 - v[1] * s3) / c2;
      out[1] = v[0] * s3 + v[1] * c3;
      out[2] = v[2] - s2 * out[0];
    };
    for (int k = 0; k < 3; ++k) f[k] = grav[k];
    const double minus_rhs[3] = {-rhs[0], -rhs[1], -rhs[2]};
    inverse_rate(minus_rhs, f + 3);
    for (int i = 0; i < 6; ++i) {
      double n[3];
      for (int k = 0; k < 3; ++k)
        n[k] = q[k] + R[k][0] * b[i][0] + R[k][1] * b[i][1] + R[k][2] * b[i][2] - a[i][k];
      const double inv_l = 1.0 / std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (double& nk : n) nk *= inv_l;
      double nb[3];  // R^T n
      for (int k = 0; k < 3; ++k) nb[k] = R[0][k] * n[0] + R[1][k] * n[1] + R[2][k] * n[2];
      const double torque[3] = {(b[i][1] * nb[2] - b[i][2] * nb[1]) / J[0],
                                (b[i][2] * nb[0] - b[i][0] * nb[2]) / J[1],
                                (b[i][0] * nb[1] - b[i][1] * nb[0]) / J[2]};
      double rot[3];
      inverse_rate(torque, rot);
      for (int k = 0; k < 3; ++k) G[k * 6 + i] = n[k] / m, G[(k + 3) * 6 + i] = rot[k];
    }
  }
};

void BM_HexapodRhs(benchmark::State& state, asmc::HexapodOrientation o) {
  asmc::HexapodParameters p;
  p.orientation = o;
  const asmc::Hexapod h(p);
  asmc::VecN<double> q = bench_pose(o), dq = bench_rates(), u(6), xi(6);
  u << 800, 810, 790, 805, 795, 800;
  xi.setZero();
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.data());
    asmc::VecN<double> a = asmc::compute_acceleration(h, q, dq, 0.0, u, xi);
    benchmark::DoNotOptimize(a.data());
  }
}
void BM_HexapodRhsTaitBryan(benchmark::State& s) {
  BM_HexapodRhs(s, asmc::HexapodOrientation::TaitBryanXYZ);
}
void BM_HexapodRhsEulerZXZ(benchmark::State& s) {
  BM_HexapodRhs(s, asmc::HexapodOrientation::EulerZXZ);
}

/// f and G as the closed loop gets them: Plant::affine_terms, through the virtual interface.
void BM_HexapodAffineTerms(benchmark::State& state) {
  const auto plant = asmc::make_hexapod_plant(asmc::HexapodParameters{});
  const asmc::VecN<double> q = bench_pose(asmc::HexapodOrientation::TaitBryanXYZ),
                           dq = bench_rates();
  asmc::VecN<double> f;
  asmc::MatN<double> g;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.data());
    plant->affine_terms(q, dq, 0.0, f, g);
    benchmark::DoNotOptimize(g.data());
  }
}

void BM_HexapodAffineTermsHandWritten(benchmark::State& state) {
  const HandWrittenHexapod h{asmc::HexapodParameters{}};
  const asmc::VecN<double> q = bench_pose(asmc::HexapodOrientation::TaitBryanXYZ),
                           dq = bench_rates();
  double f[6], G[36];
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.data());
    h.terms(q.data(), dq.data(), f, G);
    benchmark::DoNotOptimize(G);
  }
}

void BM_HexapodLegLengths(benchmark::State& state) {
  const asmc::Hexapod h{asmc::HexapodParameters{}};
  asmc::VecN<double> q = bench_pose(asmc::HexapodOrientation::TaitBryanXYZ);
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.data());
    auto l = h.leg_lengths(q);
    benchmark::DoNotOptimize(l.data());
  }
}

/// The reference computes what the model computes (else the ratio compares different work).
bool hand_written_matches_model() {
  const asmc::HexapodParameters p;
  const asmc::Hexapod h(p);
  const HandWrittenHexapod ref(p);
  const asmc::VecN<double> q = bench_pose(p.orientation), dq = bench_rates();
  double f[6], G[36];
  ref.terms(q.data(), dq.data(), f, G);
  const asmc::VecN<double> fm = h.drift(q, dq, 0.0);
  const asmc::MatN<double> gm = h.input_matrix(q, 0.0);
  double err = 0;
  for (int r = 0; r < 6; ++r) {
    err = std::fmax(err, std::fabs(f[r] - fm(r)) / (1 + std::fabs(fm(r))));
    for (int c = 0; c < 6; ++c)
      err = std::fmax(err, std::fabs(G[r * 6 + c] - gm(r, c)) / (1 + std::fabs(gm(r, c))));
  }
  std::printf("hand-written hexapod f and G against the model: max relative difference %.1e\n",
              err);
  return err < 1e-12;
}

}  // namespace

BENCHMARK(BM_HexapodRhsTaitBryan);
BENCHMARK(BM_HexapodRhsEulerZXZ);
BENCHMARK(BM_HexapodAffineTerms);
BENCHMARK(BM_HexapodAffineTermsHandWritten);
BENCHMARK(BM_HexapodLegLengths);

int main(int argc, char** argv) {
  if (!hand_written_matches_model()) return 1;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
