// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Directed rounding of + - * / on doubles without touching the FPU's rounding mode.
///
/// Each operation is done once in round-to-nearest; an error-free transformation gives the
/// exact rounding error (TwoSum for + and -, an FMA for the product error and for the
/// division residual), and the result moves one ulp up (or down) exactly when the error
/// says the true value lies above (or below) it. That is the correctly rounded upward
/// (downward) result, bit for bit what the FPU gives in that mode
/// (proofs_tests/model/directed_rounding_test.cpp checks it against the hardware), at a
/// few flops instead of three rounding-mode switches (fegetround + 2 fesetround were 65 %
/// of the branch and bound's time).
///
/// The transformations are exact only away from overflow and underflow; there, and for
/// non-finite operands, each function falls back to the hardware: it switches the mode,
/// computes, and restores it. Requires round-to-nearest as the current mode (the C default;
/// `check_interval_rounding()` asserts it).
#include <bit>
#include <cfenv>
#include <cmath>
#include <cstdint>
#include <limits>

namespace asmc::rounding {

/// The next double towards +inf (x finite or -inf; +inf and NaN unchanged).
inline double next_up(double x) {
  if (!(x < std::numeric_limits<double>::infinity())) return x;
  if (x == 0.0) return std::numeric_limits<double>::denorm_min();
  auto bits = std::bit_cast<std::uint64_t>(x);
  bits = x > 0.0 ? bits + 1 : bits - 1;
  return std::bit_cast<double>(bits);
}
/// The next double towards -inf.
inline double next_down(double x) {
  return -next_up(-x);
}

namespace detail {
// Below these magnitudes an error term may underflow, above them an intermediate may
// overflow: the hardware decides there (rare in practice).
inline constexpr double kTiny = 0x1p-960;
inline constexpr double kHuge = 0x1p+1000;

inline bool safe(double v) {
  const double a = std::fabs(v);
  return a >= kTiny && a <= kHuge;
}

/// op(x, y) evaluated with the FPU in `mode`, the previous mode restored. The operands are
/// read through volatile after the switch: GCC does not order floating-point operations with
/// fesetround even under -frounding-math (GCC bug 34678), and reused the round-to-nearest
/// x * y computed before the switch (an underflowing product came out 0 rounded up).
template <class Op>
double in_mode(int mode, double x, double y, Op op) {
  volatile double vx = x, vy = y;
  const int saved = std::fegetround();
  std::fesetround(mode);
  volatile double r = op(vx, vy);
  std::fesetround(saved);
  return r;
}
}  // namespace detail

/// x + y rounded towards +inf (up = true) or -inf.
inline double add(double x, double y, bool up) {
  // TwoSum is exact for all finite operands, subnormal ones included, unless it overflows.
  if (!(std::fabs(x) <= detail::kHuge && std::fabs(y) <= detail::kHuge))
    return detail::in_mode(up ? FE_UPWARD : FE_DOWNWARD, x, y,
                           [](double a, double b) { return a + b; });
  const double s = x + y;
  const double bp = s - x;
  const double e = (x - (s - bp)) + (y - bp);  // TwoSum: s + e == x + y exactly
  if (up) return e > 0.0 ? next_up(s) : s;
  return e < 0.0 ? next_down(s) : s;
}

/// x * y rounded towards +inf (up = true) or -inf.
inline double mul(double x, double y, bool up) {
  const double p = x * y;
  if (!detail::safe(p)) {
    if ((x == 0.0 || y == 0.0) && std::isfinite(x) && std::isfinite(y)) return p;  // exact 0
    return detail::in_mode(up ? FE_UPWARD : FE_DOWNWARD, x, y,
                           [](double a, double b) { return a * b; });
  }
  const double e = std::fma(x, y, -p);  // p + e == x y exactly (no underflow here)
  if (up) return e > 0.0 ? next_up(p) : p;
  return e < 0.0 ? next_down(p) : p;
}

/// x / y rounded towards +inf (up = true) or -inf.
inline double div(double x, double y, bool up) {
  const double q = x / y;
  if (!detail::safe(q) || !detail::safe(x) || !detail::safe(y)) {
    if (x == 0.0 && y != 0.0 && !std::isnan(y)) return q;  // exact 0
    return detail::in_mode(up ? FE_UPWARD : FE_DOWNWARD, x, y,
                           [](double a, double b) { return a / b; });
  }
  // x / y = q + r / y with r = x - q y exact (q is the nearest quotient, no underflow here)
  const double r = std::fma(-q, y, x);
  const bool above = (r > 0.0 && y > 0.0) || (r < 0.0 && y < 0.0);
  const bool below = (r < 0.0 && y > 0.0) || (r > 0.0 && y < 0.0);
  if (up) return above ? next_up(q) : q;
  return below ? next_down(q) : q;
}

/// sqrt(x) rounded towards +inf (up = true) or -inf; NaN for x < 0.
inline double sqrt(double x, bool up) {
  if (x <= 0.0) return x == 0.0 ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  const double r = std::sqrt(x);
  if (!std::isfinite(r) || !detail::safe(x))
    return detail::in_mode(up ? FE_UPWARD : FE_DOWNWARD, x, 0.0,
                           [](double a, double) { return std::sqrt(a); });
  const double e = std::fma(r, r, -x);  // r^2 - x exactly: its sign places sqrt(x)
  if (up) return e < 0.0 ? next_up(r) : r;
  return e > 0.0 ? next_down(r) : r;
}

}  // namespace asmc::rounding
