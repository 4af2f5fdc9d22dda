// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Customization points of the generic scalar (STYLE A.4). Generic code never writes
/// `if (x > 0)` or `std::abs(x)`: it calls these, and each backend (double here,
/// AutoDiff in autodiff.hpp, intervals in interval.hpp) overloads them.
///
/// Predicates answer with a Tri (certainly true, certainly false, or unknown); for `double`
/// the answer is never unknown. Generic code that must branch asks `certainly(...)` or
/// `possibly(...)` explicitly, so intervals never throw inside a search.
#include <cmath>
#include <type_traits>

namespace asmc {

/// Three-valued truth: the answer of a predicate on a scalar that may be a set.
enum class Tri { False = 0, True = 1, Unknown = 2 };

constexpr bool certainly(Tri t) {
  return t == Tri::True;
}
constexpr bool possibly(Tri t) {
  return t != Tri::False;
}
constexpr Tri tri(bool b) {
  return b ? Tri::True : Tri::False;
}

// ---- double ---------------------------------------------------------------------------

/// sign(z) in {-1, 0, 1}; 0 at z = 0, which is one element of the set-valued sign of (2.4).
inline double sign(double x) {
  return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0);
}
/// Saturation sat(z) = clamp(z, -1, 1): the boundary-layer replacement of sign.
inline double sat(double x) {
  return x > 1.0 ? 1.0 : (x < -1.0 ? -1.0 : x);
}
/// Positive part [z]_+ = max(z, 0).
inline double pos(double x) {
  return x > 0.0 ? x : 0.0;
}
inline Tri is_positive(double x) {
  return tri(x > 0.0);
}
inline Tri is_negative(double x) {
  return tri(x < 0.0);
}
inline Tri is_less(double a, double b) {
  return tri(a < b);
}
/// Is x exactly 0 (a structural zero, e.g. an off-diagonal entry of a diagonal matrix)?
inline bool exactly_zero(double x) {
  return x == 0.0;
}
/// The double value of a scalar (midpoint for sets, value for AutoDiff).
inline double value_of(double x) {
  return x;
}
/// if_then_else(c, a, b) for double conditions: plain selection.
inline double if_then_else(bool c, double a, double b) {
  return c ? a : b;
}

/// `Scalar(p) / Scalar(q)`: an exact rational constant in generic code (STYLE D.2).
template <class Scalar>
Scalar ratio(int p, int q) {
  return Scalar(p) / Scalar(q);
}

}  // namespace asmc
