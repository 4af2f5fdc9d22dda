// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 17: MarginProperty differentiates boxes of at most kTinyGradient variables with
// IntervalAutoDiffN<kTinyGradient> (5 intervals a scalar instead of 9). The SMC margins of a
// 1-dof linear plant over such boxes must come out bit for bit as with kSmallGradient and with
// heap-stored gradients (values and derivative enclosures), for both claims and both signs of
// sigma, with K, B non-zero so that the plant's products carry derivatives.
#include <catch2/catch.hpp>
#include <cmath>

#include "asmc/lyapunov/property.hpp"
#include "asmc/lyapunov/smc_properties.hpp"
#include "double_integrator.hpp"

using namespace asmc;
using namespace asmc::lyapunov;

namespace {

using Linear1 = asmc_test::LinearFactory1;

bool same(const Interval& a, const Interval& b) {
  const auto eq = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  return eq(a.lower(), b.lower()) && eq(a.upper(), b.upper());
}

/// The margins of f over box in AutoDiff with gradients of size Max (Eigen::Dynamic: heap),
/// the box's components only.
template <int Max>
std::vector<std::vector<Interval>> margins(const SmcMargins<Linear1>& f,
                                           const IntervalVector& box) {
  Eigen::Matrix<IntervalAutoDiffN<Max>, Eigen::Dynamic, 1> vars;
  make_independent_into(box, vars);
  MarginSet<IntervalAutoDiffN<Max>> out;
  f(vars, out);
  std::vector<std::vector<Interval>> m;
  for (const auto& e : out.entries) {
    std::vector<Interval> row{e.margin.value()};
    const auto& d = e.margin.derivatives();
    for (Eigen::Index i = 0; i < box.size(); ++i)  // heap: a constant has no derivatives
      row.push_back(i < d.size() ? d(i) : Interval(0.0));
    for (Eigen::Index i = box.size(); i < d.size(); ++i)
      CHECK(exactly_zero(d(i)));  // an in-place gradient's unused components stay zero
    m.push_back(row);
  }
  return m;
}

bool same(const std::vector<std::vector<Interval>>& a,
          const std::vector<std::vector<Interval>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t j = 0; j < a.size(); ++j) {
    if (a[j].size() != b[j].size()) return false;
    for (std::size_t i = 0; i < a[j].size(); ++i)
      if (!same(a[j][i], b[j][i])) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("interval AutoDiff: 4-variable SMC boxes, in-place 4 = in-place 8 = heap gradients",
          "[lyapunov]") {
  STATIC_REQUIRE(kTinyGradient == 4);
  for (const SmcClaim claim : {SmcClaim::SlidingExistence, SmcClaim::LyapunovDecrease}) {
    const SmcLawData law{Eigen::VectorXd::Constant(1, 1.5), Eigen::VectorXd::Zero(1), false,
                         claim == SmcClaim::LyapunovDecrease};
    const SmcMargins<Linear1> f{1, claim, law, Linear1{0.5, -0.25, 2.0}};
    int compared = 0;
    for (int k = 0; k < 60; ++k) {
      const double t = 0.05 * k;
      IntervalVector box(4);  // x1, x2, xi, k: sigma of either sign or straddling 0
      box << Interval(-1.0 + t * 0.6, -0.9 + t * 0.65), Interval(0.4 - t * 0.4, 0.5 - t * 0.3),
          Interval(-0.3, 0.2 + 0.01 * k), Interval(1.0 + t, 1.2 + t);
      const auto tiny = margins<kTinyGradient>(f, box);
      CHECK(same(tiny, margins<kSmallGradient>(f, box)));
      CHECK(same(tiny, margins<Eigen::Dynamic>(f, box)));
      compared += static_cast<int>(tiny.size());
    }
    CHECK(compared >= 60);
  }
}
