// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/singularity/singular_value_bound.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "asmc/singularity/plucker.hpp"

namespace asmc::singularity {
namespace {

using boost::numeric::norm;

/// True when the interval Cholesky factorization of the symmetric B succeeds with every
/// pivot certainly positive (then every symmetric matrix in B is positive definite).
bool certainly_positive_definite(const MatN<Interval>& B) {
  const Eigen::Index n = B.rows();
  MatN<Interval> L = MatN<Interval>::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Interval d = B(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= boost::numeric::square(L(j, k));
    if (!(d.lower() > 0.0)) return false;
    L(j, j) = boost::numeric::sqrt(d);
    for (Eigen::Index i = j + 1; i < n; ++i) {
      Interval s = B(i, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s / L(j, j);
    }
  }
  return true;
}

/// Rigorous enclosure of sigma_min of the point matrix Ac (doubles, exact entries).
Interval enclose_point(const Eigen::MatrixXd& Ac) {
  const Eigen::Index n = Ac.rows();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ac, Eigen::ComputeFullV);
  const double s = svd.singularValues()(n - 1);
  const Eigen::VectorXd v = svd.matrixV().col(n - 1);
  const MatN<Interval> A = Ac.cast<Interval>();
  // upper: ||A v|| / ||v|| with outward rounding
  const VecN<Interval> Av = A * v.cast<Interval>();
  const Interval up = boost::numeric::sqrt(Av.squaredNorm()) /
                      boost::numeric::sqrt(VecN<Interval>(v.cast<Interval>()).squaredNorm());
  double lo = 0.0;
  if (std::isfinite(s) && s > 0.0) {
    const MatN<Interval> AtA = A.transpose() * A;
    for (const double f : {1.0 - std::ldexp(1.0, -20), 0.5, 0.125}) {
      const Interval t2 = boost::numeric::square(Interval(f * s));
      if (certainly_positive_definite(AtA - t2 * MatN<Interval>::Identity(n, n))) {
        lo = f * s;
        break;
      }
    }
  }
  return Interval(lo, std::max(lo, up.upper()));
}

/// Upper bound of || A - A_c ||_2 over the interval matrix: sqrt(||R||_1 ||R||_inf), R the
/// entrywise radius max(|lo - c|, |hi - c|), all rounded upward.
double radius_norm_bound(const MatN<Interval>& A, const Eigen::MatrixXd& Ac) {
  const Eigen::Index n = A.rows();
  MatN<Interval> R(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) R(i, j) = Interval(norm(A(i, j) - Interval(Ac(i, j))));
  Interval row_max(0.0), col_max(0.0);
  for (Eigen::Index i = 0; i < n; ++i) {
    Interval r(0.0), c(0.0);
    for (Eigen::Index j = 0; j < n; ++j) r += R(i, j), c += R(j, i);
    row_max = Interval(std::max(row_max.upper(), r.upper()));
    col_max = Interval(std::max(col_max.upper(), c.upper()));
  }
  return boost::numeric::sqrt(row_max * col_max).upper();
}

template <class Build>
Interval enclose_over_pose(const Hexapod& h, const IntervalVector& pose, Build build) {
  if (pose.size() != 6) throw std::invalid_argument("a pose box has 6 intervals");
  try {
    return enclose_smallest_singular_value(build(h.cast<Interval>(), VecN<Interval>(pose)));
  } catch (const std::runtime_error&) {  // an empty interval (a leg of possibly zero length)
    return Interval(0.0, std::numeric_limits<double>::infinity());
  }
}

}  // namespace

Interval enclose_smallest_singular_value(const MatN<Interval>& A) {
  if (A.rows() != A.cols() || A.rows() == 0)
    throw std::invalid_argument("enclose_smallest_singular_value: a square matrix is needed");
  for (Eigen::Index i = 0; i < A.size(); ++i)
    if (!isfinite(A(i))) return Interval(0.0, std::numeric_limits<double>::infinity());
  Eigen::MatrixXd Ac(A.rows(), A.cols());
  for (Eigen::Index i = 0; i < A.size(); ++i) Ac(i) = value_of(A(i));
  const Interval point = enclose_point(Ac);
  const double r = radius_norm_bound(A, Ac);
  const Interval lo = Interval(point.lower()) - Interval(r);
  const Interval hi = Interval(point.upper()) + Interval(r);
  return Interval(std::max(0.0, lo.lower()), hi.upper());
}

Interval enclose_line_matrix_sigma_min(const Hexapod& h, const IntervalVector& pose, double L) {
  return enclose_over_pose(h, pose, [L](const HexapodTpl<Interval>& hi, const VecN<Interval>& q) {
    return MatN<Interval>(leg_line_matrix<Interval>(hi, q, LineForm::UnitConsistent, Interval(L)));
  });
}

Interval enclose_input_matrix_sigma_min(const Hexapod& h, const IntervalVector& pose) {
  return enclose_over_pose(h, pose, [](const HexapodTpl<Interval>& hi, const VecN<Interval>& q) {
    return hi.input_matrix(q, Interval(0.0));
  });
}

}  // namespace asmc::singularity
