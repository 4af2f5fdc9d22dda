// SPDX-License-Identifier: GPL-3.0-or-later
// The same law templates evaluated with intervals enclose their double values over a box
// (STYLE A.10: one generic body, several scalars).
#include <cmath>

#include "asmc/control/conventional_smc.hpp"
#include "asmc/control/equivalent_adaptation.hpp"
#include "asmc/control/super_twisting.hpp"
#include "asmc/scalar/interval.hpp"
#include "closed_loop.hpp"

using asmc::Interval;
using asmc_test::in_range;

namespace {
Interval box(double c, double r) {
  return asmc::make_interval(c - r, c + r);
}
}  // namespace

TEST_CASE("(2.17) projected gain rate: the interval evaluation encloses every point of the box",
          "[eq2.17][control][interval]") {
  rc::prop("box around (k, theta), points inside", [] {
    const double mu = *in_range(0.1, 1), kp = mu + *in_range(0.5, 5), g0 = *in_range(0.5, 5);
    const double kc = *in_range(mu - 0.2, kp + 0.2), tc = *in_range(-0.3, 0.3);
    const double kr = *in_range(0, 0.3), tr = *in_range(0, 0.3);
    const asmc::EquivalentAdaptationParams<Interval> pi{Interval(g0), Interval(mu), Interval(kp),
                                                        Interval(0.9), Interval(0.01)};
    const asmc::EquivalentAdaptationParams<double> pd{g0, mu, kp, 0.9, 0.01};
    const Interval enclosure = asmc::compute_gain_rate(pi, box(kc, kr), box(tc, tr));
    for (int j = 0; j < 20; ++j) {
      const double k = kc + kr * *in_range(-1, 1), th = tc + tr * *in_range(-1, 1);
      RC_ASSERT(asmc::contains(enclosure, asmc::compute_gain_rate(pd, k, th)));
    }
  });
}

TEST_CASE("(2.2)/(2.4) sigma and Sign over a box; (3.17) mu-zone enclosure",
          "[eq2.4][eq3.17][control][interval]") {
  rc::prop("random boxes", [] {
    const int n = *rc::gen::inRange(1, 4);
    asmc::VecN<Interval> x1(n), x2(n), c(n), t(n);
    asmc::VecN<double> x1d(n), x2d(n), cd(n), td(n);
    for (int i = 0; i < n; ++i) {
      x1d(i) = *in_range(-1, 1);
      x2d(i) = *in_range(-1, 1);
      cd(i) = *in_range(0.5, 2);
      td(i) = 0;
      x1(i) = box(x1d(i), 0.1);
      x2(i) = Interval(x2d(i));
      c(i) = Interval(cd(i));
      t(i) = Interval(0.0);
    }
    const auto sig = asmc::compute_sigma<Interval>(x1, x2, c, t);
    const auto sgn = asmc::compute_sign(sig);
    const auto sigd = asmc::compute_sigma<double>(x1d, x2d, cd, td);
    for (int i = 0; i < n; ++i) {
      RC_ASSERT(asmc::contains(sig(i), sigd(i)));
      RC_ASSERT(asmc::contains(sgn(i), asmc::sign(sigd(i))));
      if (asmc::contains(sig(i), 0.0)) RC_ASSERT(sgn(i).lower() == -1.0 && sgn(i).upper() == 1.0);
    }
    asmc::SuperTwistingParams<double> pd;
    pd.p0 = 0.2;
    pd.p1 = *in_range(0.05, 0.7);
    pd.p2 = 0.8 - pd.p1;
    pd.alpha = *in_range(1, 100);
    pd.gamma = *in_range(2, 100);
    pd.eps = *in_range(0.1, 1);
    pd.e2_plus = *in_range(0, 40);
    pd.L_f = *in_range(0, 20);
    pd.xi_plus = *in_range(0, 10);
    asmc::SuperTwistingParams<Interval> pi;
    pi.p0 = Interval(pd.p0);
    pi.p1 = Interval(pd.p1);
    pi.p2 = Interval(pd.p2);
    pi.alpha = Interval(pd.alpha);
    pi.gamma = Interval(pd.gamma);
    pi.eps = Interval(pd.eps);
    pi.e2_plus = Interval(pd.e2_plus);
    pi.L_f = Interval(pd.L_f);
    pi.xi_plus = Interval(pd.xi_plus);
    const Interval mu = asmc::compute_mu_zone(pi, n);
    RC_ASSERT(asmc::contains(mu, asmc::compute_mu_zone(pd, n)));
    RC_ASSERT(boost::numeric::width(mu) <= 1e-12 * (1 + std::abs(mu.upper())));
  });
}
