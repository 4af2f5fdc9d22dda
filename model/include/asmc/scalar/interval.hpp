// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Interval backend of the generic scalar (SPEC 6): `asmc::Interval` is
/// `boost::numeric::interval<double>` with
///
/// - sound rounding of + - * / sqrt: correctly rounded directed results computed in
///   round-to-nearest by error-free transformations (directed_rounding.hpp; the FPU's mode
///   is never switched except on the rare overflow/underflow fallback). The build uses
///   `-frounding-math` (cmake/asmc_helpers.cmake) and never `-ffast-math`;
///   `check_interval_rounding()` fails loudly when directed rounding is not honoured.
/// - transcendental functions with guaranteed enclosures: Boost's interval algorithms
///   (range reduction against an enclosure of pi, monotone pieces) over point functions
///   `exp_down/exp_up, ...` that call libm in round-to-nearest and widen the result outward
///   by `kLibmUlps` ulps. glibc documents at most 2 ulps of error for every function used
///   here on x86-64 (glibc manual, "Errors in Math Functions"); 4 ulps leaves a margin.
///   Results are clamped to the known range (sin, cos in [-1, 1], exp >= 0).
/// - the customization points of scalar.hpp: sign of an interval containing 0 is [-1, 1]
///   (the set-valued sign of (2.4)), sat, pos, three-valued is_positive / is_negative /
///   is_less (Tri::Unknown when the intervals overlap), if_then_else on a Tri (hull when
///   undecided), value_of = midpoint.
/// - raw comparison operators that never throw: `a < b` means "certainly a < b", so an
///   overlap answers false; `a == b` means "certainly equal" (both the same point) and
///   `a != b` is its negation ("possibly different"), because Eigen skips work when a value
///   `== 0` (e.g. the division in its triangular solve): skipping is sound only for a
///   certain zero. They exist only for Eigen's internals (pivot search, maxCoeff, zero
///   tests), whose choices then affect tightness, never soundness; generic code asks
///   is_less / certainly / possibly.
/// - Eigen::NumTraits, so Eigen vectors and matrices of intervals (and AutoDiff over
///   intervals, `IntervalAutoDiff`, for mean-value forms) work unchanged.
///
/// Empty intervals (sqrt of a negative interval, division by [0, 0]) throw
/// `std::runtime_error` from Boost's strict checking policy; the verifier treats a throw as
/// "undecided" for that box.
#include <Eigen/Dense>
#include <boost/numeric/interval.hpp>
#include <cfenv>
#include <cmath>
#include <concepts>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unsupported/Eigen/AutoDiff>

#include "asmc/common/errors.hpp"
#include "asmc/scalar/directed_rounding.hpp"
#include "asmc/scalar/scalar.hpp"

namespace asmc {

/// Outward widening of libm results, in ulps (see the file comment).
inline constexpr int kLibmUlps = 4;

/// Rounding policy of asmc::Interval: directed rounding of + - * / sqrt without switching
/// the FPU's mode (rounding::add etc., directed_rounding.hpp: exact, bit for bit the
/// hardware's directed results), plus transcendental point functions evaluated by libm in
/// round-to-nearest and widened by kLibmUlps ulps. No state: the FPU stays in
/// round-to-nearest, so interval code and double code can interleave freely.
struct IntervalRoundingPolicy {
  void init() {}
  template <class U>
  double conv_down(const U& v) {
    return convert(v, false);
  }
  template <class U>
  double conv_up(const U& v) {
    return convert(v, true);
  }
  double add_down(double x, double y) { return rounding::add(x, y, false); }
  double add_up(double x, double y) { return rounding::add(x, y, true); }
  double sub_down(double x, double y) { return rounding::add(x, -y, false); }
  double sub_up(double x, double y) { return rounding::add(x, -y, true); }
  double mul_down(double x, double y) { return rounding::mul(x, y, false); }
  double mul_up(double x, double y) { return rounding::mul(x, y, true); }
  double div_down(double x, double y) { return rounding::div(x, y, false); }
  double div_up(double x, double y) { return rounding::div(x, y, true); }
  double sqrt_down(double x) { return rounding::sqrt(x, false); }
  double sqrt_up(double x) { return rounding::sqrt(x, true); }
  double median(double x, double y) { return (x + y) / 2; }  // any point inside will do
  double int_down(double x) { return std::floor(x); }
  double int_up(double x) { return std::ceil(x); }

  static double widen_down(double r, double floor_value) {
    if (std::isnan(r)) return -std::numeric_limits<double>::infinity();
    for (int i = 0; i < kLibmUlps; ++i) r = rounding::next_down(r);
    return r < floor_value ? floor_value : r;
  }
  static double widen_up(double r, double ceil_value) {
    if (std::isnan(r)) return std::numeric_limits<double>::infinity();
    for (int i = 0; i < kLibmUlps; ++i) r = rounding::next_up(r);
    return r > ceil_value ? ceil_value : r;
  }
  static constexpr double kInf = std::numeric_limits<double>::infinity();

 private:
  template <class U>
  static double convert(const U& v, bool up) {
    if constexpr (std::is_same_v<U, double> || std::is_same_v<U, float> ||
                  (std::is_integral_v<U> && sizeof(U) <= 4)) {
      return static_cast<double>(v);  // exact
    } else {
      const int saved = std::fegetround();
      std::fesetround(up ? FE_UPWARD : FE_DOWNWARD);
      volatile double r = static_cast<double>(v);
      std::fesetround(saved);
      return r;
    }
  }

 public:
#define ASMC_INTERVAL_TRANSC(name, lo, hi) \
  double name##_down(double x) {           \
    return widen_down(std::name(x), lo);   \
  }                                        \
  double name##_up(double x) {             \
    return widen_up(std::name(x), hi);     \
  }
  ASMC_INTERVAL_TRANSC(exp, 0.0, kInf)
  ASMC_INTERVAL_TRANSC(log, -kInf, kInf)
  ASMC_INTERVAL_TRANSC(sin, -1.0, 1.0)
  ASMC_INTERVAL_TRANSC(cos, -1.0, 1.0)
  ASMC_INTERVAL_TRANSC(tan, -kInf, kInf)
  ASMC_INTERVAL_TRANSC(asin, -kInf, kInf)
  ASMC_INTERVAL_TRANSC(acos, 0.0, kInf)
  ASMC_INTERVAL_TRANSC(atan, -kInf, kInf)
  ASMC_INTERVAL_TRANSC(sinh, -kInf, kInf)
  ASMC_INTERVAL_TRANSC(cosh, 1.0, kInf)
  ASMC_INTERVAL_TRANSC(tanh, -1.0, 1.0)
  ASMC_INTERVAL_TRANSC(asinh, -kInf, kInf)
  ASMC_INTERVAL_TRANSC(acosh, 0.0, kInf)
  ASMC_INTERVAL_TRANSC(atanh, -kInf, kInf)
#undef ASMC_INTERVAL_TRANSC
};

using IntervalPolicies = boost::numeric::interval_lib::policies<
    boost::numeric::interval_lib::save_state_nothing<IntervalRoundingPolicy>,
    boost::numeric::interval_lib::checking_strict<double>>;

/// The verified scalar: a closed interval of doubles with outward rounding.
using Interval = boost::numeric::interval<double, IntervalPolicies>;

}  // namespace asmc

namespace Eigen {
template <>
struct NumTraits<asmc::Interval> : NumTraits<double> {
  using Real = asmc::Interval;
  using NonInteger = asmc::Interval;
  using Nested = asmc::Interval;
  using Literal = asmc::Interval;  // so AutoDiff over intervals takes literals (LLT's rankUpdate)
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2,
    AddCost = 4,
    MulCost = 8
  };
  static inline Real epsilon() { return Real(NumTraits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static inline Real highest() { return Real(NumTraits<double>::highest()); }
  static inline Real lowest() { return Real(NumTraits<double>::lowest()); }
  static inline int digits10() { return NumTraits<double>::digits10(); }
};
namespace internal {
template <>
struct abs2_impl<asmc::Interval> {
  static inline asmc::Interval run(const asmc::Interval& x) { return boost::numeric::square(x); }
};
template <class T, bool = std::is_arithmetic_v<T>>
struct asmc_interval_promote {};
template <class T>
struct asmc_interval_promote<T, true> {
  using type = double;
};
/// Only arithmetic types are promoted to Interval in `expr * scalar`: Boost's interval has an
/// unconstrained converting constructor, which would make Eigen take a matrix for a scalar.
template <class T>
struct promote_scalar_arg<asmc::Interval, T, false> : asmc_interval_promote<T> {};
template <class T, bool = std::is_arithmetic_v<T> || std::is_same_v<T, asmc::Interval>>
struct asmc_interval_ad_promote {};
template <class T>
struct asmc_interval_ad_promote<T, true> {
  using type = asmc::Interval;
};
template <class T, int Size, int Max>
struct promote_scalar_arg<Eigen::AutoDiffScalar<Eigen::Matrix<asmc::Interval, Size, 1, 0, Max, 1>>,
                          T, false> : asmc_interval_ad_promote<T> {};
}  // namespace internal
}  // namespace Eigen

namespace asmc {

/// Eigen vectors of intervals (boxes) and AutoDiff over intervals (gradient enclosures).
using IntervalVector = Eigen::Matrix<Interval, Eigen::Dynamic, 1>;
using IntervalAutoDiff = Eigen::AutoDiffScalar<IntervalVector>;
/// Gradient vectors of exactly N components stored in place (N = Eigen::Dynamic: on the
/// heap, sized at run time), and the AutoDiff over intervals with them: `IntervalAutoDiffN<N>`
/// allocates nothing, so the mean-value form of a box of at most N variables runs without
/// the heap. A box of d < N variables uses the first d components; the others stay exactly
/// zero. Fixed N is also what makes a plant's constants safe: a scalar built from a number
/// (`S(9.81)`, `S(grav) / S(l)`) carries N zero derivatives, so every operand of every
/// expression has gradients of one size. With heap gradients a constant has none, and an
/// unnamed constant sub-expression meeting a variable (`-(grav / l) * sin(q)`) combined sizes
/// 0 and n: an Eigen assertion, undefined values without asserts (docs/verification.md).
template <int N>
using IntervalGradient = Eigen::Matrix<Interval, N, 1>;
template <int N>
using IntervalAutoDiffN = Eigen::AutoDiffScalar<IntervalGradient<N>>;
/// AutoDiff over intervals with in-place (fixed-size) gradients.
template <class S>
inline constexpr bool is_in_place_interval_ad = false;
template <int N>
inline constexpr bool is_in_place_interval_ad<IntervalAutoDiffN<N>> = N != Eigen::Dynamic;
/// One of MarginProperty's in-place gradient sizes (boxes of up to 8 variables: the SMC
/// properties of one or two degrees of freedom with their parameters).
inline constexpr int kSmallGradient = 8;

// ---- construction ---------------------------------------------------------------------

/// [lo, hi]; throws InputError when lo > hi or either is NaN.
inline Interval make_interval(double lo, double hi) {
  if (!(lo <= hi))
    throw InputError("",
                     "interval [" + std::to_string(lo) + ", " + std::to_string(hi) + "] is empty");
  return Interval(lo, hi);
}

/// An interval that surely contains the real number written in decimal `text` (e.g.
/// "0.1"): the nearest double widened by one ulp on each side (exact values stay exact
/// only when they round-trip; the widening is always sound).
inline Interval interval_from_decimal(const std::string& text) {
  std::size_t used = 0;
  double r = 0;
  try {
    r = std::stod(text, &used);
  } catch (const std::exception&) {
    throw InputError("", "not a number: '" + text + "'");
  }
  if (used != text.size() || !std::isfinite(r))
    throw InputError("", "not a finite number: '" + text + "'");
  return Interval(std::nextafter(r, -std::numeric_limits<double>::infinity()),
                  std::nextafter(r, std::numeric_limits<double>::infinity()));
}

// ---- customization points of scalar.hpp -----------------------------------------------

/// Set-valued sign: 1 or -1 when the sign is certain, [-1, 1] when the interval meets 0.
inline Interval sign(const Interval& x) {
  if (x.lower() > 0.0) return Interval(1.0);
  if (x.upper() < 0.0) return Interval(-1.0);
  return Interval(-1.0, 1.0);
}
/// sat is monotone: clamp both ends.
inline Interval sat(const Interval& x) {
  return Interval(asmc::sat(x.lower()), asmc::sat(x.upper()));
}
/// [z]_+ = max(z, 0), monotone.
inline Interval pos(const Interval& x) {
  return Interval(asmc::pos(x.lower()), asmc::pos(x.upper()));
}
inline Tri is_positive(const Interval& x) {
  if (x.lower() > 0.0) return Tri::True;
  if (x.upper() <= 0.0) return Tri::False;
  return Tri::Unknown;
}
inline Tri is_negative(const Interval& x) {
  if (x.upper() < 0.0) return Tri::True;
  if (x.lower() >= 0.0) return Tri::False;
  return Tri::Unknown;
}
inline Tri is_less(const Interval& a, const Interval& b) {
  if (a.upper() < b.lower()) return Tri::True;
  if (a.lower() >= b.upper()) return Tri::False;
  return Tri::Unknown;
}
/// Is x the point [0, 0]? (Interval itself only: Boost's unconstrained converting
/// constructor would otherwise offer this overload to any scalar, e.g. AutoDiff over double.)
template <std::same_as<Interval> T>
bool exactly_zero(const T& x) {
  return x.lower() == 0.0 && x.upper() == 0.0;
}
/// The midpoint (rounded to nearest).
inline double value_of(const Interval& x) {
  return boost::numeric::median(x);
}
/// Selection on a three-valued condition: the hull of both branches when undecided.
inline Interval if_then_else(Tri c, const Interval& a, const Interval& b) {
  if (c == Tri::True) return a;
  if (c == Tri::False) return b;
  return boost::numeric::hull(a, b);
}
/// x^2 as a set (tighter than x * x when x meets 0).
inline Interval abs2(const Interval& x) {
  return boost::numeric::square(x);
}
inline const Interval& conj(const Interval& x) {
  return x;
}
inline const Interval& real(const Interval& x) {
  return x;
}
inline Interval imag(const Interval&) {
  return Interval(0.0);
}
inline bool isfinite(const Interval& x) {
  return std::isfinite(x.lower()) && std::isfinite(x.upper());
}
inline bool isnan(const Interval& x) {
  return std::isnan(x.lower()) || std::isnan(x.upper());
}
inline bool isinf(const Interval& x) {
  return std::isinf(x.lower()) || std::isinf(x.upper());
}

/// Does the interval contain the point?
inline bool contains(const Interval& x, double v) {
  return x.lower() <= v && v <= x.upper();
}

// ---- non-throwing raw comparisons (Eigen internals only; "certainly" semantics) --------
// Exact-match free functions beat Boost's throwing member operators in overload resolution;
// they are found by ADL because IntervalRoundingPolicy lives in namespace asmc.
inline bool operator<(const Interval& a, const Interval& b) {
  return a.upper() < b.lower();
}
inline bool operator>(const Interval& a, const Interval& b) {
  return a.lower() > b.upper();
}
inline bool operator<=(const Interval& a, const Interval& b) {
  return a.upper() <= b.lower();
}
inline bool operator>=(const Interval& a, const Interval& b) {
  return a.lower() >= b.upper();
}
inline bool operator==(const Interval& a, const Interval& b) {
  return a.lower() == a.upper() && b.lower() == b.upper() && a.lower() == b.lower();
}
inline bool operator!=(const Interval& a, const Interval& b) {
  return !(a == b);
}
inline bool operator<(const Interval& a, double b) {
  return a.upper() < b;
}
inline bool operator>(const Interval& a, double b) {
  return a.lower() > b;
}
inline bool operator<=(const Interval& a, double b) {
  return a.upper() <= b;
}
inline bool operator>=(const Interval& a, double b) {
  return a.lower() >= b;
}
inline bool operator==(const Interval& a, double b) {
  return a.lower() == b && a.upper() == b;
}
inline bool operator!=(const Interval& a, double b) {
  return !(a == b);
}
inline bool operator<(double a, const Interval& b) {
  return a < b.lower();
}
inline bool operator>(double a, const Interval& b) {
  return a > b.upper();
}
inline bool operator<=(double a, const Interval& b) {
  return a <= b.lower();
}
inline bool operator>=(double a, const Interval& b) {
  return a >= b.upper();
}
inline bool operator==(double a, const Interval& b) {
  return b == a;
}
inline bool operator!=(double a, const Interval& b) {
  return b != a;
}

// ---- AutoDiff over intervals ------------------------------------------------------------
// For every AutoDiffScalar whose derivatives are intervals: IntervalAutoDiff,
// IntervalAutoDiffN<Max> and the expressions of either (x * y). The constraint makes these
// more specialized than autodiff.hpp's rules for double (and Eigen's own abs), which would
// give a jump of sign a zero derivative: unsound for an interval that meets 0.

/// Derivative types (vectors or expressions) of interval scalars.
template <class D>
concept IntervalDerivatives =
    std::is_same_v<typename Eigen::internal::remove_all<D>::type::Scalar, Interval>;
/// The AutoDiff scalar an expression of derivatives D evaluates to.
template <class D>
using IntervalAutoDiffOf =
    Eigen::AutoDiffScalar<typename Eigen::internal::remove_all<D>::type::PlainObject>;

/// sign: zero derivative where the sign is certain; where the interval meets 0 the function
/// jumps, so the derivative enclosure is the whole line in every variable x depends on (a
/// mean-value form over such a box is then useless and the verifier drops it), and 0 in the
/// others (exactly zero derivatives of x: the unused ones of an in-place gradient included).
template <IntervalDerivatives D>
IntervalAutoDiffOf<D> sign(const Eigen::AutoDiffScalar<D>& x) {
  using Der = typename IntervalAutoDiffOf<D>::DerType;
  const Eigen::Index n = x.derivatives().size();
  const Interval s = sign(x.value());
  IntervalAutoDiffOf<D> out(s, Der::Zero(n));
  if (s.lower() != s.upper())
    for (Eigen::Index i = 0; i < n; ++i)
      if (!exactly_zero(x.derivatives()(i))) out.derivatives()(i) = Interval::whole();
  return out;
}
/// sat: derivative 1 inside (-1, 1), 0 outside, [0, 1] across.
template <IntervalDerivatives D>
IntervalAutoDiffOf<D> sat(const Eigen::AutoDiffScalar<D>& x) {
  const Interval v = x.value();
  Interval slope(0.0);
  if (v.lower() >= -1.0 && v.upper() <= 1.0)
    slope = Interval(1.0);
  else if (v.upper() > -1.0 && v.lower() < 1.0)
    slope = Interval(0.0, 1.0);
  return IntervalAutoDiffOf<D>(sat(v), x.derivatives() * slope);
}
template <IntervalDerivatives D>
IntervalAutoDiffOf<D> pos(const Eigen::AutoDiffScalar<D>& x) {
  const Interval v = x.value();
  const Interval slope =
      v.lower() >= 0.0 ? Interval(1.0) : (v.upper() <= 0.0 ? Interval(0.0) : Interval(0.0, 1.0));
  return IntervalAutoDiffOf<D>(pos(v), x.derivatives() * slope);
}
/// |x| with derivative sign(x) as a set (Eigen's own abs would pick one side).
template <IntervalDerivatives D>
IntervalAutoDiffOf<D> abs(const Eigen::AutoDiffScalar<D>& x) {
  return IntervalAutoDiffOf<D>(boost::numeric::abs(x.value()), x.derivatives() * sign(x.value()));
}
/// Exactly 0 with zero derivatives (or none): a structural zero of the box's function.
template <IntervalDerivatives D>
bool exactly_zero(const Eigen::AutoDiffScalar<D>& x) {
  if (!exactly_zero(x.value())) return false;
  for (Eigen::Index i = 0; i < x.derivatives().size(); ++i)
    if (!exactly_zero(x.derivatives()(i))) return false;
  return true;
}
template <IntervalDerivatives D>
Tri is_positive(const Eigen::AutoDiffScalar<D>& x) {
  return is_positive(x.value());
}
template <IntervalDerivatives D>
Tri is_negative(const Eigen::AutoDiffScalar<D>& x) {
  return is_negative(x.value());
}
template <IntervalDerivatives D>
double value_of(const Eigen::AutoDiffScalar<D>& x) {
  return value_of(x.value());
}

/// Seeds the box as independent variables in `ad` (resized to the box): component i gets
/// derivative e_i. With N fixed and `ad` of the box's size already, nothing is allocated;
/// a box of more than N variables throws std::length_error.
template <int N>
void make_independent_into(const IntervalVector& box,
                           Eigen::Matrix<IntervalAutoDiffN<N>, Eigen::Dynamic, 1>& ad) {
  const Eigen::Index n = box.size();
  if (N != Eigen::Dynamic && n > N)
    throw std::length_error("make_independent_into: more variables than the gradient holds");
  ad.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    ad(i).value() = box(i);
    if constexpr (N == Eigen::Dynamic)
      ad(i).derivatives().setZero(n);
    else
      ad(i).derivatives().setZero();
    ad(i).derivatives()(i) = Interval(1.0);
  }
}
/// The same, returned (heap-stored gradients).
inline Eigen::Matrix<IntervalAutoDiff, Eigen::Dynamic, 1> make_independent(
    const IntervalVector& box) {
  Eigen::Matrix<IntervalAutoDiff, Eigen::Dynamic, 1> ad;
  make_independent_into(box, ad);
  return ad;
}

// ---- start-up self-test -----------------------------------------------------------------

/// Throws NumericalFailure when directed rounding is not honoured (e.g. a build without
/// -frounding-math folded the operations, or the FPU ignores the mode).
inline void check_interval_rounding() {
  volatile double one_v = 1.0, three_v = 3.0, tiny_v = 1e-300;
  const double one = one_v, three = three_v, tiny = tiny_v;
  const Interval third = Interval(one) / Interval(three);
  if (!(third.lower() < third.upper()))
    throw NumericalFailure(
        "interval self-test: 1/3 rounded down equals 1/3 rounded up; directed rounding is not "
        "honoured");
  const Interval s = Interval(one) + Interval(tiny);
  if (!(s.upper() > 1.0) || !(s.lower() == 1.0))
    throw NumericalFailure(
        "interval self-test: 1 + 1e-300 is not enclosed; directed rounding is not honoured");
  const Interval d = Interval(one) - Interval(tiny);
  if (!(d.lower() < 1.0))
    throw NumericalFailure(
        "interval self-test: 1 - 1e-300 is not enclosed; directed rounding is not honoured");
  const Interval e = boost::numeric::exp(Interval(one));
  if (!(e.lower() < 2.718281828459045 && 2.718281828459045 < e.upper()))
    throw NumericalFailure("interval self-test: exp(1) enclosure does not contain e");
  const Interval r = boost::numeric::sqrt(Interval(2.0));
  if (!(r.lower() * r.lower() <= 2.0 && !(r.lower() == r.upper())))
    throw NumericalFailure("interval self-test: sqrt(2) enclosure is wrong");
  // The error-free transformations of directed_rounding.hpp need round-to-nearest.
  if (std::fegetround() != FE_TONEAREST)
    throw NumericalFailure("interval self-test: the FPU is not in round-to-nearest mode");
}

}  // namespace asmc
