// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The generic uncertain second-order affine plant (2.1)/(3.1):
///   x1' = x2,   x2' = f(x, t) + g(x1, t) u + xi(x, t),   y = x1,
/// with f and g known and xi the unknown part (a disturbance model, disturbance.hpp).
///
/// A plant is a `...Tpl<Scalar>` type with immutable coefficients (STYLE A.1) satisfying
/// `SecondOrderAffinePlant`: `dof()`, `drift(x1, x2, t)` = f and `input_matrix(x1, t)` = g,
/// evaluated in the plant's own scalar. `cast<S>()` converts the coefficients.
#include <Eigen/Dense>
#include <concepts>

namespace asmc {

/// Vectors and matrices of at most 6 degrees of freedom: no heap in the hot path.
template <class Scalar>
using VecN = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1>;
template <class Scalar>
using MatN = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, 6>;
/// Full second-order state x = (x1, x2) of at most 12 components.
template <class Scalar>
using VecX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, Eigen::ColMajor, 12, 1>;

template <class P>
concept SecondOrderAffinePlant = requires(const P& p, const VecN<typename P::Scalar>& v,
                                          typename P::Scalar t) {
  typename P::Scalar;
  { p.dof() } -> std::convertible_to<int>;
  { p.drift(v, v, t) } -> std::convertible_to<VecN<typename P::Scalar>>;
  { p.input_matrix(v, t) } -> std::convertible_to<MatN<typename P::Scalar>>;
};

/// x2' = f(x, t) + g(x1, t) u + xi of (2.1), for any plant and scalar.
template <SecondOrderAffinePlant Plant>
VecN<typename Plant::Scalar> compute_acceleration(const Plant& plant,
                                                  const VecN<typename Plant::Scalar>& x1,
                                                  const VecN<typename Plant::Scalar>& x2,
                                                  const typename Plant::Scalar& t,
                                                  const VecN<typename Plant::Scalar>& u,
                                                  const VecN<typename Plant::Scalar>& xi) {
  return plant.drift(x1, x2, t) + plant.input_matrix(x1, t) * u + xi;
}

/// A linear instance of (2.1): f = -K x1 - B x2, g constant. The textbook test plant
/// (double integrator for K = B = 0) of the property tests.
template <class Scalar_>
class LinearAffinePlantTpl {
 public:
  using Scalar = Scalar_;
  LinearAffinePlantTpl(MatN<Scalar> stiffness, MatN<Scalar> damping, MatN<Scalar> g)
      : K_(std::move(stiffness)), B_(std::move(damping)), g_(std::move(g)) {}
  /// From matrix expressions (cast<S>()), evaluated into the coefficients in place.
  template <class DK, class DB, class DG>
  LinearAffinePlantTpl(const Eigen::MatrixBase<DK>& stiffness, const Eigen::MatrixBase<DB>& damping,
                       const Eigen::MatrixBase<DG>& g)
      : K_(stiffness), B_(damping), g_(g) {}

  int dof() const { return static_cast<int>(g_.rows()); }
  VecN<Scalar> drift(const VecN<Scalar>& x1, const VecN<Scalar>& x2, const Scalar&) const {
    return -(K_ * x1) - B_ * x2;
  }
  MatN<Scalar> input_matrix(const VecN<Scalar>&, const Scalar&) const { return g_; }

  template <class S>
  LinearAffinePlantTpl<S> cast() const {
    return {K_.template cast<S>(), B_.template cast<S>(), g_.template cast<S>()};
  }

 private:
  MatN<Scalar> K_, B_, g_;
};
using LinearAffinePlant = LinearAffinePlantTpl<double>;

}  // namespace asmc
