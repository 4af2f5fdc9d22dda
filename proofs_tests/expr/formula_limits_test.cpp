// SPDX-License-Identifier: GPL-3.0-or-later
// Bounded formulas (issue 18, docs/expr.md "Formulas"): exponents, exact powers of
// numbers and constants outside the double range are clean refusals (InputError naming the
// key), never an internal error, a hang or a crash. The inputs of proofs_tests/fuzz/formula/
// are the regression inputs of the formula fuzz target (fuzz/fuzz_formula.cpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "asmc/common/errors.hpp"
#include "asmc/expr/formula.hpp"
#include "asmc_test/rc.hpp"

using asmc::expr::Expression;

namespace {

const std::vector<std::string> kSymbols = {"x1", "x2", "u", "k", "t"};
const std::vector<double> kPoint = {0.25, -1.5, 2.0, 3.0, 0.125};

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// What the fuzz target does with one input; "" when accepted, else the InputError's text.
std::string refusal(const std::string& text, const std::string& where) {
  try {
    const auto e = Expression::parse(text, kSymbols, where);
    (void)e.compile().eval<double>(kPoint);
    (void)e.diff("x1").compile().eval<double>(kPoint);
  } catch (const asmc::InputError& err) {
    return err.what();
  }
  return "";
}

}  // namespace

TEST_CASE("formula: every fuzz regression input is a clean refusal naming the key",
          "[formula][expr][trust]") {
  namespace fs = std::filesystem;
  int n = 0;
  for (const auto& f :
       fs::directory_iterator(fs::path(ASMC_SOURCE_DIR) / "proofs_tests/fuzz/formula")) {
    if (f.path().filename().string()[0] == '.') continue;
    const std::string where = "regression " + f.path().filename().string() + ": system.f[0]";
    const std::string text = read_file(f.path());
    INFO(f.path().string() << ": " << text);
    const std::string m = refusal(text, where);
    CHECK(m.rfind(where + ": ", 0) == 0);
    ++n;
  }
  CHECK(n >= 9);
}

TEST_CASE("formula: exponents, exact powers and constants are bounded", "[formula][expr]") {
  const std::string w = "s.toml: system.f[0]";
  CHECK(refusal("x1^99999999999", w).find("exponent beyond +-1000") != std::string::npos);
  CHECK(refusal("x1^(-1001)", w).find("exponent beyond +-1000") != std::string::npos);
  CHECK(refusal("9^9999^9999", w).find("exponent beyond +-1000") != std::string::npos);
  // 2^1200 has 1201 bits: to the power 1000 that is 1.2e6 bits, beyond 2^20
  CHECK(refusal("(2^600*2^600)^1000", w).find("larger than 2^1048576") != std::string::npos);
  CHECK(refusal("(x1 - x1)^0", w).find("0 to the power 0 is undefined") != std::string::npos);
  CHECK(refusal("1e400", w).find("beyond the range of a double") != std::string::npos);
  CHECK(refusal("x1*1e308*10", w).find("beyond the range of a double") != std::string::npos);
  CHECK(refusal("1e-400*x1", w).find("below the smallest normal double") != std::string::npos);

  // the limits themselves are accepted, and evaluate to the exact values
  CHECK(refusal("x1^1000 + x2^(-1000)", w).empty());
  const std::vector<double> x1_1e300 = {1e300, 0, 0, 0, 0};
  auto value = [&](const std::string& text) {
    return Expression::parse(text, kSymbols, w).compile().eval<double>(x1_1e300);
  };
  CHECK(value("2^1000") == std::ldexp(1.0, 1000));
  CHECK(value("1e308") == 1e308);
  CHECK(value("1e-300*x1") == Approx(1.0).epsilon(1e-15));
  const auto q = Expression::parse("x1^1000", kSymbols, w).compile();
  CHECK(q.eval<double>(std::vector<double>{1.0 + 1.0 / 1024, 0, 0, 0, 0}) ==
        Approx(std::exp(1000 * std::log1p(1.0 / 1024))).epsilon(1e-12));
}

namespace {
/// `levels` nested quotients of squares around abs(v^2 + v/(x2 + 1)): GiNaC's normal() of
/// the second derivative in v = u took 0.01 s, 0.3 s and 85 s for 1, 2 and 3 levels (a
/// fuzz_formula finding of 2026-12-24 had the same shape, 120 characters).
std::string nested_quotients(int levels, const std::string& v = "u") {
  std::string f = "abs(" + v + "^2 + " + v + "/(x2 + 1))";
  for (int k = 0; k < levels; ++k)
    f = "exp(-t)*abs(" + v + "^2 + " + v + "/(" + f + " - (11 + x1^2))^2)";
  return f;
}
}  // namespace

TEST_CASE("formula: affinity is decided structurally, or symbolically within bounds",
          "[formula][expr][trust]") {
  const std::string w = "s.toml: system.field[0]";
  const auto affine = [&](const std::string& text) {
    return Expression::parse(text, kSymbols, w).is_affine_in("u");
  };
  // a + b u with a, b free of u: decided by the structure, whatever a and b are
  CHECK(affine(nested_quotients(4, "k") + "*x1 + u*sin(" + nested_quotients(4, "k") + ")"));
  CHECK(affine("u*(x1 + 1)^3/(x2^2 + 1) - 3*u + exp(x1)"));
  // affine only after cancellation: GiNaC's normalization of the second derivative
  CHECK(affine("(u + 1)^2 - u^2 + x1*u"));
  CHECK(affine("u*(x1 + u)/(x1 + u)"));
  CHECK_FALSE(affine("u^2 + x1"));
  CHECK_FALSE(affine("x1/u"));
  CHECK_FALSE(affine("x1*sin(u)"));
  // beyond the bounds: not shown affine (the general construction is taken), at once
  for (int levels : {3, 4, 8}) {
    INFO(levels);
    const auto e = Expression::parse(nested_quotients(levels), kSymbols, w);
    CHECK_FALSE(e.is_affine_in("u"));
    CHECK_FALSE(e.diff("u").diff("u").decide_zero().has_value());
    CHECK_THROWS_WITH(e.diff("u").diff("u").is_zero(),
                      Catch::Matchers::StartsWith(w + ": too large to simplify symbolically"));
  }
  CHECK(Expression::parse(nested_quotients(1), kSymbols, w).diff("u").decide_zero() ==
        std::optional<bool>(false));
}

TEST_CASE("formula: (2.1) a random a + b u is affine in u, adding c u^2 makes it not",
          "[formula][expr]") {
  const std::vector<std::string> pieces = {
      "x1", "sin(x2)", "exp(-t)*x1", "abs(x1 - k)", "1/(1 + x2^2)", "k^3", "sqrt(1 + x1^2)"};
  rc::prop("any a, b, c != 0", [&] {
    const auto piece = [&] { return pieces[*rc::gen::inRange<std::size_t>(0, pieces.size())]; };
    const int c = *rc::gen::nonZero<int>();
    const std::string a = piece() + " + " + piece(), b = piece() + "*" + piece();
    const std::string lin = "(" + a + ") + (" + b + ")*u";
    RC_ASSERT(Expression::parse(lin, kSymbols, "p").is_affine_in("u"));
    RC_ASSERT(!Expression::parse(lin + " + " + std::to_string(c) + "*u^2", kSymbols, "p")
                   .is_affine_in("u"));
  });
}
