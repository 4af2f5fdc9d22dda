// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 17: the mean-value form differentiates only a box's variables of non-zero width (a
// point variable's term g_i (x_i - c_i) is exactly 0). The enclosure must equal, bit for bit,
// the one of every variable differentiated wherever that one is finite; where a point
// variable's derivative is unbounded (a sign undecided by rounding), the form now still
// applies instead of giving up.
#include <catch2/catch.hpp>
#include <cmath>

#include "asmc/lyapunov/property.hpp"

using namespace asmc;
using namespace asmc::lyapunov;

namespace {

/// m = x0 x1 + sin(x2) x3 - x1 x1 x3 / (1 + x0 x0), one entry that certifies and refutes.
struct Smooth {
  template <class S>
  void operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v, MarginSet<S>& out) const {
    using std::sin;
    const S one(1.0);
    const S den = one + v(0) * v(0);
    const S m = v(0) * v(1) + sin(v(2)) * v(3) - v(1) * v(1) * v(3) / den;
    out.add(m, Tri::True);
  }
};

/// m = x0 + sign(x1 x1 - 0.01) x0: at x1 = 0.1 the rounding leaves the sign undecided, so
/// its derivative in x1 is the whole line.
struct SignOfPoint {
  template <class S>
  void operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v, MarginSet<S>& out) const {
    const S shift(0.01);
    const S inside = v(1) * v(1) - shift;
    out.add(v(0) + sign(inside) * v(0), Tri::True);
  }
};

bool same(const Interval& a, const Interval& b) {
  return a.lower() == b.lower() && a.upper() == b.upper();
}

/// The mean-value enclosure with every variable differentiated (the form before).
template <class F>
Interval all_variables_mean_value(const F& f, const IntervalVector& box) {
  Eigen::Matrix<IntervalAutoDiffN<kSmallGradient>, Eigen::Dynamic, 1> vars;
  make_independent_into(box, vars);
  MarginSet<IntervalAutoDiffN<kSmallGradient>> ad;
  f(vars, ad);
  const Eigen::VectorXd c = midpoint(box);
  MarginSet<Interval> at;
  at.reset(true);
  f(IntervalVector(point_box(c)), at);
  Interval mv = at.entries[0].margin;
  for (Eigen::Index i = 0; i < box.size(); ++i) {
    const Interval g = ad.entries[0].margin.derivatives()(i);
    if (!isfinite(g)) return Interval::whole();
    mv += g * (box(i) - Interval(c(i)));
  }
  return mv;
}

}  // namespace

TEST_CASE("mean-value form: point variables are not differentiated, the same enclosure",
          "[lyapunov]") {
  const MarginProperty<Smooth> p(Smooth{}, "smooth", {"a", "b", "c", "d"},
                                 IntervalVector::Constant(4, Interval(-1.0, 1.0)), false);
  int with_points = 0;
  for (int k = 0; k < 64; ++k) {
    IntervalVector box(4);
    for (int i = 0; i < 4; ++i) {
      const double lo = 0.3 * std::sin(1.7 * k + i), w = ((k >> i) & 1) ? 0.05 * (1 + i) : 0.0;
      box(i) = Interval(lo, lo + w);  // the bits of k choose which variables are points
    }
    if (k % 16 != 15) ++with_points;
    const Interval reference = all_variables_mean_value(Smooth{}, box);
    REQUIRE(isfinite(reference));
    CHECK(same(p.enclose(box, EnclosureForm::MeanValue)[0], reference));
  }
  CHECK(with_points >= 48);
}

TEST_CASE("mean-value form: an unbounded derivative in a point variable no longer disables it",
          "[lyapunov]") {
  IntervalVector box(2);
  box << Interval(1.0, 2.0), Interval(0.1);
  const MarginProperty<SignOfPoint> p(SignOfPoint{}, "sign", {"a", "b"}, box, false);
  // differentiating the point variable too: its derivative is the whole line, the form is lost
  CHECK_FALSE(isfinite(all_variables_mean_value(SignOfPoint{}, box)));
  const Interval mv = p.enclose(box, EnclosureForm::MeanValue)[0];
  REQUIRE(isfinite(mv));
  const Interval natural = p.enclose(box, EnclosureForm::Natural)[0];
  // both enclose the true range [2, 4]: the double 0.1 is slightly above 1/10 and the double
  // 0.01 is closer to 1/100, so x1 x1 - 0.01 > 0 and m = 2 x0
  CHECK(boost::numeric::subset(Interval(2.0, 4.0), mv));
  CHECK(boost::numeric::subset(Interval(2.0, 4.0), natural));
  CHECK(boost::numeric::overlap(mv, natural));
}
