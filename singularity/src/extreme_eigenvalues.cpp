// SPDX-License-Identifier: GPL-3.0-or-later
// Extreme eigenvalues of a symmetric 6x6 matrix (docs/singularity.md, "The fast kernel").
#include "asmc/singularity/extreme_eigenvalues.hpp"

#include <Eigen/Eigenvalues>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

namespace asmc::singularity {
namespace {

/// The symmetric tridiagonal T = Q^T G Q of G's Householder reduction: diagonal a,
/// squared off-diagonal b2.
struct Tridiagonal {
  Eigen::Matrix<double, 6, 1> a;
  Eigen::Matrix<double, 5, 1> b2;
};

/// det(T - x I) and its first two x-derivatives, by the three-term recurrence of the leading
/// minors.
std::tuple<double, double, double> characteristic(const Tridiagonal& t, double x) {
  double p0 = 1, p1 = t.a(0) - x, d0 = 0, d1 = -1, s0 = 0, s1 = 0;
  for (int k = 1; k < 6; ++k) {
    const double c = t.a(k) - x, b2 = t.b2(k - 1);
    const double p2 = c * p1 - b2 * p0, d2 = c * d1 - p1 - b2 * d0, s2 = c * s1 - 2 * d1 - b2 * s0;
    p0 = std::exchange(p1, p2);
    d0 = std::exchange(d1, d2);
    s0 = std::exchange(s1, s2);
  }
  return {p1, d1, s1};
}

/// Number of eigenvalues of T below x: the negative pivots of T - x I = L D L^T (Sturm).
/// -1 for a NaN x, which no certificate accepts.
int eigenvalues_below(const Tridiagonal& t, double x) {
  if (std::isnan(x)) return -1;
  int count = 0;
  double d = 1;
  for (int k = 0; k < 6; ++k) {
    d = t.a(k) - x - (k > 0 ? t.b2(k - 1) / d : 0.0);
    if (d == 0) d = -std::numeric_limits<double>::min();  // x is an eigenvalue: count it
    count += d < 0;
  }
  return count;
}

/// Laguerre's bound: from x beyond every eigenvalue of T (below them all when towards = +1,
/// above when -1), a point nearer to the extreme eigenvalue and still not past it.
double laguerre_bound(const Tridiagonal& t, double x, int towards) {
  constexpr double n = 6;
  const auto [p, d, s] = characteristic(t, x);
  if (p == 0) return x;
  const double g = d / p, h = g * g - s / p;
  const double root = std::sqrt(std::max((n - 1) * (n * h - g * g), 0.0));
  return towards > 0 ? x + n / (root - g) : x - n / (root + g);
}

/// The eigenvalue of T next to `outside` (none beyond it) by Boost's Halley iteration on
/// det(T - x I), bracketed by `inside` (a diagonal entry of T: a Rayleigh quotient, so not
/// beyond the extreme eigenvalue); NaN when it does not converge.
double extreme_eigenvalue(const Tridiagonal& t, double outside, double inside) {
  constexpr std::uintmax_t max_iterations = 40;
  if (!(outside != inside)) return inside;
  std::uintmax_t iterations = max_iterations;
  try {
    const auto f = [&](double x) { return characteristic(t, x); };
    const double x = boost::math::tools::halley_iterate(f, outside, std::min(outside, inside),
                                                        std::max(outside, inside), 50, iterations);
    return iterations < max_iterations ? x : std::numeric_limits<double>::quiet_NaN();
  } catch (const boost::math::evaluation_error&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace

ExtremeEigenvalues extreme_eigenvalues(const Mat6<double>& G) {
  const Eigen::Tridiagonalization<Mat6<double>> tri(G);
  const Tridiagonal t{tri.diagonal(), tri.subDiagonal().array().square()};
  const Eigen::Matrix<double, 5, 1> b = tri.subDiagonal().cwiseAbs();
  Eigen::Matrix<double, 6, 1> radius = Eigen::Matrix<double, 6, 1>::Zero();
  radius.head<5>() += b;
  radius.tail<5>() += b;
  const double lower = (t.a - radius).minCoeff(), upper = (t.a + radius).maxCoeff();
  ExtremeEigenvalues e;
  e.min = extreme_eigenvalue(t, laguerre_bound(t, lower, +1), t.a.minCoeff());
  e.max = extreme_eigenvalue(t, laguerre_bound(t, upper, -1), t.a.maxCoeff());
  // the counts are exact for a matrix within a few eps |T| of T (Kahan's backward analysis)
  e.margin =
      64 * std::numeric_limits<double>::epsilon() * std::max(std::abs(lower), std::abs(upper));
  e.certified =
      eigenvalues_below(t, e.min - e.margin) == 0 && eigenvalues_below(t, e.min + e.margin) >= 1 &&
      eigenvalues_below(t, e.max - e.margin) <= 5 && eigenvalues_below(t, e.max + e.margin) == 6;
  return e;
}

}  // namespace asmc::singularity
