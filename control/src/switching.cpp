// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/control/switching.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "asmc/common/errors.hpp"

namespace asmc {
namespace {

/// Residual of the optimality conditions: y = b - W s must vanish where |s_i| < 1 and point
/// outward (y_i s_i >= 0) where s_i = +-1. Scaled by the size of b and W.
double kkt_residual(const VecN<double>& b, const MatN<double>& W, const VecN<double>& s) {
  const VecN<double> y = b - W * s;
  double r = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (std::abs(s(i)) > 1.0) return HUGE_VAL;
    if (s(i) >= 1.0)
      r = std::max(r, -y(i));
    else if (s(i) <= -1.0)
      r = std::max(r, y(i));
    else
      r = std::max(r, std::abs(y(i)));
  }
  return r;
}

double kkt_tolerance(const VecN<double>& b, const MatN<double>& W) {
  return 1e-12 * (b.cwiseAbs().maxCoeff() + W.cwiseAbs().maxCoeff());
}

/// Primal-dual active set: fix s_i = +-1 where s_i + y_i / W_ii leaves [-1, 1], solve the
/// rest exactly, repeat until the active sets repeat. Finite for the usual cases; may cycle.
bool active_set(const VecN<double>& b, const MatN<double>& W, VecN<double>& s, int& iterations) {
  const Eigen::Index n = b.size();
  std::vector<int> state(n, 2), previous;  // -1, +1 active; 0 free; 2 unset
  s = VecN<double>::Zero(n);
  for (iterations = 1; iterations <= 4 * n + 8; ++iterations) {
    const VecN<double> y = b - W * s;
    previous = state;
    std::vector<Eigen::Index> free;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double trial = s(i) + y(i) / W(i, i);
      state[i] = trial > 1.0 ? 1 : trial < -1.0 ? -1 : 0;
      if (state[i] == 0) free.push_back(i);
    }
    if (state == previous) return kkt_residual(b, W, s) <= kkt_tolerance(b, W);
    VecN<double> next(n);
    for (Eigen::Index i = 0; i < n; ++i) next(i) = state[i] == 0 ? 0.0 : double(state[i]);
    if (!free.empty()) {
      const auto m = static_cast<Eigen::Index>(free.size());
      MatN<double> Wff(m, m);
      VecN<double> rhs(m);
      for (Eigen::Index a = 0; a < m; ++a) {
        rhs(a) = b(free[a]) - W.row(free[a]).dot(next);
        for (Eigen::Index c = 0; c < m; ++c) Wff(a, c) = W(free[a], free[c]);
      }
      const Eigen::LDLT<MatN<double>> ldlt(Wff);
      if (ldlt.info() != Eigen::Success) return false;
      const VecN<double> sf = ldlt.solve(rhs);
      for (Eigen::Index a = 0; a < m; ++a) next(free[a]) = sf(a);
    }
    s = next;
  }
  return false;
}

/// Projected Gauss-Seidel: converges for symmetric W with a positive diagonal.
bool projected_gauss_seidel(const VecN<double>& b, const MatN<double>& W, VecN<double>& s,
                            int& iterations) {
  const double tol = kkt_tolerance(b, W);
  s = s.cwiseMax(-1.0).cwiseMin(1.0);
  for (iterations = 1; iterations <= 100000; ++iterations) {
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      const double r = b(i) - W.row(i).dot(s) + W(i, i) * s(i);
      s(i) = std::clamp(r / W(i, i), -1.0, 1.0);
    }
    if (kkt_residual(b, W, s) <= tol) return true;
  }
  return false;
}

}  // namespace

ImplicitSwitchingResult compute_implicit_switching_coupled(const VecN<double>& b,
                                                           const MatN<double>& W) {
  if (W.rows() != b.size() || W.cols() != b.size())
    throw NumericalFailure("implicit switching: W must be n x n with n = size of sigma");
  for (Eigen::Index i = 0; i < b.size(); ++i)
    if (!(W(i, i) > 0.0))
      throw NumericalFailure("implicit switching: W has a non-positive diagonal entry " +
                             std::to_string(W(i, i)));
  ImplicitSwitchingResult r;
  if (active_set(b, W, r.s, r.iterations)) return r;
  r.fallback = true;
  if (projected_gauss_seidel(b, W, r.s, r.iterations)) return r;
  throw NumericalFailure("implicit switching: no solution of s in Sign(sigma_tilde - W s) found");
}

}  // namespace asmc
