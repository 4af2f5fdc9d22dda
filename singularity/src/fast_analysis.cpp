// SPDX-License-Identifier: GPL-3.0-or-later
// The map's per-pose kernel: det W, sigma_min and sigma_max of the unit-consistent line
// matrix, without allocation (docs/singularity.md, "The fast kernel").
#include <Eigen/Eigenvalues>
#include <Eigen/Jacobi>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "asmc/singularity/analyser.hpp"

namespace asmc::singularity {
namespace {

constexpr int kMaxSweeps = 10;

/// Cyclic Jacobi sweeps on the symmetric A (in place), rotations (Eigen::JacobiRotation)
/// accumulated in V. Converged when a sweep finds every off-diagonal entry below
/// 2 eps sqrt(|a_pp a_qq|) (the relative criterion: eigenvalues to working accuracy).
bool jacobi_sweeps(Mat6<double>& A, Mat6<double>& V, long& sweeps) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  const double floor = eps * eps * A.trace();
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    bool rotated = false;
    for (int p = 0; p < 5; ++p)
      for (int q = p + 1; q < 6; ++q) {
        const double off = std::abs(A(p, q));
        if (!(off > floor && off > 2 * eps * std::sqrt(std::abs(A(p, p) * A(q, q))))) continue;
        Eigen::JacobiRotation<double> j;
        j.makeJacobi(A, p, q);
        A.applyOnTheLeft(p, q, j.adjoint());
        A.applyOnTheRight(p, q, j);
        A(p, q) = A(q, p) = 0;
        V.applyOnTheRight(p, q, j);
        rotated = true;
      }
    ++sweeps;
    if (!rotated) return true;
  }
  return false;
}

/// Extreme eigenvalues of G = W^T W: warm Jacobi sweeps from ws.V, or (cold) Eigen's
/// symmetric QR solver, whose eigenvectors then start the next pose. False: not converged.
bool gram_extremes(const Mat6<double>& G, FastWorkspace& ws, double& lmin, double& lmax) {
  if (ws.warm && ws.warm_start) {
    Mat6<double> A = ws.V.transpose() * G * ws.V;
    ws.warm = jacobi_sweeps(A, ws.V, ws.sweeps);
    lmin = A.diagonal().minCoeff();
    lmax = A.diagonal().maxCoeff();
    return ws.warm;
  }
  Eigen::SelfAdjointEigenSolver<Mat6<double>> eig(
      G, ws.warm_start ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return false;
  ws.warm = ws.warm_start;
  if (ws.warm_start) ws.V = eig.eigenvectors();
  lmin = eig.eigenvalues()(0);
  lmax = eig.eigenvalues()(5);
  return true;
}

}  // namespace

FastAnalysis analyse_fast_lines(const Mat6<double>& W, FastWorkspace& ws) {
  FastAnalysis r{};
  r.det = W.partialPivLu().determinant();
  double lmin = 0, lmax = 0;
  const bool ok = gram_extremes(W.transpose() * W, ws, lmin, lmax);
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
  ws.warm_start = false;
  return analyse_fast(h, q, length, ws);
}

}  // namespace asmc::singularity
