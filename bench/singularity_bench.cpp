// SPDX-License-Identifier: GPL-3.0-or-later
// Singularity map rate (det + smallest singular value per pose; target >= 1e6 poses/s on
// 2 cores), the map's kernel along one row and its parts (LU, tridiagonalization, Eigen's
// symmetric eigenvalue solver, the certified extreme eigenvalues), and the cost of one full
// analysis.
#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <vector>

#include "asmc/singularity/analyser.hpp"
#include "asmc/singularity/extreme_eigenvalues.hpp"
#include "asmc/singularity/map.hpp"

namespace {

namespace sg = asmc::singularity;

/// Arg 0: threads; arg 1: 0 = X-Y slice (constant orientation), 1 = phi1-phi3 slice.
void BM_MapPoses(benchmark::State& state) {
  const asmc::HexapodParameters p;
  const asmc::Hexapod h(p);
  sg::MapSpec s;
  s.pose = asmc::VecN<double>::Zero(6);
  s.pose(2) = 0.4036;
  s.pose(5) = 0.35;
  s.axes = state.range(1) == 0 ? std::array<int, 2>{0, 1} : std::array<int, 2>{3, 5};
  s.lower = {-0.3, -0.3};
  s.upper = {0.3, 0.3};
  s.points = {400, 400};
  s.threads = static_cast<int>(state.range(0));
  const double L = p.geometry.characteristic_length();
  for (auto _ : state) {
    auto r = sg::compute_map(h, L, s, "bench");
    benchmark::DoNotOptimize(r.points.data());
  }
  state.SetItemsProcessed(state.iterations() * 400 * 400);
}
BENCHMARK(BM_MapPoses)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

/// 400 line matrices of an X row at Y = 0.1 (telescope hexapod, yaw 0.35).
std::vector<sg::Mat6<double>> kernel_row() {
  const asmc::HexapodParameters p;
  const asmc::Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  std::vector<sg::Mat6<double>> row;
  asmc::VecN<double> q(6);
  for (int i = 0; i < 400; ++i) {
    q << -0.3 + 0.6 * i / 399.0, 0.1, 0.4036, 0, 0, 0.35;
    row.push_back(sg::leg_line_matrix<double>(h, q, sg::LineForm::UnitConsistent, L));
  }
  return row;
}

/// The kernel alone along one map row: LU, W^T W and its certified extreme eigenvalues
/// (Eigen's SelfAdjointEigenSolver when not certified: qr_share), JacobiSVD below
/// fast_gram_ratio (svd_share; not reached on this row).
void BM_KernelRow(benchmark::State& state) {
  const auto row = kernel_row();
  sg::FastWorkspace ws;
  for (auto _ : state) {
    for (const auto& W : row) {
      auto a = sg::analyse_fast_lines(W, ws);
      benchmark::DoNotOptimize(a);
    }
  }
  state.SetItemsProcessed(state.iterations() * 400);
  // share of poses that needed Eigen's QR or JacobiSVD after the Newton extremes
  const double poses = static_cast<double>(state.iterations()) * 400;
  state.counters["qr_share"] = static_cast<double>(ws.qr_solves) / poses;
  state.counters["svd_share"] = static_cast<double>(ws.fallbacks) / poses;
}
BENCHMARK(BM_KernelRow);

/// The parts of the kernel on the same row: arg 0 = det W by LU (lu_determinant, the
/// kernel's), 1 = W^T W and its Householder tridiagonalization (Eigen::Tridiagonalization),
/// 2 = W^T W and SelfAdjointEigenSolver, eigenvalues only (tridiagonalization + implicit
/// symmetric QR: the kernel's fallback), 3 = W^T W and extreme_eigenvalues (the kernel's
/// first choice); the same doubles the slower way: 4 = Eigen's PartialPivLU determinant,
/// 5 = W^T W and extreme_eigenvalues_by_boost (Boost's halley_iterate per extreme).
void BM_KernelRowPart(benchmark::State& state) {
  const auto row = kernel_row();
  const auto part = state.range(0);
  for (auto _ : state) {
    for (const auto& W : row) {
      switch (part) {
        case 0:
          benchmark::DoNotOptimize(sg::lu_determinant(W));
          break;
        case 1: {
          const Eigen::Tridiagonalization<sg::Mat6<double>> tri(W.transpose() * W);
          benchmark::DoNotOptimize(tri.packedMatrix().data());
          break;
        }
        case 2: {
          const Eigen::SelfAdjointEigenSolver<sg::Mat6<double>> eig(W.transpose() * W,
                                                                    Eigen::EigenvaluesOnly);
          benchmark::DoNotOptimize(eig.eigenvalues().data());
          break;
        }
        case 3:
          benchmark::DoNotOptimize(sg::extreme_eigenvalues(W.transpose() * W));
          break;
        case 4:
          benchmark::DoNotOptimize(W.partialPivLu().determinant());
          break;
        default:
          benchmark::DoNotOptimize(sg::extreme_eigenvalues_by_boost(W.transpose() * W));
      }
    }
  }
  state.SetItemsProcessed(state.iterations() * 400);
}
BENCHMARK(BM_KernelRowPart)->DenseRange(0, 5);

void BM_AnalyseFast(benchmark::State& state) {
  const asmc::HexapodParameters p;
  const asmc::Hexapod h(p);
  asmc::VecN<double> q(6);
  q << 0.01, -0.02, 0.41, 0.01, 0.02, 0.3;
  const double L = p.geometry.characteristic_length();
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.data());
    auto a = sg::analyse_fast(h, q, L);
    benchmark::DoNotOptimize(a);
  }
}
BENCHMARK(BM_AnalyseFast);

void BM_AnalysePose(benchmark::State& state) {
  const asmc::HexapodParameters p;
  const asmc::Hexapod h(p);
  asmc::VecN<double> q(6);
  q << 0.01, -0.02, 0.41, 0.01, 0.02, 0.3;
  const double L = p.geometry.characteristic_length();
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.data());
    auto a = sg::analyse_pose(h, q, L);
    benchmark::DoNotOptimize(a.det);
  }
}
BENCHMARK(BM_AnalysePose);

}  // namespace

BENCHMARK_MAIN();
