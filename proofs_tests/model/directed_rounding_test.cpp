// SPDX-License-Identifier: GPL-3.0-or-later
// Directed rounding without mode switches (asmc/scalar/directed_rounding.hpp) equals the
// FPU's own upward and downward results, operation by operation, over the whole double range.
#include <bit>
#include <cfenv>
#include <cmath>
#include <cstdint>
#include <limits>

#include "asmc/scalar/directed_rounding.hpp"
#include "asmc/scalar/interval.hpp"
#include "asmc_test/rc.hpp"

namespace {

namespace rd = asmc::rounding;

/// Any double: random bits (every exponent, subnormals, zeros, infinities, NaN), or a
/// mantissa near 1 scaled by a random power of two, or a value near the overflow and
/// underflow edges, so that the fallbacks and the ordinary path are both exercised.
rc::Gen<double> any_double() {
  return rc::gen::oneOf(
      rc::gen::map(rc::gen::arbitrary<std::uint64_t>(),
                   [](std::uint64_t b) { return std::bit_cast<double>(b); }),
      rc::gen::map(rc::gen::pair(asmc_test::in_range(-2.0, 2.0), rc::gen::inRange(-1074, 1024)),
                   [](const std::pair<double, int>& p) { return std::ldexp(p.first, p.second); }),
      rc::gen::map(rc::gen::pair(asmc_test::in_range(-1.0, 1.0),
                                 rc::gen::element(-1074, -1022, -969, -960, 1000, 1023)),
                   [](const std::pair<double, int>& p) { return std::ldexp(p.first, p.second); }),
      rc::gen::element(0.0, -0.0, 1.0, 3.0, std::numeric_limits<double>::max(),
                       std::numeric_limits<double>::min(),
                       std::numeric_limits<double>::denorm_min(),
                       std::numeric_limits<double>::infinity()));
}

/// The hardware's result of op(x, y) in `mode`; the operands are read through volatile after
/// the switch (GCC would otherwise reuse a product computed in round-to-nearest before it,
/// GCC bug 34678: at -O2 both this reference and rd::mul's fallback did).
template <class Op>
double hardware(int mode, double x, double y, Op op) {
  volatile double vx = x, vy = y;
  const int saved = std::fegetround();
  std::fesetround(mode);
  volatile double r = op(vx, vy);
  std::fesetround(saved);
  return r;
}

/// Same value (+0 and -0 count as equal, NaN equals NaN).
bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || a == b;
}

}  // namespace

TEST_CASE("directed rounding of + - * / sqrt equals the FPU's upward and downward modes",
          "[model][interval][rounding]") {
  rc::prop("random operands over the whole double range", [] {
    const double x = *any_double(), y = *any_double();
    for (const bool up : {false, true}) {
      const int mode = up ? FE_UPWARD : FE_DOWNWARD;
      RC_ASSERT(
          same(rd::add(x, y, up), hardware(mode, x, y, [](double a, double b) { return a + b; })));
      RC_ASSERT(
          same(rd::add(x, -y, up), hardware(mode, x, y, [](double a, double b) { return a - b; })));
      RC_ASSERT(
          same(rd::mul(x, y, up), hardware(mode, x, y, [](double a, double b) { return a * b; })));
      RC_ASSERT(
          same(rd::div(x, y, up), hardware(mode, x, y, [](double a, double b) { return a / b; })));
      if (x >= 0.0)
        RC_ASSERT(same(rd::sqrt(x, up),
                       hardware(mode, x, 0.0, [](double a, double) { return std::sqrt(a); })));
    }
    RC_ASSERT(std::fegetround() == FE_TONEAREST);  // no mode left behind
  });
}

TEST_CASE("next_up and next_down step one double", "[model][interval][rounding]") {
  rc::prop("against std::nextafter", [] {
    const double x = *any_double();
    constexpr double inf = std::numeric_limits<double>::infinity();
    RC_ASSERT(same(rd::next_up(x), std::nextafter(x, inf)) || (x == inf && rd::next_up(x) == inf));
    RC_ASSERT(same(rd::next_down(x), std::nextafter(x, -inf)) ||
              (x == -inf && rd::next_down(x) == -inf));
  });
}

TEST_CASE("interval arithmetic leaves the FPU in round-to-nearest and passes its self-test",
          "[model][interval][rounding]") {
  const asmc::Interval a(1.0, 2.0), b(3.0, 5.0);
  const asmc::Interval c = a / b + a * b - boost::numeric::sqrt(b);
  CHECK(c.lower() < c.upper());
  CHECK(std::fegetround() == FE_TONEAREST);
  REQUIRE_NOTHROW(asmc::check_interval_rounding());
}
