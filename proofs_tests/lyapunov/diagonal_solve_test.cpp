// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 17: solve_input_matrix (control/law.hpp) divides through a diagonal input matrix in
// every scalar, the verifier's intervals and AutoDiff over intervals included, instead of
// factorizing it; the result must be PartialPivLU's bit for bit (values and derivative
// enclosures), the structure test must refuse what LU would treat otherwise (a non-zero
// off-diagonal, a pivot that may be 0, an off-diagonal 0 with a derivative), and g must be
// left as it was.
#include <catch2/catch.hpp>
#include <cmath>

#include "asmc/control/law.hpp"
#include "asmc/scalar/autodiff.hpp"
#include "asmc/scalar/interval.hpp"

using namespace asmc;

namespace {

using AD = IntervalAutoDiffN<kSmallGradient>;

template <class T>
constexpr bool has_exactly_zero = requires(const T& x) {
  exactly_zero(x);
};

bool same(const Interval& a, const Interval& b) {
  return a.lower() == b.lower() && a.upper() == b.upper();
}
bool same(const AD& a, const AD& b) {
  if (!same(a.value(), b.value()) || a.derivatives().size() != b.derivatives().size()) return false;
  for (Eigen::Index i = 0; i < a.derivatives().size(); ++i)
    if (!same(a.derivatives()(i), b.derivatives()(i))) return false;
  return true;
}
template <class S>
bool same(const VecN<S>& a, const VecN<S>& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!same(a(i), b(i))) return false;
  return true;
}

/// A diagonal g (entries away from 0, either sign) and a v of box-like intervals, n <= 4.
Interval pivot(int n, int k, int i) {
  const double lo = 0.3 + 0.07 * ((k * 7 + i * 3) % 11), w = 0.01 * ((k + i) % 5);
  return ((k + i) % 3 == 0) ? Interval(-lo - w, -lo) : Interval(lo, lo + w + 0.001 * n);
}
Interval rhs(int k, int i) {
  const double c = std::sin(0.37 * k + i);
  return Interval(c - 0.02 * (i + 1), c + 0.015 * (k % 4));
}

/// v as AutoDiff over the box of its own entries (derivative e_i), g constant (zero
/// derivatives, as a plant's cast coefficients).
VecN<AD> seeded(const VecN<Interval>& v) {
  VecN<AD> out(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    out(i).value() = v(i);
    out(i).derivatives().setZero();
    out(i).derivatives()(i) = Interval(1.0);
  }
  return out;
}

}  // namespace

TEST_CASE("solve_input_matrix: a diagonal g is divided through, equal to LU bit for bit",
          "[lyapunov]") {
  for (int n = 1; n <= 4; ++n) {
    for (int k = 0; k < 40; ++k) {
      MatN<Interval> g = MatN<Interval>::Zero(n, n);
      VecN<Interval> v(n);
      for (int i = 0; i < n; ++i) g(i, i) = pivot(n, k, i), v(i) = rhs(k, i);
      REQUIRE(divides_through_diagonal(g));
      const VecN<Interval> lu = g.partialPivLu().solve(v);
      CHECK(same(solve_input_matrix(g, v), lu));
      for (int i = 0; i < n; ++i) CHECK(same(lu(i), v(i) / g(i, i)));

      const MatN<AD> ga = g.cast<AD>();
      const VecN<AD> va = seeded(v);
      REQUIRE(divides_through_diagonal(ga));
      const VecN<AD> lu_ad = MatN<AD>(ga).partialPivLu().solve(va);
      CHECK(same(solve_input_matrix(ga, va), lu_ad));
      for (int i = 0; i < n; ++i)  // g is left untouched: constants keep zero derivatives
        CHECK(same(ga(i, i), AD(g(i, i))));
    }
  }
}

TEST_CASE("solve_input_matrix: what is not certainly diagonal goes through LU", "[lyapunov]") {
  MatN<Interval> g = MatN<Interval>::Zero(2, 2);
  g(0, 0) = Interval(1.0, 1.5);
  g(1, 1) = Interval(-2.0, -1.0);
  CHECK(divides_through_diagonal(g));
  MatN<Interval> off = g;
  off(1, 0) = Interval(0.0, 1e-3);  // may be non-zero somewhere in the box
  CHECK_FALSE(divides_through_diagonal(off));
  MatN<Interval> meets_zero = g;
  meets_zero(1, 1) = Interval(-1.0, 0.5);  // a pivot that may vanish
  CHECK_FALSE(divides_through_diagonal(meets_zero));
  CHECK_FALSE(divides_through_diagonal(MatN<Interval>(MatN<Interval>::Zero(2, 3))));
  VecN<Interval> v(2);
  v << Interval(0.5, 0.6), Interval(-0.1, 0.2);
  CHECK(same(solve_input_matrix(off, v), VecN<Interval>(off.partialPivLu().solve(v))));

  MatN<AD> ga = g.cast<AD>();
  CHECK(divides_through_diagonal(ga));
  ga(0, 1).derivatives().setZero();
  CHECK(divides_through_diagonal(ga));  // value [0, 0] and zero derivatives: still 0
  ga(0, 1).derivatives()(1) = Interval(0.25);
  CHECK_FALSE(divides_through_diagonal(ga));  // 0 at a point but not on the box

  MatN<double> gd = MatN<double>::Zero(2, 2);
  gd(0, 0) = 2.0, gd(1, 1) = -4.0;
  CHECK(divides_through_diagonal(gd));
  VecN<double> vd(2);
  vd << 1.0, 3.0;
  CHECK(solve_input_matrix(gd, vd) == VecN<double>(gd.partialPivLu().solve(vd)));
  gd(0, 1) = 1e-300;
  CHECK_FALSE(divides_through_diagonal(gd));
}

TEST_CASE("solve_input_matrix: AutoDiff over double keeps LU (no exactly_zero for it)",
          "[lyapunov]") {
  // Boost's converting constructor must not make the Interval overload take other scalars
  STATIC_REQUIRE(has_exactly_zero<double>);
  STATIC_REQUIRE(has_exactly_zero<Interval>);
  STATIC_REQUIRE(has_exactly_zero<AD>);
  STATIC_REQUIRE_FALSE(has_exactly_zero<AutoDiff>);
  MatN<AutoDiff> g = MatN<AutoDiff>::Zero(2, 2);
  g(0, 0) = AutoDiff(2.0), g(1, 1) = AutoDiff(-4.0);
  CHECK_FALSE(divides_through_diagonal(g));
  VecN<AutoDiff> v(2);
  v << AutoDiff(1.0, Eigen::VectorXd::Unit(2, 0)), AutoDiff(3.0, Eigen::VectorXd::Unit(2, 1));
  const VecN<AutoDiff> x = solve_input_matrix(g, v);
  CHECK(x(0).value() == 0.5);
  CHECK(x(1).value() == -0.75);
  CHECK(x(1).derivatives()(1) == -0.25);
}
