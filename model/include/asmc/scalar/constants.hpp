// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The constants pi and e in a scalar's own arithmetic (the `pi` and `e` of formula
/// programs, asmc/expr/formula.hpp): a customization point of the generic scalar.
///
/// `ScalarConstants<Scalar>::pi()` and `::e()`: the correctly rounded doubles for double; a
/// constant (no derivative) of the value type's constants for AutoDiff; any other scalar
/// computes 4 atan(1) and exp(1) in its own arithmetic, which is sound whenever its atan and
/// exp are. For `Interval` (interval.hpp) that is 4 atan([1, 1]) and exp([1, 1]), each
/// widened outward by the interval backend (a few ulps wide): enclosures of the true pi
/// and e, which a point interval at the nearest double would miss (both doubles lie below
/// the constants). No specialization for Interval here, so this header needs no
/// interval.hpp and every translation unit sees the same definition.
#include <cmath>
#include <numbers>

#include "asmc/scalar/autodiff.hpp"

namespace asmc {

template <class Scalar>
struct ScalarConstants {
  static Scalar pi() {
    using std::atan;
    return Scalar(4) * atan(Scalar(1));
  }
  static Scalar e() {
    using std::exp;
    return exp(Scalar(1));
  }
};

template <>
struct ScalarConstants<double> {
  static double pi() { return std::numbers::pi; }
  static double e() { return std::numbers::e; }
};

template <class D>
struct ScalarConstants<Eigen::AutoDiffScalar<D>> {
  using Value = typename Eigen::AutoDiffScalar<D>::Scalar;
  static Eigen::AutoDiffScalar<D> pi() {
    return Eigen::AutoDiffScalar<D>(ScalarConstants<Value>::pi());
  }
  static Eigen::AutoDiffScalar<D> e() {
    return Eigen::AutoDiffScalar<D>(ScalarConstants<Value>::e());
  }
};

}  // namespace asmc
