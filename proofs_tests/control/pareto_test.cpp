// SPDX-License-Identifier: GPL-3.0-or-later
// Pareto tuning of p1, p2 (3.2.3): the set is non-dominated, the utopia point is below the
// curve, and the optimum is the point of the set nearest to the utopia point.
#include <algorithm>
#include <cmath>

#include "asmc/common/errors.hpp"
#include "asmc/control/pareto.hpp"
#include "closed_loop.hpp"

using asmc_test::in_range;

TEST_CASE("(3.28) Pareto set, utopia point and its projection",
          "[eq3.28][eq3.16][eq3.17][control][pareto]") {
  asmc_test::prop_cases("random parameters around Table 2", 30, [] {
    asmc::ParetoParams p;
    p.p0 = *in_range(0.05, 0.6);
    p.eps = *in_range(0.1, 2);
    p.alpha = *in_range(1, 100);
    p.xi_plus = *in_range(0, 20);
    p.gamma = *in_range(1.5, 100);
    p.L_f = *in_range(0.1, 40);
    p.n = *rc::gen::inRange(1, 7);
    p.r2_factor =
        *rc::gen::arbitrary<bool>() ? asmc::EpsilonFactor::Power : asmc::EpsilonFactor::Product;
    p.normalize = *rc::gen::arbitrary<bool>();
    p.grid = 2000;
    const auto r = asmc::compute_pareto(p);
    RC_ASSERT(!r.pareto_set.empty());
    // The set is computed on a grid: an off-grid sample may beat a grid point by at most
    // what F moves within one grid cell around it, so that is the allowed slack.
    const double step = (1 - p.p0) / (p.grid - 1);
    const double lo = 1e-6 * (1 - p.p0), hi = (1 - p.p0) * (1 - 1e-6);
    auto cell_slack = [&](auto F, double x) {
      const double f = F(p, x);
      return std::max(std::abs(F(p, std::min(x + step, hi)) - f),
                      std::abs(F(p, std::max(x - step, lo)) - f));
    };
    for (int j = 0; j < 200; ++j) {
      const double x = (1 - p.p0) * *in_range(1e-4, 1 - 1e-4);
      const double f1 = asmc::compute_pareto_F1(p, x), f2 = asmc::compute_pareto_F2(p, x);
      RC_ASSERT(f1 >= r.utopia_F1 * (1 - 1e-9));
      RC_ASSERT(f2 >= r.utopia_F2 * (1 - 1e-9));
      const double s1 = cell_slack(asmc::compute_pareto_F1, x);
      const double s2 = cell_slack(asmc::compute_pareto_F2, x);
      for (const auto& q : r.pareto_set)  // no sample dominates a Pareto point beyond a cell
        RC_ASSERT(!(f1 < q.F1 * (1 - 1e-9) - s1 && f2 < q.F2 * (1 - 1e-9) - s2));
    }
    RC_ASSERT(std::abs(r.optimum.p1 + r.optimum.p2 + p.p0 - 1) <= 1e-12);
    const double d_opt = std::hypot(r.optimum.F1 - r.utopia_F1, r.optimum.F2 - r.utopia_F2);
    if (!p.normalize)
      for (const auto& q : r.pareto_set)
        RC_ASSERT(d_opt <= std::hypot(q.F1 - r.utopia_F1, q.F2 - r.utopia_F2) * (1 + 1e-9) + 1e-12);
  });
}

TEST_CASE("(3.28) Pareto tuning refuses p0 outside (0, 1) and gamma <= 1",
          "[eq3.28][control][pareto]") {
  asmc::ParetoParams p;
  p.p0 = 1.0;
  CHECK_THROWS_AS(asmc::compute_pareto(p), asmc::InputError);
  p.p0 = 0.2;
  p.gamma = 1.0;
  CHECK_THROWS_AS(asmc::compute_pareto(p), asmc::InputError);
}
