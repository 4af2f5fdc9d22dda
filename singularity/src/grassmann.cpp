// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/singularity/grassmann.hpp"

#include <Eigen/SVD>
#include <array>
#include <cmath>

#include "asmc/common/errors.hpp"
#include "circuit_label.hpp"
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

/// Null space (right) of the stacked unit-consistent rows, columns orthonormal.
Eigen::Matrix<double, 6, Eigen::Dynamic> null_space(const Rows& m, int dim) {
  Eigen::JacobiSVD<Rows> svd(m, Eigen::ComputeFullV);
  return svd.matrixV().rightCols(dim);
}

/// The polarized complex form (a.b' + a'.b) / 2 of two complexes s = (a, b), t = (a', b').
double complex_product(const Vec6<double>& s, const Vec6<double>& t) {
  return 0.5 * (s.head<3>().dot(t.tail<3>()) + t.head<3>().dot(s.tail<3>()));
}

/// Numeric predicates on unit-consistent lines, with the relative tolerance of the options.
struct NumericPredicates {
  using Number = double;
  std::vector<Vec6<double>> c;
  double tol;

  std::size_t size() const { return c.size(); }
  bool meet(std::size_t i, std::size_t j) const {
    return std::abs(reciprocal_product<double>(c[i], c[j])) <= tol;
  }
  bool parallel(std::size_t i, std::size_t j) const {
    return c[i].head<3>().cross(c[j].head<3>()).norm() <= tol;
  }
  bool directions_coplanar(std::size_t i, std::size_t j, std::size_t k) const {
    Eigen::Matrix3d d;
    d << c[i].head<3>(), c[j].head<3>(), c[k].head<3>();
    return std::abs(d.determinant()) <= tol;
  }
  std::array<double, 3> pencil_form() const {
    const auto N = null_space(stack(c), 2);
    return {complex_product(N.col(0), N.col(0)), complex_product(N.col(0), N.col(1)),
            complex_product(N.col(1), N.col(1))};
  }
  double complex_form() const {
    const auto N = null_space(stack(c), 1);
    return complex_product(N.col(0), N.col(0));
  }
  int sign(double x) const { return x > tol ? 1 : (x < -tol ? -1 : 0); }
};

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
  NumericPredicates p{{}, o.tolerance};
  for (const auto& l : raw) p.c.push_back(unit_consistent(l, o.length));
  return detail::label_with(p);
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
