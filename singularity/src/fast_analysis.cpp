// SPDX-License-Identifier: GPL-3.0-or-later
// The map's per-pose kernel: det W, sigma_min and sigma_max of the unit-consistent line
// matrix, without allocation (docs/singularity.md, "The fast kernel").
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>

#include "asmc/singularity/analyser.hpp"
#include "asmc/singularity/extreme_eigenvalues.hpp"

namespace asmc::singularity {
namespace {

/// Extreme eigenvalues of the symmetric G: Halley's iteration with Sturm certificates
/// (extreme_eigenvalues), else Eigen's symmetric QR solver, eigenvalues only. False: not
/// converged.
bool gram_extremes(const Mat6<double>& G, double& lmin, double& lmax, FastWorkspace& ws) {
  const ExtremeEigenvalues e = extreme_eigenvalues(G);
  lmin = e.min;
  lmax = e.max;
  if (e.certified) return true;
  ++ws.qr_solves;
  const Eigen::SelfAdjointEigenSolver<Mat6<double>> eig(G, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return false;
  lmin = eig.eigenvalues()(0);
  lmax = eig.eigenvalues()(5);
  return true;
}

}  // namespace

namespace {

/// Step k of lu_determinant's elimination on m (k and the trip counts known at compile time,
/// so the loops unroll).
template <int k>
void eliminate(Mat6<double>& m, int& swaps) {
  int pivot = k;
  double largest = std::abs(m(k, k));
#pragma GCC unroll 6
  for (int i = k + 1; i < 6; ++i) {
    const double a = std::abs(m(i, k));
    pivot = a > largest ? i : pivot;
    largest = a > largest ? a : largest;
  }
  if (largest != 0) {
    if (pivot != k) {
      m.row(k).swap(m.row(pivot));
      ++swaps;
    }
#pragma GCC unroll 6
    for (int i = k + 1; i < 6; ++i) m(i, k) /= m(k, k);
  }
#pragma GCC unroll 6
  for (int j = k + 1; j < 6; ++j)
#pragma GCC unroll 6
    for (int i = k + 1; i < 6; ++i) m(i, j) -= m(i, k) * m(k, j);
  if constexpr (k < 4) eliminate<k + 1>(m, swaps);
}

}  // namespace

double lu_determinant(const Mat6<double>& W) {
  Mat6<double> m = W;
  int swaps = 0;
  eliminate<0>(m, swaps);
  const double product = (m(0, 0) * (m(1, 1) * m(2, 2))) * (m(3, 3) * (m(4, 4) * m(5, 5)));
  return (swaps % 2 != 0 ? -1.0 : 1.0) * product;
}

FastAnalysis analyse_fast_lines(const Mat6<double>& W, FastWorkspace& ws) {
  FastAnalysis r{};
  r.det = lu_determinant(W);
  double lmin = 0, lmax = 0;
  const bool ok = gram_extremes(W.transpose() * W, lmin, lmax, ws);
  r.sigma_min = std::sqrt(std::max(lmin, 0.0));
  r.sigma_max = std::sqrt(std::max(lmax, 0.0));
  if (ok && !(r.sigma_min < fast_gram_ratio * r.sigma_max)) return r;
  // W^T W has squared the condition number: the singular values of W itself (dynamic size
  // with a fixed capacity: no allocation; the fixed-size 6x6 JacobiSVD trips a false GCC 12
  // warning)
  ++ws.fallbacks;
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> Wd = W;
  const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>> svd(Wd);
  r.sigma_max = svd.singularValues()(0);
  r.sigma_min = svd.singularValues()(5);
  return r;
}

FastAnalysis analyse_fast(const Hexapod& h, const VecN<double>& q, double length,
                          FastWorkspace& ws) {
  FastAnalysis r =
      analyse_fast_lines(leg_line_matrix<double>(h, q, LineForm::UnitConsistent, length), ws);
  r.rate_map_det = hexapod_rate_map_determinant<double>(h.orientation(), q.tail<3>());
  return r;
}

FastAnalysis analyse_fast(const Hexapod& h, const VecN<double>& q, double length) {
  FastWorkspace ws;
  return analyse_fast(h, q, length, ws);
}

}  // namespace asmc::singularity
