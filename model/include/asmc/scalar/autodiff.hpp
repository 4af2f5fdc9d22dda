// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Eigen AutoDiff backend of the generic scalar: forward-mode gradients for
/// Euler-Lagrange checks, Jacobians and mean-value forms.
#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

#include "asmc/scalar/scalar.hpp"

namespace asmc {

/// AutoDiff scalar with a dynamic number of directions.
using AutoDiff = Eigen::AutoDiffScalar<Eigen::VectorXd>;

/// sign has derivative zero off the surface: the value's sign, no derivative.
template <class D>
Eigen::AutoDiffScalar<D> sign(const Eigen::AutoDiffScalar<D>& x) {
  using Der = typename Eigen::AutoDiffScalar<D>::DerType;
  Der zero = Der::Zero(x.derivatives().size());
  return Eigen::AutoDiffScalar<D>(sign(x.value()), zero);
}
/// [x]_+ with derivative 1 where x > 0 and 0 elsewhere (a one-sided choice at the kink x = 0,
/// fine in double; intervals enclose both sides, interval.hpp).
inline AutoDiff pos(const AutoDiff& x) {
  if (x.value() > 0.0) return x;
  return AutoDiff(0.0, Eigen::VectorXd::Zero(x.derivatives().size()));
}
template <class D>
Tri is_positive(const Eigen::AutoDiffScalar<D>& x) {
  return is_positive(x.value());
}
template <class D>
Tri is_negative(const Eigen::AutoDiffScalar<D>& x) {
  return is_negative(x.value());
}
template <class D>
double value_of(const Eigen::AutoDiffScalar<D>& x) {
  return x.value();
}

/// Seed x as the independent variables: x_i gets the unit derivative e_i.
inline Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1> make_independent(const Eigen::VectorXd& x) {
  const Eigen::Index n = x.size();
  Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1> ad(n);
  for (Eigen::Index i = 0; i < n; ++i) ad(i) = AutoDiff(x(i), n, i);
  return ad;
}

/// The Jacobian d y / d x of AutoDiff outputs y seeded by make_independent.
inline Eigen::MatrixXd jacobian_of(const Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1>& y,
                                   Eigen::Index n) {
  Eigen::MatrixXd J(y.size(), n);
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (y(i).derivatives().size() == 0)
      J.row(i).setZero();
    else
      J.row(i) = y(i).derivatives().transpose();
  }
  return J;
}

}  // namespace asmc
