// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/control/pareto.hpp"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <limits>
#include <tuple>

#include "asmc/common/errors.hpp"

namespace asmc {
namespace {

double factor(EpsilonFactor f, double eps) {
  return f == EpsilonFactor::Power ? std::pow(eps, 10.0 / 27.0) : 10.0 * eps / 27.0;
}

struct Coefficients {
  double r1, r2, r3;
};

Coefficients coefficients(const ParetoParams& p) {
  const double g1 = p.gamma - 1.0;
  return {std::sqrt(2.0) / g1,
          2.0 * std::sqrt(p.L_f) / g1 + (p.alpha * std::sqrt(2.0 * p.n) + 2.0 * p.xi_plus) /
                                            (g1 * factor(p.r2_factor, p.eps)),
          216.0 * std::sqrt(p.L_f) / (g1 * 10.0 * p.eps)};
}

/// Brent minimum of f over [a, b] (Boost.Math), with the interval ends as candidates too.
template <class F>
std::pair<double, double> minimize(F f, double a, double b) {
  const auto r = boost::math::tools::brent_find_minima(f, a, b, 40);
  std::pair<double, double> best{r.first, r.second};
  for (double x : {a, b})
    if (f(x) < best.second) best = {x, f(x)};
  return best;
}

}  // namespace

double compute_pareto_F1(const ParetoParams& p, double p1) {
  const auto c = coefficients(p);
  const double p2 = 1.0 - p.p0 - p1;
  const double A = std::sqrt(p1) * c.r1 + p2 / std::sqrt(p1) * c.r2;
  return A + std::sqrt(A * A + p2 / p1 * c.r3);
}

double compute_pareto_F2(const ParetoParams& p, double p1) {
  const double p2 = 1.0 - p.p0 - p1;
  const double F1 = compute_pareto_F1(p, p1);
  const double r4 = p.r4_form == R4Form::Printed
                        ? p.gamma * p.eps * std::sqrt(210.0) / 27.0 * std::sqrt(p1)
                        : 10.0 / 27.0 * p.eps * p.gamma * std::sqrt(p1 / 2.0);
  const double r5 =
      2.0 * (p2 * (p.alpha * std::sqrt(double(p.n)) + std::sqrt(2.0) * p.xi_plus) +
             std::sqrt(p2 / 2.0) + factor(p.r5_factor, p.eps) * (p1 + std::sqrt(2.0 * p.L_f) * p2));
  const double r6 = 4.0 * std::sqrt(2.0 * p.L_f) * p2;
  return r4 + r5 / F1 + r6 / (F1 * F1);
}

ParetoResult compute_pareto(const ParetoParams& p) {
  if (!(p.p0 > 0 && p.p0 < 1)) throw InputError("pareto: p0", "must lie in (0, 1)");
  if (!(p.gamma > 1)) throw InputError("pareto: gamma", "must be > 1");
  if (!(p.eps > 0)) throw InputError("pareto: eps", "must be > 0");
  if (p.n < 1) throw InputError("pareto: n", "must be >= 1");
  if (p.grid < 10) throw InputError("pareto: grid", "must be >= 10");
  const double lo = 1e-6 * (1 - p.p0), hi = (1 - p.p0) * (1 - 1e-6);
  ParetoResult r;
  auto F1 = [&](double x) { return compute_pareto_F1(p, x); };
  auto F2 = [&](double x) { return compute_pareto_F2(p, x); };
  std::tie(r.p1_min_F1, r.utopia_F1) = minimize(F1, lo, hi);
  std::tie(r.p1_min_F2, r.utopia_F2) = minimize(F2, lo, hi);

  std::vector<ParetoPoint> curve;
  for (int i = 0; i < p.grid; ++i) {
    const double x = lo + (hi - lo) * i / (p.grid - 1);
    curve.push_back({x, 1 - p.p0 - x, F1(x), F2(x)});
  }
  // non-dominated points: sweep by increasing F1, keep strictly decreasing F2
  std::vector<std::size_t> order(curve.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return curve[a].F1 < curve[b].F1; });
  std::vector<bool> keep(curve.size(), false);
  double best = std::numeric_limits<double>::infinity();
  for (auto i : order)
    if (curve[i].F2 < best) {
      best = curve[i].F2;
      keep[i] = true;
    }
  for (std::size_t i = 0; i < curve.size(); ++i)
    if (keep[i]) r.pareto_set.push_back(curve[i]);

  double s1 = 1, s2 = 1;
  if (p.normalize) {
    double m1 = r.utopia_F1, m2 = r.utopia_F2;
    for (const auto& q : r.pareto_set) {
      m1 = std::max(m1, q.F1);
      m2 = std::max(m2, q.F2);
    }
    s1 = m1 > r.utopia_F1 ? m1 - r.utopia_F1 : 1;
    s2 = m2 > r.utopia_F2 ? m2 - r.utopia_F2 : 1;
  }
  auto dist = [&](double x) {
    return std::hypot((F1(x) - r.utopia_F1) / s1, (F2(x) - r.utopia_F2) / s2);
  };
  std::size_t bi = 0;
  for (std::size_t i = 0; i < r.pareto_set.size(); ++i)
    if (dist(r.pareto_set[i].p1) < dist(r.pareto_set[bi].p1)) bi = i;
  // refine between the grid neighbours of the best Pareto sample
  const double step = (hi - lo) / (p.grid - 1);
  const double a = std::max(lo, r.pareto_set[bi].p1 - step),
               b = std::min(hi, r.pareto_set[bi].p1 + step);
  const auto [x, d] = minimize(dist, a, b);
  r.optimum = {x, 1 - p.p0 - x, F1(x), F2(x)};
  r.distance = d;
  return r;
}

}  // namespace asmc
