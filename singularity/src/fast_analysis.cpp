// SPDX-License-Identifier: GPL-3.0-or-later
// The map's per-pose kernel: det W, sigma_min and sigma_max of the unit-consistent line
// matrix, without allocation (docs/singularity.md, "The fast kernel").
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <cstddef>

#include "asmc/singularity/analyser.hpp"

// LAPACK (Debian liblapack-dev, the reference implementation or any liblapack.so.3
// alternative): all eigenvalues of a symmetric tridiagonal matrix by the Pal-Walker-Kahan
// root-free QL/QR algorithm. d (n) is overwritten by the eigenvalues in ascending order, e
// (n - 1) is destroyed; info > 0: not converged within 30 n iterations.
extern "C" void dsterf_(const int* n, double* d, double* e, int* info);

namespace asmc::singularity {
namespace {

/// Extreme eigenvalues of the symmetric G: Eigen's Householder tridiagonalization, then
/// LAPACK dsterf on the tridiagonal (eigenvalues only). False: dsterf did not converge.
bool gram_extremes(const Mat6<double>& G, double& lmin, double& lmax) {
  const Eigen::Tridiagonalization<Mat6<double>> tri(G);
  Eigen::Matrix<double, 6, 1> d = tri.diagonal();
  Eigen::Matrix<double, 5, 1> e = tri.subDiagonal();
  const int n = 6;
  int info = 0;
  dsterf_(&n, d.data(), e.data(), &info);
  lmin = d(0);
  lmax = d(5);
  return info == 0;
}

}  // namespace

FastAnalysis analyse_fast_lines(const Mat6<double>& W, FastWorkspace& ws) {
  FastAnalysis r{};
  r.det = W.partialPivLu().determinant();
  double lmin = 0, lmax = 0;
  const bool ok = gram_extremes(W.transpose() * W, lmin, lmax);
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
