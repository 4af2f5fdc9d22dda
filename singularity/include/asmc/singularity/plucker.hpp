// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Plücker vectors of lines (seed appendix C.1) and the line matrix of the hexapod legs,
/// generic in Scalar (double, AutoDiff, asmc::Interval).
///
/// A line through M1, M2 has the Plücker vector [p, q] = [M1M2, OM1 x OM2] (O: the base
/// origin); p.q = 0. The normalized vector divides both by |M1M2|. The reciprocal product
/// p1.q2 + q1.p2 vanishes iff the two lines are coplanar (meet, possibly at infinity).
///
/// The hexapod's line matrix W has one row per leg. In the unit-consistent form used by the
/// analyser, row i is [n_i, m_i / L] with n_i the unit leg direction, m_i = A_i x n_i its
/// moment about O and L the characteristic length (HexapodGeometry::characteristic_length):
/// W is dimensionless, and W s = 0 for the twist s = (v_O, L w) (v_O: velocity of the body
/// point at O, w: angular velocity) is exactly l' = 0 for every leg.
#include <Eigen/Dense>

#include "asmc/model/hexapod.hpp"

namespace asmc::singularity {

template <class Scalar>
using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
template <class Scalar>
using Vec6 = Eigen::Matrix<Scalar, 6, 1>;
template <class Scalar>
using Mat6 = Eigen::Matrix<Scalar, 6, 6>;

/// Non-normalized Plücker vector [M1M2, OM1 x OM2] of the line through M1 and M2.
template <class Scalar>
Vec6<Scalar> plucker_through(const Vec3<Scalar>& m1, const Vec3<Scalar>& m2) {
  Vec6<Scalar> l;
  l.template head<3>() = m2 - m1;
  l.template tail<3>() = m1.cross(m2);
  return l;
}

/// Normalized Plücker vector [M1M2, OM1 x OM2] / |M1M2|.
template <class Scalar>
Vec6<Scalar> normalized_plucker_through(const Vec3<Scalar>& m1, const Vec3<Scalar>& m2) {
  using std::sqrt;
  const Vec6<Scalar> l = plucker_through(m1, m2);
  return l / Scalar(sqrt(l.template head<3>().squaredNorm()));
}

/// p.q: zero for every Plücker vector of a line (the Klein quadric).
template <class Scalar>
Scalar klein_form(const Vec6<Scalar>& l) {
  return l.template head<3>().dot(l.template tail<3>());
}

/// Reciprocal product p1.q2 + q1.p2: zero iff the lines are coplanar.
template <class Scalar>
Scalar reciprocal_product(const Vec6<Scalar>& a, const Vec6<Scalar>& b) {
  return a.template head<3>().dot(b.template tail<3>()) +
         a.template tail<3>().dot(b.template head<3>());
}

/// Which line matrix: the raw Plücker vectors of the legs A_i -> B_i (rows [B_i - A_i,
/// A_i x B_i], metres and square metres), or the unit-consistent normalized rows
/// [n_i, (A_i x n_i) / L] (dimensionless).
enum class LineForm { Raw, UnitConsistent };

/// The raw 6x6 line matrix (rows = legs) [B_i - A_i, A_i x B_i] of the legs A_i -> B_i
/// (columns of A and B): field operations only, so exact number types instantiate it.
template <class Scalar>
Mat6<Scalar> raw_line_matrix_of_joints(const Eigen::Matrix<Scalar, 3, 6>& A,
                                       const Eigen::Matrix<Scalar, 3, 6>& B) {
  Mat6<Scalar> W;
  for (int i = 0; i < 6; ++i)
    W.row(i) = plucker_through<Scalar>(Vec3<Scalar>(A.col(i)), Vec3<Scalar>(B.col(i))).transpose();
  return W;
}

/// The 6x6 line matrix (rows = legs) of the legs A_i -> B_i (columns of A and B).
template <class Scalar>
Mat6<Scalar> line_matrix_of_joints(const Eigen::Matrix<Scalar, 3, 6>& A,
                                   const Eigen::Matrix<Scalar, 3, 6>& B, LineForm form,
                                   const Scalar& length) {
  using std::sqrt;
  Mat6<Scalar> W = raw_line_matrix_of_joints<Scalar>(A, B);
  if (form == LineForm::UnitConsistent)
    for (int i = 0; i < 6; ++i) {
      Vec6<Scalar> l = W.row(i).transpose();  // contiguous: the same sums as before
      l /= Scalar(sqrt(l.template head<3>().squaredNorm()));
      l.template tail<3>() /= length;
      W.row(i) = l.transpose();
    }
  return W;
}

/// The 6x6 line matrix of the legs at pose q (rows = legs).
template <class Scalar>
Mat6<Scalar> leg_line_matrix(const HexapodTpl<Scalar>& h, const VecN<Scalar>& q, LineForm form,
                             const Scalar& length) {
  return line_matrix_of_joints<Scalar>(h.base_joints(), h.joint_positions(q), form, length);
}

}  // namespace asmc::singularity
