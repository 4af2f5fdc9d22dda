// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/lyapunov/smc_properties.hpp"

#include "asmc/lyapunov/adaptive_condition.hpp"

#include <algorithm>

namespace asmc::lyapunov {

std::vector<std::string> smc_variable_names(int n, const std::vector<std::string>& params,
                                            const std::vector<std::string>& coordinates) {
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i)
    names.push_back(coordinates.size() == static_cast<std::size_t>(n)
                        ? coordinates[i]
                        : "x1_" + std::to_string(i + 1));
  for (int i = 0; i < n; ++i)
    names.push_back(coordinates.size() == static_cast<std::size_t>(n)
                        ? "d" + coordinates[i]
                        : "x2_" + std::to_string(i + 1));
  for (int i = 0; i < n; ++i) names.push_back("xi_" + std::to_string(i + 1));
  names.insert(names.end(), params.begin(), params.end());
  return names;
}

std::vector<std::string> adaptive_condition_variable_names(
    int n, const std::vector<std::string>& coordinates) {
  std::vector<std::string> names = smc_variable_names(n, {}, coordinates);
  for (int i = 0; i < n; ++i) names.push_back("dxi_" + std::to_string(i + 1));
  for (const char* p : {"gamma0", "mu", "varrho"}) names.emplace_back(p);
  return names;
}

ReachingTimeBound compute_reaching_time_bound(const IntervalVector& x1_box,
                                              const IntervalVector& x2_box,
                                              const Eigen::VectorXd& c,
                                              const Eigen::VectorXd& x1_target, const Interval& rho,
                                              int refine) {
  check_interval_rounding();
  const Eigen::Index n = x1_box.size();
  IntervalVector box(2 * n);
  box << x1_box, x2_box;
  std::vector<int> parts(2 * n, 1);
  long cells = 1;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    if (boost::numeric::width(box(i)) > 0 && cells * (1L << refine) <= (1L << 16)) {
      parts[i] = 1 << refine;
      cells *= parts[i];
    }
  }
  ReachingTimeBound out;
  out.cells = cells;
  out.upper = 0;
  out.lower = 0;
  std::vector<int> idx(2 * n, 0);
  for (long cell = 0; cell < cells; ++cell) {
    long rem = cell;
    IntervalVector sub(2 * n);
    Eigen::VectorXd corner(2 * n);
    for (Eigen::Index i = 0; i < 2 * n; ++i) {
      idx[i] = static_cast<int>(rem % parts[i]);
      rem /= parts[i];
      const double lo = box(i).lower(), w = boost::numeric::width(box(i));
      const double a = lo + w * idx[i] / parts[i];
      const double b = idx[i] + 1 == parts[i] ? box(i).upper() : lo + w * (idx[i] + 1) / parts[i];
      sub(i) = Interval(std::min(a, b), std::max(a, b));
      corner(i) = a;
    }
    Interval norm2(0.0);
    double dnorm2 = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Interval s = sub(n + i) + Interval(c(i)) * (sub(i) - Interval(x1_target(i)));
      norm2 += boost::numeric::square(s);
      const double ds = corner(n + i) + c(i) * (corner(i) - x1_target(i));
      dnorm2 += ds * ds;
    }
    const Interval T = boost::numeric::sqrt(norm2) / rho;
    out.upper = std::max(out.upper, T.upper());
    out.lower = std::max(out.lower, std::sqrt(dnorm2) / rho.upper());
  }
  out.lower = std::min(out.lower, out.upper);
  return out;
}

}  // namespace asmc::lyapunov
