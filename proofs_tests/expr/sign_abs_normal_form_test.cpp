// SPDX-License-Identifier: GPL-3.0-or-later
// The sign/abs normal form of formula claims (Expression::sign_abs_normal_form): the same
// function at every point, sign(x) = 0 at x = 0 included, and a form whose interval
// enclosure decides the literal sliding claim sigma sigma' + rho |sigma| <= 0 (2.3)-(2.4).
#include <cmath>

#include "asmc/scalar/interval.hpp"
// interval.hpp before formula.hpp: the evaluator finds sign() of intervals
#include "asmc/expr/formula.hpp"
#include "asmc_test/rc.hpp"

using asmc::Interval;
using asmc::expr::Expression;

namespace {
const std::vector<std::string> kSymbols = {"sigma", "k", "rho", "xi"};
// sigma' = -k Sign(sigma) + xi: the literal claim V' + rho |sigma| <= 0, V = sigma^2 / 2
const std::string kLiteral = "sigma*(-k*sign(sigma) + xi) + rho*abs(sigma)";
}  // namespace

TEST_CASE(
    "(2.3)-(2.4) sign/abs normal form: the literal claim becomes |sigma| (rho - k + sign(sigma) "
    "xi)",
    "[eq2.3][eq2.4][expr][formula]") {
  const Expression e = Expression::parse(kLiteral, kSymbols, "t").sign_abs_normal_form();
  // the factored form, checked through its value pattern rather than GiNaC's print order:
  // linear in |sigma| with coefficient rho - k + sign(sigma) xi
  const auto p = e.compile();
  for (const double s : {-2.0, -0.5, 0.5, 3.0}) {
    const double got = p.eval<double>(std::vector<double>{s, 2.0, 0.5, 0.25});
    CHECK(got == Approx(std::abs(s) * (0.5 - 2.0 + (s > 0 ? 1 : -1) * 0.25)));
  }
  // in intervals over sigma in [-1, 1], k = 2, rho = 0.5, xi in [-1, 1]: the literal form's
  // enclosure reaches above 0, the normal form's does not (k > rho + |xi|)
  const std::vector<Interval> box{Interval(-1, 1), Interval(2), Interval(0.5), Interval(-1, 1)};
  const Interval literal = Expression::parse(kLiteral, kSymbols, "t").compile().eval<Interval>(box);
  const Interval normal = p.eval<Interval>(box);
  CHECK(literal.upper() > 0);
  CHECK(normal.upper() <= 0);
}

TEST_CASE("sign/abs normal form: the same function everywhere, sign(0) = 0 included",
          "[expr][formula]") {
  const std::vector<std::string> forms = {
      kLiteral,
      "sign(sigma)^2",  // stays sign^2 (0 at sigma = 0), never 1
      "sigma*sign(sigma)^3 - abs(sigma)^3 + xi*sign(sigma)^4",
      "abs(sigma)*sign(sigma) - sigma + k*sin(sigma)*sign(sigma)",  // sin: left as it is
      "(sigma + xi)*sign(sigma + 0*xi) + abs(xi)*sign(xi)*k"};
  for (const auto& text : forms) {
    const auto original = Expression::parse(text, kSymbols, "t").compile();
    const auto normal = Expression::parse(text, kSymbols, "t").sign_abs_normal_form().compile();
    INFO(text);
    rc::prop("normal form equals the original: " + text, [&] {
      const bool zero = *rc::gen::inRange(0, 4) == 0;  // sigma = 0 exactly, one case in four
      const double s = zero ? 0.0 : *asmc_test::in_range(-3, 3);
      const std::vector<double> v{s, *asmc_test::in_range(0, 3), *asmc_test::in_range(0, 3),
                                  *asmc_test::in_range(-2, 2)};
      const double a = original.eval<double>(v), b = normal.eval<double>(v);
      RC_ASSERT(std::abs(a - b) <= 1e-12 * (1 + std::abs(a)));
    });
  }
}
