// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 17: the mean-value form of boxes of up to kSmallGradient variables runs on
// IntervalAutoDiffN<kSmallGradient> (gradients in place) instead of IntervalAutoDiff (on the
// heap): both must give the same enclosures bit for bit, for the operations the margins use
// (the set-valued sign, sat, pos, abs included), and a box too large for the in-place
// gradient must be refused, not overrun.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "asmc/scalar/interval.hpp"

using namespace asmc;

namespace {

template <class AD>
AD margin_like(const Eigen::Matrix<AD, Eigen::Dynamic, 1>& v) {
  using std::sqrt;
  const AD sigma = v(1) + AD(2.0) * (v(0) - AD(0.5));
  const AD u = -v(3) * sign(sigma) + sat(v(2) / AD(0.3)) - pos(v(0) - v(2));
  return sign(sigma) * (v(1) + u + v(2)) + abs(v(4)) * sqrt(v(3) * v(3) + AD(1.0)) / v(3);
}

bool same(const Interval& a, const Interval& b) {
  const auto eq = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  return eq(a.lower(), b.lower()) && eq(a.upper(), b.upper());
}

}  // namespace

TEST_CASE("interval AutoDiff: in-place gradients equal heap gradients bit for bit", "[lyapunov]") {
  int straddling = 0;
  for (int k = 0; k < 200; ++k) {
    const double t = 0.013 * k;
    IntervalVector box(5);
    box << Interval(-0.4 + std::sin(t), -0.4 + std::sin(t) + 0.05 * (1 + k % 5)),
        Interval(-1.0 + 0.01 * k, -0.9 + 0.011 * k), Interval(std::cos(3 * t) * 0.5, 0.6),
        Interval(0.5 + t, 0.7 + t), Interval(-0.2 + 0.002 * k, 0.1 + 0.003 * k);
    Eigen::Matrix<IntervalAutoDiffN<kSmallGradient>, Eigen::Dynamic, 1> small;
    make_independent_into(box, small);
    const auto heap = make_independent(box);
    const IntervalAutoDiffN<kSmallGradient> a = margin_like(small);
    const IntervalAutoDiff b = margin_like(heap);
    if (sign(a.value()).lower() != sign(a.value()).upper()) ++straddling;
    REQUIRE(same(a.value(), b.value()));
    REQUIRE(b.derivatives().size() == 5);
    REQUIRE(a.derivatives().size() == kSmallGradient);  // the box's 5, then unused zeros
    for (Eigen::Index i = 0; i < 5; ++i) CHECK(same(a.derivatives()(i), b.derivatives()(i)));
    for (Eigen::Index i = 5; i < kSmallGradient; ++i) CHECK(exactly_zero(a.derivatives()(i)));
  }
  CHECK(straddling > 0);  // some boxes met sigma = 0: whole-line derivatives compared too
}

TEST_CASE("interval AutoDiff: a box larger than the in-place gradient is refused", "[lyapunov]") {
  const IntervalVector box = IntervalVector::Constant(kSmallGradient + 1, Interval(0.0, 1.0));
  Eigen::Matrix<IntervalAutoDiffN<kSmallGradient>, Eigen::Dynamic, 1> small;
  CHECK_THROWS_AS(make_independent_into(box, small), std::length_error);
  CHECK(make_independent(box).size() == kSmallGradient + 1);
}
