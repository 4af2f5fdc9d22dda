// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The linear sliding surface (2.2)/(3.7)/(2.22): sigma = x2 + C (x1 - x1*), C = diag(c).
#include "asmc/model/affine_plant.hpp"
#include "asmc/scalar/scalar.hpp"

namespace asmc {

/// sigma(x) of (2.2), for any scalar.
template <class Scalar>
VecN<Scalar> compute_sigma(const VecN<Scalar>& x1, const VecN<Scalar>& x2, const VecN<Scalar>& c,
                           const VecN<Scalar>& x1_target) {
  return x2 + c.cwiseProduct(x1 - x1_target);
}

/// Sign(sigma) of (2.4): componentwise sign through the scalar's customization point, so an
/// interval containing 0 gives [-1, 1] (the set-valued sign).
template <class Scalar>
VecN<Scalar> compute_sign(const VecN<Scalar>& s) {
  VecN<Scalar> out(s.size());
  for (Eigen::Index i = 0; i < s.size(); ++i) out(i) = sign(s(i));
  return out;
}

}  // namespace asmc
