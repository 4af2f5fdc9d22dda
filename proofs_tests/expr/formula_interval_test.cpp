// SPDX-License-Identifier: GPL-3.0-or-later
// The same compiled formula in interval arithmetic encloses its double values (the scalar
// whose sign lives in namespace asmc is declared before formula.hpp, as documented there).
#include "asmc/scalar/interval.hpp"
// (order matters: interval.hpp first)
#include "asmc/expr/formula.hpp"
#include "asmc_test/rc.hpp"

using asmc::Interval;
using asmc::expr::Expression;

TEST_CASE("formula: interval evaluation encloses every point of the box",
          "[formula][expr][interval]") {
  const std::vector<std::string> s = {"x", "y"};
  const auto e = Expression::parse(
      "0.1*x^3 - sin(y)*exp(-x/2) + sqrt(1 + x^2)*cos(x*y) - abs(y)*sign(x - 0.3)", s, "w");
  const auto p = e.compile();
  rc::prop("f(point) in F(box)", [&] {
    const double x0 = *asmc_test::in_range(-2.0, 2.0), y0 = *asmc_test::in_range(-2.0, 2.0);
    const double r = *asmc_test::in_range(0.0, 0.5);
    const double tx = *asmc_test::in_range(0.0, 1.0), ty = *asmc_test::in_range(0.0, 1.0);
    const std::vector<Interval> box = {asmc::make_interval(x0 - r, x0 + r),
                                       asmc::make_interval(y0 - r, y0 + r)};
    const Interval F = p.eval<Interval>(box);
    const double x = x0 - r + 2 * r * tx, y = y0 - r + 2 * r * ty;
    const double f = p.eval<double>(std::vector<double>{x, y});
    RC_ASSERT(asmc::contains(F, f));
  });
  // a box straddling the switching line x = 0.3 gets the set-valued sign [-1, 1]
  const auto sg = Expression::parse("sign(x - 0.3)", s, "w").compile();
  const Interval g =
      sg.eval<Interval>(std::vector<Interval>{asmc::make_interval(0.0, 1.0), Interval(0.0)});
  CHECK(g.lower() == -1.0);
  CHECK(g.upper() == 1.0);
}
