// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/singularity/singular_value_bound.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "asmc/scalar/interval.hpp"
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

/// Upper bound of the spectral norm of the entrywise nonnegative R (doubles, upper bounds
/// of |A - A_c|), all rounded upward: the least of
///   sqrt(||R||_1 ||R||_inf),   ||R||_F,   and the Collatz-Wielandt bound
///   ||R||_2^2 = rho(R^T R) <= max_i (R^T R x)_i / x_i  for any x > 0
/// (x: a few power iterations on R^T R in double, floored to stay positive; the bound
/// holds for whatever x is used, so only its evaluation needs outward rounding).
double spectral_norm_bound(const Eigen::MatrixXd& R) {
  const Eigen::Index n = R.rows();
  const MatN<Interval> RI = R.cast<Interval>();
  Interval row_max(0.0), col_max(0.0), frob(0.0);
  for (Eigen::Index i = 0; i < n; ++i) {
    Interval r(0.0), c(0.0);
    for (Eigen::Index j = 0; j < n; ++j) {
      r += RI(i, j), c += RI(j, i);
      frob += boost::numeric::square(RI(i, j));
    }
    row_max = Interval(std::max(row_max.upper(), r.upper()));
    col_max = Interval(std::max(col_max.upper(), c.upper()));
  }
  double best =
      std::min(boost::numeric::sqrt(row_max * col_max).upper(), boost::numeric::sqrt(frob).upper());
  if (!(best > 0.0) || !std::isfinite(best)) return best;
  const Eigen::MatrixXd RtR = R.transpose() * R;
  Eigen::VectorXd x = Eigen::VectorXd::Ones(n);
  for (int it = 0; it < 30; ++it) {
    const Eigen::VectorXd y = RtR * x;
    const double top = y.maxCoeff();
    if (!(top > 0.0) || !std::isfinite(top)) break;
    x = (y / top).cwiseMax(1e-12);
  }
  const VecN<Interval> y = RI.transpose() * (RI * VecN<Interval>(x.cast<Interval>()));
  Interval rho(0.0);
  for (Eigen::Index i = 0; i < n; ++i)
    rho = Interval(std::max(rho.upper(), (y(i) / Interval(x(i))).upper()));
  return std::min(best, boost::numeric::sqrt(rho).upper());
}

/// Midpoint and entrywise radius (upper bounds) of an interval matrix.
void split_mid_rad(const MatN<Interval>& A, Eigen::MatrixXd& Ac, Eigen::MatrixXd& R) {
  Ac.resize(A.rows(), A.cols());
  R.resize(A.rows(), A.cols());
  for (Eigen::Index i = 0; i < A.size(); ++i) {
    Ac(i) = value_of(A(i));
    R(i) = norm(A(i) - Interval(Ac(i)));
  }
}

/// Weyl around Ac with ||A - Ac||_2 <= spectral_norm_bound(R).
Interval weyl(const Eigen::MatrixXd& Ac, const Eigen::MatrixXd& R) {
  const Interval point = enclose_point(Ac);
  const double r = spectral_norm_bound(R);
  const Interval lo = Interval(point.lower()) - Interval(r);
  const Interval hi = Interval(point.upper()) + Interval(r);
  return Interval(std::max(0.0, lo.lower()), hi.upper());
}

/// A lower bound of sigma_min over { A_c' + sum_k S_k d_k : A_c' in at_centre, S_k in
/// slopes[k], d_k in offsets(k) } by preconditioning: with the double SVD A_c = U S V^T of
/// the midpoint, B = U^T A V is enclosed as U^T at_centre V + sum_k (U^T S_k V) d_k (an
/// interval matrix close to diagonal, whose (n, n) entry varies like sigma_min itself to
/// first order, unlike ||A - A_c||_2 in Weyl's bound), then t is certified by the interval
/// Cholesky factorization of B^T B - t^2 I (sigma_min(B) > t), and
/// sigma_min(A) >= sigma_min(B) / (||U||_2 ||V||_2), ||U||_2^2 <= 1 + ||U^T U - I||_F
/// (U, V are only nearly orthogonal in floating point).
double preconditioned_lower(const MatN<Interval>& at_centre,
                            const std::vector<MatN<Interval>>& slopes,
                            const IntervalVector& offsets) {
  const Eigen::Index n = at_centre.rows();
  Eigen::MatrixXd Ac(n, n);
  for (Eigen::Index i = 0; i < Ac.size(); ++i) Ac(i) = value_of(at_centre(i));
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ac, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double s = svd.singularValues()(n - 1);
  if (!(s > 0.0) || !std::isfinite(s)) return 0.0;
  const MatN<Interval> U = svd.matrixU().cast<Interval>(), V = svd.matrixV().cast<Interval>();
  const MatN<Interval> Ut = U.transpose();
  MatN<Interval> B = Ut * at_centre * V;
  for (std::size_t k = 0; k < slopes.size(); ++k)
    B += (Ut * slopes[k] * V) * offsets(static_cast<Eigen::Index>(k));
  for (Eigen::Index i = 0; i < B.size(); ++i)
    if (!isfinite(B(i))) return 0.0;
  MatN<Interval> BtB(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i; j < n; ++j) {
      Interval acc(0.0);
      for (Eigen::Index k = 0; k < n; ++k)
        acc += i == j ? boost::numeric::square(B(k, i)) : B(k, i) * B(k, j);
      BtB(i, j) = BtB(j, i) = acc;
    }
  const auto passes = [&](double t) {
    const Interval t2 = boost::numeric::square(Interval(t));
    return certainly_positive_definite(BtB - t2 * MatN<Interval>::Identity(n, n));
  };
  double pass = 0.0, fail = s;
  for (const double f : {0.999, 0.99, 0.97, 0.93, 0.85, 0.7, 0.5, 0.3, 0.1, 0.01}) {
    if (passes(f * s)) {
      pass = f * s;
      break;
    }
    fail = f * s;
  }
  if (pass == 0.0) return 0.0;
  for (int it = 0; it < 6; ++it) {
    const double mid = 0.5 * (pass + fail);
    (passes(mid) ? pass : fail) = mid;
  }
  const auto norm_upper = [n](const MatN<Interval>& Q) {
    const MatN<Interval> D = Q.transpose() * Q - MatN<Interval>::Identity(n, n);
    Interval f(0.0);
    for (Eigen::Index i = 0; i < D.size(); ++i) f += boost::numeric::square(D(i));
    return boost::numeric::sqrt(Interval(1.0) + boost::numeric::sqrt(f));
  };
  return (Interval(pass) / (norm_upper(U) * norm_upper(V))).lower();
}

/// build(h, q) over the pose box: the natural extension, the value at the box centre c and
/// the slopes dA/dq_k over the box (AutoDiff over intervals), so that for every q in the box
///   A(q) in A(c) + sum_k dA/dq_k(box) (q_k - c_k)   (mean-value form).
struct PoseTerms {
  MatN<Interval> natural, at_centre;
  std::vector<MatN<Interval>> slopes;
  IntervalVector offsets;
};

template <class Build>
PoseTerms pose_terms(const Hexapod& h, const IntervalVector& pose, Build build, bool slopes) {
  PoseTerms t;
  t.natural = build(h.cast<Interval>(), VecN<Interval>(pose));
  if (!slopes) return t;
  Eigen::VectorXd c(6);
  for (int k = 0; k < 6; ++k) c(k) = value_of(pose(k));
  t.at_centre = build(h.cast<Interval>(), VecN<Interval>(c.cast<Interval>()));
  const auto q = make_independent(pose);
  const auto J = build(h.cast<IntervalAutoDiff>(), VecN<IntervalAutoDiff>(q));
  t.offsets.resize(6);
  for (int k = 0; k < 6; ++k) {
    t.offsets(k) = pose(k) - Interval(c(k));
    MatN<Interval> S(J.rows(), J.cols());
    for (Eigen::Index i = 0; i < J.size(); ++i) {
      const IntervalVector& d = J(i).derivatives();
      S(i) = d.size() == 6 ? d(k) : Interval(0.0);
    }
    t.slopes.push_back(S);
  }
  return t;
}

/// The mean-value entries A(c) + sum_k S_k d_k, intersected with the natural ones when
/// `intersect` (both contain every A(q)).
MatN<Interval> mean_value_entries(const PoseTerms& t, bool intersect) {
  MatN<Interval> out = t.at_centre;
  for (std::size_t k = 0; k < t.slopes.size(); ++k)
    out += t.slopes[k] * t.offsets(static_cast<Eigen::Index>(k));
  if (!intersect) return out;
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    const Interval& a = t.natural(i);
    if (!isfinite(out(i))) {
      out(i) = a;
    } else if (isfinite(a)) {
      const double lo = std::max(a.lower(), out(i).lower()),
                   hi = std::min(a.upper(), out(i).upper());
      if (lo <= hi) out(i) = Interval(lo, hi);
    }
  }
  return out;
}

Interval enclose_terms(const PoseTerms& t, PoseEnclosure form) {
  if (form == PoseEnclosure::Natural) return enclose_smallest_singular_value(t.natural);
  const Interval weyl_bound =
      enclose_smallest_singular_value(mean_value_entries(t, form == PoseEnclosure::Best));
  const double pre = preconditioned_lower(t.at_centre, t.slopes, t.offsets);
  const double lo = std::max(weyl_bound.lower(), pre);
  return Interval(lo, std::max(lo, weyl_bound.upper()));
}

template <class Build>
Interval enclose_over_pose(const Hexapod& h, const IntervalVector& pose, Build build,
                           PoseEnclosure form) {
  if (pose.size() != 6) throw std::invalid_argument("a pose box has 6 intervals");
  try {
    return enclose_terms(pose_terms(h, pose, build, form != PoseEnclosure::Natural), form);
  } catch (const std::runtime_error&) {  // an empty interval (a leg of possibly zero length)
    return Interval(0.0, std::numeric_limits<double>::infinity());
  }
}

/// An upper bound of sigma_max(M) = max(m, ||E^T J E||_2) over the pose box (M of (4.9)),
/// ||.||_2 of the 3x3 block by the spectral_norm_bound of its entrywise magnitudes.
double mass_matrix_norm_upper(const Hexapod& h, const IntervalVector& pose) {
  const MatN<Interval> M = h.cast<Interval>().mass_matrix(VecN<Interval>(pose));
  Eigen::MatrixXd R(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = norm(M(3 + i, 3 + j));
  return std::max(norm(M(0, 0)), spectral_norm_bound(R));
}

}  // namespace

Interval enclose_smallest_singular_value(const MatN<Interval>& A) {
  if (A.rows() != A.cols() || A.rows() == 0)
    throw std::invalid_argument("enclose_smallest_singular_value: a square matrix is needed");
  for (Eigen::Index i = 0; i < A.size(); ++i)
    if (!isfinite(A(i))) return Interval(0.0, std::numeric_limits<double>::infinity());
  Eigen::MatrixXd Ac, R;
  split_mid_rad(A, Ac, R);
  return weyl(Ac, R);
}

Interval enclose_smallest_singular_value(const MatN<Interval>& at_centre,
                                         const std::vector<MatN<Interval>>& slopes,
                                         const IntervalVector& offsets) {
  if (at_centre.rows() != at_centre.cols() || at_centre.rows() == 0 ||
      static_cast<Eigen::Index>(slopes.size()) != offsets.size())
    throw std::invalid_argument(
        "enclose_smallest_singular_value: a square matrix and one slope per offset are needed");
  for (Eigen::Index i = 0; i < at_centre.size(); ++i)
    if (!isfinite(at_centre(i))) return Interval(0.0, std::numeric_limits<double>::infinity());
  PoseTerms t{MatN<Interval>(), at_centre, slopes, offsets};
  MatN<Interval> entries = mean_value_entries(t, false);
  const Interval weyl_bound = enclose_smallest_singular_value(entries);
  const double lo = std::max(weyl_bound.lower(), preconditioned_lower(at_centre, slopes, offsets));
  return Interval(lo, std::max(lo, weyl_bound.upper()));
}

Interval enclose_line_matrix_sigma_min(const Hexapod& h, const IntervalVector& pose, double L,
                                       PoseEnclosure form) {
  return enclose_over_pose(
      h, pose,
      [L](const auto& hi, const auto& q) {
        using S = typename std::decay_t<decltype(q)>::Scalar;
        return MatN<S>(leg_line_matrix<S>(hi, q, LineForm::UnitConsistent, S(L)));
      },
      form);
}

Interval enclose_input_matrix_sigma_min(const Hexapod& h, const IntervalVector& pose,
                                        PoseEnclosure form) {
  const Interval direct = enclose_over_pose(
      h, pose,
      [](const auto& hi, const auto& q) {
        using S = typename std::decay_t<decltype(q)>::Scalar;
        return hi.input_matrix(q, S(0.0));
      },
      form);
  if (form == PoseEnclosure::Natural) return direct;
  // G = M^-1 L^T: sigma_min(G) >= sigma_min(L) / sigma_max(M)
  const Interval leg = enclose_over_pose(
      h, pose,
      [](const auto& hi, const auto& q) {
        using S = typename std::decay_t<decltype(q)>::Scalar;
        return MatN<S>(hi.leg_jacobian(q));
      },
      form);
  double mnorm = 0;
  try {
    mnorm = mass_matrix_norm_upper(h, pose);
  } catch (const std::runtime_error&) {
    return direct;
  }
  if (!(mnorm > 0.0) || !std::isfinite(mnorm)) return direct;
  const double product = (Interval(leg.lower()) / Interval(mnorm)).lower();
  const double lo = std::max(direct.lower(), product);
  return Interval(lo, std::max(lo, direct.upper()));
}

}  // namespace asmc::singularity
