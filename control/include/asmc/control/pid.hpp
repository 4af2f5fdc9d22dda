// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Baselines of chapter 5.2: PID and a single-neuron adaptive PID.
///
/// PID (per axis, e = x1* - x1, e' = -x2 for a constant target):
///   u = Kp e + Ki z - Kd x2,   z' = e.
/// Adaptive PID: the seed cites a "neural" adaptive PID [68] without giving it. We use the
/// classical single-neuron adaptive PID with the supervised Hebb rule (the common "neuron
/// PID" of the 1990s), in continuous time, per axis i with inputs q = (z, e, -x2):
///   u_i = K sum_j w_ij q_ij / sum_j |w_ij|,      w_ij' = eta_j e_i u_i q_ij.
/// The normalization keeps |u_i| <= K max_j |q_ij| whatever the weights do.
#include "asmc/model/affine_plant.hpp"
#include "asmc/scalar/scalar.hpp"

namespace asmc {

template <class Scalar>
VecN<Scalar> compute_pid(const VecN<Scalar>& kp, const VecN<Scalar>& ki, const VecN<Scalar>& kd,
                         const VecN<Scalar>& e, const VecN<Scalar>& integral,
                         const VecN<Scalar>& x2) {
  return kp.cwiseProduct(e) + ki.cwiseProduct(integral) - kd.cwiseProduct(x2);
}

/// One axis of the single-neuron PID: output u and the weight rates dw (size 3).
template <class Scalar>
Scalar compute_neuron_pid(const Scalar& K, const Eigen::Matrix<Scalar, 3, 1>& eta,
                          const Eigen::Matrix<Scalar, 3, 1>& w,
                          const Eigen::Matrix<Scalar, 3, 1>& q, const Scalar& e,
                          Eigen::Matrix<Scalar, 3, 1>& dw) {
  using std::abs;
  Scalar norm1 = abs(w(0)) + abs(w(1)) + abs(w(2));
  if (!certainly(is_positive(norm1))) norm1 = Scalar(1);
  const Scalar u = K * w.dot(q) / norm1;
  dw = (e * u) * eta.cwiseProduct(q);
  return u;
}

}  // namespace asmc
