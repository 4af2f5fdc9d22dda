// SPDX-License-Identifier: GPL-3.0-or-later
// Extreme eigenvalues of a symmetric 6x6 matrix (docs/singularity.md, "The fast kernel").
#include "asmc/singularity/extreme_eigenvalues.hpp"

#include <Eigen/Eigenvalues>
#include <array>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>
#include <utility>

namespace asmc::singularity {
namespace {

/// Boost's Halley iteration: digits of the stopping rule, most evaluations of det(T - x I).
constexpr int kDigits = 50;
constexpr std::uintmax_t kMaxIterations = 40;

/// The symmetric tridiagonal T = Q^T G Q of G's Householder reduction: diagonal a,
/// squared off-diagonal b2.
struct Tridiagonal {
  Eigen::Matrix<double, 6, 1> a;
  Eigen::Matrix<double, 5, 1> b2;
};

/// det(T - x I) and its first two x-derivatives, by the three-term recurrence of the leading
/// minors.
[[gnu::always_inline]] inline std::tuple<double, double, double> characteristic(
    const Tridiagonal& t, double x) {
  double p0 = 1, p1 = t.a(0) - x, d0 = 0, d1 = -1, s0 = 0, s1 = 0;
  for (int k = 1; k < 6; ++k) {
    const double c = t.a(k) - x, b2 = t.b2(k - 1);
    const double p2 = c * p1 - b2 * p0, d2 = c * d1 - p1 - b2 * d0, s2 = c * s1 - 2 * d1 - b2 * s0;
    p0 = std::exchange(p1, p2);
    d0 = std::exchange(d1, d2);
    s0 = std::exchange(s1, s2);
  }
  return {p1, d1, s1};
}

/// Numbers of eigenvalues of T below each x[m]: the negative pivots of T - x[m] I = L D L^T
/// (Sturm), the four pivot recurrences side by side (independent divisions overlap); -1 for a
/// NaN x[m], which no certificate accepts.
std::array<int, 4> eigenvalues_below(const Tridiagonal& t, const std::array<double, 4>& x) {
  std::array<int, 4> count{};
  std::array<double, 4> d{1, 1, 1, 1};
  for (int k = 0; k < 6; ++k)
    for (std::size_t m = 0; m < 4; ++m) {
      d[m] = t.a(k) - x[m] - (k > 0 ? t.b2(k - 1) / d[m] : 0.0);
      if (d[m] == 0) d[m] = -std::numeric_limits<double>::min();  // x is an eigenvalue: count it
      count[m] += d[m] < 0;
    }
  for (std::size_t m = 0; m < 4; ++m)
    if (std::isnan(x[m])) count[m] = -1;
  return count;
}

/// Laguerre's bound: from x beyond every eigenvalue of T (below them all when towards = +1,
/// above when -1), a point nearer to the extreme eigenvalue and still not past it.
[[gnu::always_inline]] inline double laguerre_bound(const Tridiagonal& t, double x, int towards) {
  constexpr double n = 6;
  const auto [p, d, s] = characteristic(t, x);
  if (p == 0) return x;
  const double g = d / p, h = g * g - s / p;
  const double root = std::sqrt(std::max((n - 1) * (n * h - g * g), 0.0));
  return towards > 0 ? x + n / (root - g) : x - n / (root + g);
}

/// The eigenvalue of T next to `outside` (none beyond it) by Boost's Halley iteration on
/// det(T - x I), bracketed by `inside` (a diagonal entry of T: a Rayleigh quotient, so not
/// beyond the extreme eigenvalue); NaN when it does not converge.
double extreme_eigenvalue(const Tridiagonal& t, double outside, double inside) {
  if (!(outside != inside)) return inside;
  std::uintmax_t iterations = kMaxIterations;
  try {
    const auto f = [&](double x) { return characteristic(t, x); };
    const double x = boost::math::tools::halley_iterate(
        f, outside, std::min(outside, inside), std::max(outside, inside), kDigits, iterations);
    return iterations < kMaxIterations ? x : std::numeric_limits<double>::quiet_NaN();
  } catch (const boost::math::evaluation_error&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

/// extreme_eigenvalue one Halley step at a time, so that the iterations towards lambda_min
/// and lambda_max run side by side (their divisions overlap): the arithmetic and the stopping
/// rule of Boost's halley_iterate (kDigits, kMaxIterations) for its plain Halley step, the
/// only one the map's poses take, hence the same doubles. Any case where Boost would do
/// something else (a zero derivative, Newton's step, its safeguards against a step in the
/// wrong direction, slow steps or a step out of the bracket, a bracket without a sign
/// change, a non-finite start) ends the run with `boost_needed`, and the caller runs
/// extreme_eigenvalue from the start instead. The test "the side-by-side Halley steps give
/// Boost's doubles" compares the two bit for bit.
class HalleyRun {
 public:
  HalleyRun(double outside, double inside)
      : outside_(outside),
        inside_(inside),
        result_(outside),
        min_(std::min(outside, inside)),
        max_(std::max(outside, inside)),
        delta_(std::max(10000000 * outside, 10000000.0)),
        delta1_(delta_) {
    if (!(outside != inside))
      finish(inside);
    else if (!std::isfinite(outside) || !std::isfinite(inside))
      state_ = State::BoostNeeded;
  }
  bool running() const { return state_ == State::Running; }
  /// The eigenvalue (NaN: not converged), once the run has ended.
  double value(const Tridiagonal& t) const {
    return state_ == State::BoostNeeded ? extreme_eigenvalue(t, outside_, inside_) : result_;
  }
  [[gnu::always_inline]] void step(const Tridiagonal& t) {
    const double delta2 = delta1_;
    delta1_ = delta_;
    const auto [f0, f1, f2] = characteristic(t, result_);
    --count_;
    if (f0 == 0) return finish(result_);
    if (f1 == 0 || f2 == 0) return boost_needed();  // Boost: a zero derivative, Newton's step
    const double denom = 2 * f0, num = 2 * f1 - f0 * (f2 / f1);
    if (std::fabs(num) < 1 &&
        std::fabs(denom) >= std::fabs(num) * std::numeric_limits<double>::max())
      return boost_needed();  // Boost takes Newton's step (Halley's would overflow)
    const double delta = denom / num;
    if (!std::isfinite(delta)) return boost_needed();
    // Newton and Halley disagree on the direction, or two slow steps: Boost's safeguards
    if (delta * f1 / f0 < 0) return boost_needed();
    const double convergence = std::fabs(delta / delta2);
    if (convergence > 0.8 && convergence < 2) return boost_needed();
    delta_ = delta;
    const double guess = result_;
    result_ -= delta;
    if (result_ < min_ || result_ > max_) return boost_needed();
    if (delta > 0) {
      max_ = guess;
      max_f_ = f0;
    } else {
      min_ = guess;
      min_f_ = f0;
    }
    if (max_f_ * min_f_ > 0) return boost_needed();
    if (!(count_ != 0 && std::fabs(result_ * kFactor) < std::fabs(delta))) finish(result_);
  }

 private:
  enum class State { Running, Done, BoostNeeded };
  static constexpr double kFactor = 0x1p-49;  // 2^(1 - kDigits)
  void finish(double x) {
    state_ = State::Done;
    result_ = count_ > 0 ? x : std::numeric_limits<double>::quiet_NaN();
  }
  void boost_needed() { state_ = State::BoostNeeded; }

  double outside_, inside_, result_, min_, max_, delta_, delta1_;
  double min_f_ = 0, max_f_ = 0;
  std::uintmax_t count_ = kMaxIterations;
  State state_ = State::Running;
};

/// The extremes of tridiagonal t and their certificate; `side_by_side`: HalleyRun, else
/// extreme_eigenvalue for each.
ExtremeEigenvalues extremes_of(const Mat6<double>& G, bool side_by_side) {
  const Eigen::Tridiagonalization<Mat6<double>> tri(G);
  const Tridiagonal t{tri.diagonal(), tri.subDiagonal().array().square()};
  const Eigen::Matrix<double, 5, 1> b = tri.subDiagonal().cwiseAbs();
  Eigen::Matrix<double, 6, 1> radius = Eigen::Matrix<double, 6, 1>::Zero();
  radius.head<5>() += b;
  radius.tail<5>() += b;
  const double lower = (t.a - radius).minCoeff(), upper = (t.a + radius).maxCoeff();
  const double below_min = laguerre_bound(t, lower, +1), above_max = laguerre_bound(t, upper, -1);
  ExtremeEigenvalues e;
  if (side_by_side) {
    HalleyRun lo(below_min, t.a.minCoeff()), hi(above_max, t.a.maxCoeff());
    while (lo.running() || hi.running()) {
      if (lo.running()) lo.step(t);
      if (hi.running()) hi.step(t);
    }
    e.min = lo.value(t);
    e.max = hi.value(t);
  } else {
    e.min = extreme_eigenvalue(t, below_min, t.a.minCoeff());
    e.max = extreme_eigenvalue(t, above_max, t.a.maxCoeff());
  }
  // the counts are exact for a matrix within a few eps |T| of T (Kahan's backward analysis)
  e.margin =
      64 * std::numeric_limits<double>::epsilon() * std::max(std::abs(lower), std::abs(upper));
  const std::array<int, 4> below = eigenvalues_below(
      t, {e.min - e.margin, e.min + e.margin, e.max - e.margin, e.max + e.margin});
  e.certified = below[0] == 0 && below[1] >= 1 && below[2] <= 5 && below[3] == 6;
  return e;
}

}  // namespace

ExtremeEigenvalues extreme_eigenvalues(const Mat6<double>& G) {
  return extremes_of(G, true);
}

ExtremeEigenvalues extreme_eigenvalues_by_boost(const Mat6<double>& G) {
  return extremes_of(G, false);
}

}  // namespace asmc::singularity
