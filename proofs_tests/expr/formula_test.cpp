// SPDX-License-Identifier: GPL-3.0-or-later
// The formula layer: parsing with positions, exact decimals, symbolic derivatives, and
// compiled programs that agree across scalars (double vs AutoDiff gradient vs symbolic).
#include <cmath>

#include "asmc/common/errors.hpp"
#include "asmc/expr/formula.hpp"
#include "asmc_test/rc.hpp"

using asmc::expr::Expression;

namespace {
std::string message_of(const std::string& text, const std::vector<std::string>& syms) {
  try {
    Expression::parse(text, syms, "s.toml: system.f[0]");
  } catch (const asmc::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("formula: syntax errors and unknown symbols name file, key and column",
          "[formula][expr]") {
  const std::vector<std::string> syms = {"x", "u", "k"};
  CHECK(message_of("x + y", syms) ==
        "s.toml: system.f[0]: column 5: unknown symbol 'y' (known: x, u, k) in \"x + y\"");
  CHECK(message_of("sin(x", syms).find("column 6: expected ')' closing sin(") != std::string::npos);
  CHECK(message_of("x + * u", syms).find("column 5: unexpected '*'") != std::string::npos);
  CHECK(message_of("x^k", syms).find("column 2: exponent must be an integer or half an integer") !=
        std::string::npos);
  CHECK(message_of("tan(x)", syms).find("column 1: unknown function 'tan'") != std::string::npos);
  CHECK(message_of("x)", syms).find("column 2: unexpected ')'") != std::string::npos);
  CHECK(message_of("", syms).find("empty formula") != std::string::npos);
  CHECK(message_of("1/0", syms).find("column 3: division by zero") != std::string::npos);
  CHECK(message_of("1e", syms).find("malformed exponent") != std::string::npos);
  CHECK(message_of("x*u + k", syms).empty());
}

TEST_CASE("formula: decimals are exact rationals", "[formula][expr]") {
  // 0.1 + 0.2 - 0.3 is exactly 0 as rationals (not in binary floating point)
  CHECK(Expression::parse("0.1 + 0.2 - 0.3", {}, "w").is_zero());
  CHECK(Expression::parse("2.5e-1*x - x/4", {"x"}, "w").is_zero());
  // the constant is kept as the pair (1, 10): Scalar(1)/Scalar(10), an enclosure for intervals
  const auto p = Expression::parse("0.1*x", {"x"}, "w").compile();
  bool exact = false;
  for (const auto& in : p.code())
    exact =
        exact || (in.op == asmc::expr::Instruction::Op::Const && in.num == 1.0 && in.den == 10.0);
  CHECK(exact);
  CHECK(p.eval<double>(std::vector<double>{3.0}) == (1.0 / 10.0) * 3.0);
}

TEST_CASE("formula: affine in u decided symbolically", "[formula][expr]") {
  const std::vector<std::string> s = {"x", "u", "v"};
  CHECK(Expression::parse("sin(x)*u + x^2 - 3*u", s, "w").is_affine_in("u"));
  CHECK_FALSE(Expression::parse("u^2 + x", s, "w").is_affine_in("u"));
  CHECK_FALSE(Expression::parse("x*sin(u)", s, "w").is_affine_in("u"));
  // u*v is affine in each, not jointly
  const auto e = Expression::parse("u*v + x", s, "w");
  CHECK(e.is_affine_in("u"));
  CHECK(e.is_affine_in("v"));
  CHECK_FALSE(asmc::expr::is_jointly_affine({e}, {"u", "v"}));
  CHECK(asmc::expr::is_jointly_affine({Expression::parse("u + 2*v*x", s, "w")}, {"u", "v"}));
}

TEST_CASE("formula: compiled program equals the closed form", "[formula][expr]") {
  const auto e =
      Expression::parse("-k*x^3 + sqrt(x)^3 / (1 + exp(-x)) - abs(x - 2)*sign(x - 1) + cos(u)^(-2)",
                        {"x", "u", "k"}, "w");
  const auto p = e.compile();
  rc::prop("program == closed form", [&] {
    const double x = *asmc_test::in_range(0.01, 4.0), u = *asmc_test::in_range(-1.0, 1.0),
                 k = *asmc_test::in_range(-2.0, 2.0);
    const double want = -k * x * x * x + std::pow(x, 1.5) / (1 + std::exp(-x)) -
                        std::abs(x - 2) * (x > 1 ? 1.0 : (x < 1 ? -1.0 : 0.0)) +
                        1.0 / (std::cos(u) * std::cos(u));
    const double got = p.eval<double>(std::vector<double>{x, u, k});
    RC_ASSERT(std::abs(got - want) <= 1e-12 * (1 + std::abs(want)));
  });
}

TEST_CASE("formula: symbolic gradient == AutoDiff gradient of the same program",
          "[formula][expr]") {
  const std::vector<std::string> s = {"x", "y"};
  const auto e =
      Expression::parse("x^2*sin(y) - exp(x*y)/(2 + cos(x)) + sqrt(1 + x^2 + y^2)", s, "w");
  const auto p = e.compile();
  const auto px = e.diff("x").compile(), py = e.diff("y").compile();
  rc::prop("d/dx, d/dy", [&] {
    const double x = *asmc_test::in_range(-2.0, 2.0), y = *asmc_test::in_range(-2.0, 2.0);
    Eigen::VectorXd v(2);
    v << x, y;
    const auto ad = asmc::make_independent(v);
    const std::vector<asmc::AutoDiff> vars = {ad(0), ad(1)};
    const asmc::AutoDiff r = p.eval<asmc::AutoDiff>(vars);
    const std::vector<double> dv = {x, y};
    RC_ASSERT(std::abs(r.value() - p.eval<double>(dv)) <= 1e-14 * (1 + std::abs(r.value())));
    RC_ASSERT(std::abs(r.derivatives()(0) - px.eval<double>(dv)) <=
              1e-11 * (1 + std::abs(r.derivatives()(0))));
    RC_ASSERT(std::abs(r.derivatives()(1) - py.eval<double>(dv)) <=
              1e-11 * (1 + std::abs(r.derivatives()(1))));
  });
}

TEST_CASE("formula: derivative of sign is zero, of abs is the sign", "[formula][expr]") {
  const std::vector<std::string> s = {"x"};
  CHECK(Expression::parse("sign(x)", s, "w").diff("x").is_zero());
  const auto d = Expression::parse("abs(x)", s, "w").diff("x").compile();
  CHECK(d.eval<double>(std::vector<double>{-3.0}) == -1.0);
  CHECK(d.eval<double>(std::vector<double>{0.5}) == 1.0);
}
