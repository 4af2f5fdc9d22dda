// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/singularity/grassmann.hpp"

#include <Eigen/SVD>
#include <cmath>

#include "asmc/common/errors.hpp"
#include "circuits.hpp"

namespace asmc::singularity {
namespace {

using Rows = Eigen::Matrix<double, Eigen::Dynamic, 6>;

Vec6<double> unit_consistent(const Vec6<double>& l, double L) {
  const double n = l.head<3>().norm();
  Vec6<double> r = l / n;
  r.tail<3>() /= L;
  return r;
}

Rows stack(const std::vector<Vec6<double>>& ls) {
  Rows m(static_cast<Eigen::Index>(ls.size()), 6);
  for (std::size_t i = 0; i < ls.size(); ++i)
    m.row(static_cast<Eigen::Index>(i)) = ls[i].transpose();
  return m;
}

int numeric_rank(const Rows& m, double tol) {
  if (m.rows() == 0) return 0;
  Eigen::JacobiSVD<Rows> svd(m);
  const auto s = svd.singularValues();
  int r = 0;
  for (Eigen::Index k = 0; k < s.size(); ++k)
    if (s(k) > tol * s(0)) ++r;
  return r;
}

bool meet(const Vec6<double>& a, const Vec6<double>& b, double tol) {
  return std::abs(reciprocal_product<double>(a, b)) <= tol;
}

bool parallel(const Vec6<double>& a, const Vec6<double>& b, double tol) {
  return a.head<3>().cross(b.head<3>()).norm() <= tol;
}

/// Null space (right) of the stacked unit-consistent rows, columns orthonormal.
Eigen::Matrix<double, 6, Eigen::Dynamic> null_space(const Rows& m, int dim) {
  Eigen::JacobiSVD<Rows> svd(m, Eigen::ComputeFullV);
  return svd.matrixV().rightCols(dim);
}

}  // namespace

std::string describe_label(const std::string& l) {
  if (l == "1") return "two coincident lines";
  if (l == "2") return "planar pencil: coplanar lines through one point";
  if (l == "3d") return "coplanar lines, not a pencil";
  if (l == "3c") return "lines through one point (possibly at infinity), not coplanar";
  if (l == "3b") return "union of two planar pencils in different planes with a common line";
  if (l == "3a") return "regulus: pairwise skew lines of a hyperboloid";
  if (l == "4d") return "degenerate congruence: lines in a plane or through a point of it";
  if (l == "4c") return "parabolic congruence";
  if (l == "4b") return "hyperbolic congruence: lines meeting two skew lines";
  if (l == "4a") return "elliptic congruence";
  if (l == "5b") return "singular linear complex: lines meeting one line";
  if (l == "5a") return "general linear complex";
  return "unknown";
}

std::string label_circuit(const std::vector<Vec6<double>>& raw, const GrassmannOptions& o) {
  std::vector<Vec6<double>> c;
  for (const auto& l : raw) c.push_back(unit_consistent(l, o.length));
  const double tol = o.tolerance;
  switch (c.size()) {
    case 2:
      return "1";
    case 3:
      return "2";
    case 4: {
      int meeting = 0, pairs = 0;
      for (std::size_t i = 0; i < 4; ++i)
        for (std::size_t j = i + 1; j < 4; ++j, ++pairs) meeting += meet(c[i], c[j], tol);
      if (meeting == 0) return "3a";
      if (meeting < pairs) return "3b";
      // pairwise meeting, no three in a pencil: one common point, or one common plane
      Eigen::Matrix3d d;
      d << c[0].head<3>(), c[1].head<3>(), c[2].head<3>();
      const bool all_parallel = parallel(c[0], c[1], tol) && parallel(c[0], c[2], tol);
      if (std::abs(d.determinant()) <= tol && !all_parallel) return "3d";
      return "3c";
    }
    case 5: {
      const Rows m = stack(c);
      const auto N = null_space(m, 2);
      auto Q = [&](int i, int j) {
        return 0.5 * (N.col(i).head<3>().dot(N.col(j).tail<3>()) +
                      N.col(j).head<3>().dot(N.col(i).tail<3>()));
      };
      const double q11 = Q(0, 0), q12 = Q(0, 1), q22 = Q(1, 1);
      if (std::max({std::abs(q11), std::abs(q12), std::abs(q22)}) <= tol) return "4d";
      const double disc = q12 * q12 - q11 * q22;
      if (disc > tol) return "4b";
      if (disc < -tol) return "4a";
      return "4c";
    }
    case 6: {
      const auto N = null_space(stack(c), 1);
      return std::abs(N.col(0).head<3>().dot(N.col(0).tail<3>())) <= tol ? "5b" : "5a";
    }
    default:
      throw InputError("grassmann", "a circuit has 2 to 6 lines");
  }
}

GrassmannResult classify_lines(const std::vector<Vec6<double>>& lines, const GrassmannOptions& o) {
  if (lines.empty() || lines.size() > 6) throw InputError("grassmann", "1 to 6 lines expected");
  if (!(o.length > 0)) throw InputError("grassmann.length", "must be positive");
  std::vector<Vec6<double>> u;
  for (const auto& l : lines) {
    if (!l.allFinite() || !(l.head<3>().norm() > 0))
      throw InputError("grassmann", "a line needs a finite, non-zero direction");
    u.push_back(unit_consistent(l, o.length));
  }
  GrassmannResult r;
  r.rank = numeric_rank(stack(u), o.tolerance);
  detail::append_circuits(
      u, [&](const std::vector<Vec6<double>>& s) { return numeric_rank(stack(s), o.tolerance); },
      [&](int mask) { return label_circuit(detail::subset_of(lines, mask), o); }, r);
  return r;
}

}  // namespace asmc::singularity
