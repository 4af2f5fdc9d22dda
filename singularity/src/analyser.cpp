// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/singularity/analyser.hpp"

#include <Eigen/SVD>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <limits>

namespace asmc::singularity {

Twist make_twist(const Eigen::Vector3d& w, const Eigen::Vector3d& v) {
  Twist t;
  t.w = w;
  t.v = v;
  const double scale = std::sqrt(w.squaredNorm() + v.squaredNorm());
  // a rotation part below 1e-12 of the twist's size: a pure translation
  if (!(w.norm() > 1e-12 * scale)) {
    t.translation = true;
    t.direction = v.norm() > 0 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::Zero();
    t.pitch = std::numeric_limits<double>::infinity();
    return t;
  }
  const double w2 = w.squaredNorm();
  t.direction = w / std::sqrt(w2);
  t.pitch = w.dot(v) / w2;
  // v_O = v_axis + w x (O - r): the axis point r closest to O is w x v_O / |w|^2
  t.point = w.cross(v) / w2;
  return t;
}

PoseAnalysis analyse_lines(const Mat6<double>& W, double length, const AnalyserOptions& o) {
  PoseAnalysis a;
  a.length = length;
  a.lines = W;
  a.det = a.lines.determinant();
  // (dynamic size: GCC 12 warns falsely on the fixed-size 6x6 JacobiSVD)
  const Eigen::MatrixXd lines = a.lines;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(lines, Eigen::ComputeFullV);
  a.singular_values = svd.singularValues();
  a.sigma_min = a.singular_values(5);
  a.condition = a.sigma_min > 0 ? a.singular_values(0) / a.sigma_min
                                : std::numeric_limits<double>::infinity();
  a.rank = 0;
  for (int k = 0; k < 6; ++k)
    if (a.singular_values(k) > o.rank_tolerance * a.singular_values(0)) ++a.rank;
  // W s = 0 with s = (v_O, L w)
  const Vec6<double> s = svd.matrixV().col(5);
  a.null_twist = make_twist(s.tail<3>() / a.length, s.head<3>());
  a.mechanism_singular = a.rank < 6;
  return a;
}

PoseAnalysis analyse_pose(const Hexapod& h, const VecN<double>& q, double geometry_length,
                          const AnalyserOptions& o) {
  const double length = o.length > 0 ? o.length : geometry_length;
  PoseAnalysis a =
      analyse_lines(leg_line_matrix<double>(h, q, LineForm::UnitConsistent, length), length, o);
  a.det_raw = leg_line_matrix<double>(h, q, LineForm::Raw, 1.0).determinant();
  a.rate_map_det = hexapod_rate_map_determinant<double>(h.orientation(), q.tail<3>());
  a.coordinates_singular = std::abs(a.rate_map_det) <= o.rate_map_tolerance;
  return a;
}

std::string singularity_kind(const PoseAnalysis& a) {
  if (a.mechanism_singular && a.coordinates_singular) return "both";
  if (a.mechanism_singular) return "mechanism";
  if (a.coordinates_singular) return "orientation coordinates";
  return "regular";
}

double distance_to_singularity(const Hexapod& h, const VecN<double>& q, const VecN<double>& d,
                               double length, double t_max, int steps) {
  auto det_at = [&](double t) {
    const VecN<double> qt = q + t * d;
    return leg_line_matrix<double>(h, qt, LineForm::UnitConsistent, length).determinant();
  };
  double t0 = 0, f0 = det_at(0);
  if (f0 == 0) return 0;
  for (int k = 1; k <= steps; ++k) {
    const double t1 = t_max * k / steps, f1 = det_at(t1);
    if (f1 == 0) return t1;
    if ((f0 < 0) != (f1 < 0)) {
      boost::uintmax_t iters = 100;
      const auto r = boost::math::tools::toms748_solve(
          det_at, t0, t1, f0, f1, boost::math::tools::eps_tolerance<double>(50), iters);
      return 0.5 * (r.first + r.second);
    }
    t0 = t1;
    f0 = f1;
  }
  return -1;
}

Mat6<double> unit_consistent_lines(const std::vector<Vec6<double>>& plucker, double length) {
  Mat6<double> W;
  for (int i = 0; i < 6; ++i) {
    const Vec6<double>& l = plucker[static_cast<std::size_t>(i)];
    const double n = l.head<3>().norm();
    W.row(i) << (l.head<3>() / n).transpose(), (l.tail<3>() / (n * length)).transpose();
  }
  return W;
}

}  // namespace asmc::singularity
