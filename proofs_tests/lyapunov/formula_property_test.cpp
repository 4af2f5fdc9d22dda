// SPDX-License-Identifier: GPL-3.0-or-later
// A user's problem by formulas: V = (x^2 + y^2)/2 for x' = -x + y^3... with a known answer.
#include "asmc/lyapunov/formula_property.hpp"
#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc_test/rc.hpp"

using namespace asmc;
using namespace asmc::lyapunov;

TEST_CASE(
    "(2.3) formula problem: V' = -x^2 + x y - y^2 + ... decreases off the origin only inside r < 1",
    "[eq2.3][lyapunov][formula]") {
  // x' = -x + y (x^2 + y^2), y' = -y - x (x^2 + y^2) ... V' = -(x^2 + y^2) + 0 for this system,
  // so take the radial system x' = x (r2 - 1), y' = y (r2 - 1), r2 = x^2 + y^2:
  // V' = r2 (r2 - 1), normalized by r2: r2 - 1 < 0 exactly inside the unit disc.
  rc::prop("certified on [1/10, b]^2 when 2 b^2 < 1, refuted when b^2 + (1/10)^2 > 1", [] {
    const double b = *asmc_test::in_range(0.3, 1.2);
    RC_PRE(std::abs(2 * b * b - 1) > 0.05 && std::abs(b * b + 0.01 - 1) > 0.05);
    IntervalVector box(2);
    box << Interval(0.1, b), Interval(0.1, b);
    const auto prop =
        make_formula_property("radial", {"x", "y"}, box, {{"x^2 + y^2 - 1", ""}}, true, "test");
    BnbSettings s;
    s.max_boxes = 20000;
    s.keep_leaves = false;
    const auto r = verify(prop, s);
    if (2 * b * b < 1) {
      RC_ASSERT(r.verdict == Verdict::Certified);
    } else if (b * b + 0.01 > 1) {
      RC_ASSERT(r.verdict == Verdict::Refuted);
      const auto p = r.counterexample->point;
      RC_ASSERT(p(0) * p(0) + p(1) * p(1) >= 1.0);
    } else {
      // the corner (b, b) is outside the disc: refuted as well
      RC_ASSERT(r.verdict == Verdict::Refuted);
    }
  });
}

TEST_CASE("formula problem: a claim restricted by `where` and bad formulas",
          "[lyapunov][formula]") {
  IntervalVector box(1);
  box << Interval(-2.0, 2.0);
  // x * (-x) < 0 wherever x != 0: restrict to x > 0 and to -x > 0 separately
  const auto ok =
      make_formula_property("1d", {"x"}, box, {{"-x*x", "x"}, {"-x*x", "-x"}}, true, "t");
  BnbSettings s;
  s.max_boxes = 2000;
  s.min_width = 1e-3;
  const auto r = verify(ok, s);
  CHECK(r.verdict == Verdict::Undecided);  // boxes touching x = 0 stay undecided
  CHECK(!r.counterexample);
  CHECK(r.certified_fraction > 0.99);
  CHECK_THROWS_AS(
      make_formula_property("bad", {"x"}, box, {{"x +* 1", ""}}, true, "t.toml: formula.claims"),
      InputError);
  CHECK_THROWS_AS(
      make_formula_property("bad", {"x"}, box, {{"y", ""}}, true, "t.toml: formula.claims"),
      InputError);
}
