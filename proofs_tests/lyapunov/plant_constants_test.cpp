// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 16: a user's C++ plant written the natural way, with unnamed constant sub-expressions
// (`-(grav / l) * sin(q)`), must be verified exactly as the same plant with its constants
// named first. With heap-stored AutoDiff gradients a constant has no derivatives, and such a
// sub-expression meets the state's n of them: Eigen asserts, or computes undefined values
// where asserts are off. The verifier's in-place gradients have a fixed size, so a constant
// carries that many zeros (interval.hpp, IntervalGradient).
#include <catch2/catch.hpp>
#include <cmath>

#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc/lyapunov/property.hpp"
#include "asmc/lyapunov/smc_properties.hpp"

using namespace asmc;
using namespace asmc::lyapunov;

namespace {

/// The pendulum m l^2 q'' = -m grav l sin q - b q' + u; `named`: constants bound to local
/// Scalars before they meet the state (the only safe way with heap gradients).
template <class Scalar_, bool named>
struct PendulumTpl {
  using Scalar = Scalar_;
  Scalar m{1.0}, l{0.5}, grav{9.81}, b{0.1};
  int dof() const { return 1; }
  VecN<Scalar> drift(const VecN<Scalar>& x1, const VecN<Scalar>& x2, const Scalar&) const {
    using std::sin;
    VecN<Scalar> f(1);
    if constexpr (named) {
      const Scalar stiffness = grav / l, damping = b / (m * l * l);
      const Scalar pull = stiffness * sin(x1(0)), drag = damping * x2(0);
      f(0) = -pull - drag;
    } else {
      f(0) = -(grav / l) * sin(x1(0)) - b * x2(0) / (m * l * l);
    }
    return f;
  }
  MatN<Scalar> input_matrix(const VecN<Scalar>&, const Scalar&) const {
    MatN<Scalar> g(1, 1);
    g(0, 0) = Scalar(1.0) / (m * l * l);
    return g;
  }
};
template <bool named>
struct PendulumFactory {
  template <class S>
  PendulumTpl<S, named> operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>&) const {
    return {};
  }
};

bool same(const Interval& a, const Interval& b) {
  return a.lower() == b.lower() && a.upper() == b.upper();
}

/// The drift's value and gradient over a box of (q, q') with gradients of size N.
template <int N, bool named>
std::vector<Interval> drift_enclosure(const IntervalVector& box) {
  Eigen::Matrix<IntervalAutoDiffN<N>, Eigen::Dynamic, 1> v;
  make_independent_into(box, v);
  const PendulumTpl<IntervalAutoDiffN<N>, named> p;
  const auto f = p.drift(v.head(1), v.tail(1), IntervalAutoDiffN<N>(0.0));
  REQUIRE(f(0).derivatives().size() == N);
  return {f(0).value(), f(0).derivatives()(0), f(0).derivatives()(1)};
}

/// Sliding existence (2.4) of the pure law over q in [-1, 1], q' in [-2, 2], xi in [-1, 1].
template <bool named>
BnbResult verify_sliding(double k) {
  SmcMargins<PendulumFactory<named>> margins;
  margins.n = 1;
  margins.claim = SmcClaim::SlidingExistence;
  margins.law.c = Eigen::VectorXd::Constant(1, 2.0);
  margins.law.x1_target = Eigen::VectorXd::Zero(1);
  margins.law.gain_from_bound = false;
  margins.law.cancel_known = false;
  margins.law.gain_param = 0;
  IntervalVector box(4);
  box << Interval(-1.0, 1.0), Interval(-2.0, 2.0), Interval(-1.0, 1.0), Interval(k);
  const MarginProperty<SmcMargins<PendulumFactory<named>>> property(
      margins, "pendulum", smc_variable_names(1, {"k"}, {"q"}), box, true);
  BnbSettings settings;
  settings.keep_leaves = false;
  settings.threads = 1;
  return verify(property, settings);
}

}  // namespace

TEST_CASE("interval AutoDiff: a constant carries the in-place gradient's zeros, not none",
          "[lyapunov]") {
  // the trap itself: with heap gradients the constant sub-expression has none
  const IntervalAutoDiff heap_grav(9.81), heap_l(0.5);
  CHECK((heap_grav / heap_l).derivatives().size() == 0);
  const IntervalAutoDiffN<kTinyGradient> grav(9.81), l(0.5);
  REQUIRE((grav / l).derivatives().size() == kTinyGradient);
  for (Eigen::Index i = 0; i < kTinyGradient; ++i) CHECK(exactly_zero((grav / l).derivatives()(i)));
}

TEST_CASE("(2.1) a C++ plant with unnamed constant sub-expressions: the same enclosures",
          "[lyapunov][2.1]") {
  for (int k = 0; k < 25; ++k) {
    const double q = -1.0 + 0.08 * k, w = 0.01 + 0.02 * (k % 4);
    IntervalVector box(2);
    box << Interval(q, q + w), Interval(-2.0 + 0.15 * k, -1.9 + 0.15 * k + w);
    const auto reference = drift_enclosure<kTinyGradient, true>(box);
    const auto tiny = drift_enclosure<kTinyGradient, false>(box);
    const auto small = drift_enclosure<kSmallGradient, false>(box);
    const auto largest = drift_enclosure<kMaxGradient, false>(box);
    for (std::size_t i = 0; i < reference.size(); ++i) {
      CHECK(same(tiny[i], small[i]));
      CHECK(same(tiny[i], largest[i]));
      // both enclose the same range (other roundings: the operations differ), about as tight
      CHECK(boost::numeric::overlap(tiny[i], reference[i]));
      CHECK(std::isfinite(tiny[i].lower()));
      CHECK(std::isfinite(tiny[i].upper()));
      CHECK(boost::numeric::width(tiny[i]) <= 2.0 * boost::numeric::width(reference[i]) + 1e-12);
    }
    // and the value at a point of the box (intervals on [p, p]) lies in the enclosure
    const PendulumTpl<Interval, true> at_point;
    VecN<Interval> q1(1), q2(1);
    q1 << Interval(q + 0.5 * w);
    q2 << Interval(-1.95 + 0.15 * k);
    CHECK(boost::numeric::overlap(at_point.drift(q1, q2, Interval(0.0))(0), tiny[0]));
  }
}

TEST_CASE("(2.4) a C++ plant with unnamed constants is certified and refuted as the named one",
          "[lyapunov][2.4]") {
  // the largest |c x2 + f| + L over the box is 20.71 (examples/own_plant): k = 22 holds
  for (const double k : {22.0, 20.0}) {
    const BnbResult natural = verify_sliding<false>(k), named = verify_sliding<true>(k);
    CHECK(natural.verdict == named.verdict);
    CHECK(natural.verdict == (k > 21.0 ? Verdict::Certified : Verdict::Refuted));
    CHECK(natural.boxes > 1);
    CHECK(std::abs(natural.certified_fraction - named.certified_fraction) <= 0.02);
  }
}
