// SPDX-License-Identifier: GPL-3.0-or-later
// Exact Grassmann classification with CGAL (kept inside this file, STYLE A.11).
#include <CGAL/Exact_rational.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <boost/variant/get.hpp>

#include "asmc/common/errors.hpp"
#include "asmc/singularity/grassmann_exact.hpp"
#include "circuits.hpp"

namespace asmc::singularity {
namespace {

using Q = CGAL::Exact_rational;
using K = CGAL::Simple_cartesian<Q>;
using Point = K::Point_3;
using Vector = K::Vector_3;
using Line = K::Line_3;
using Row = std::array<Q, 6>;

Q parse(const RationalText& text) {
  const std::string where = "rational '" + text + "'";
  std::string s = text;
  bool negative = false;
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) {
    negative = s[0] == '-';
    s = s.substr(1);
  }
  auto digits = [&](const std::string& d) {
    if (d.empty() || d.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(where, "expected an integer, p/q or a decimal fraction");
    return d;
  };
  Q r;
  if (auto slash = s.find('/'); slash != std::string::npos) {
    const std::string den = digits(s.substr(slash + 1));
    if (den.find_first_not_of('0') == std::string::npos)
      throw InputError(where, "zero denominator");
    r = Q(digits(s.substr(0, slash)) + "/" + den);
  } else if (auto dot = s.find('.'); dot != std::string::npos) {
    const std::string whole = s.substr(0, dot).empty() ? "0" : digits(s.substr(0, dot));
    const std::string frac = digits(s.substr(dot + 1));
    r = Q(digits(whole + frac) + "/1" + std::string(frac.size(), '0'));
  } else {
    r = Q(digits(s));
  }
  return negative ? Q(-r) : r;
}

Point point_of(const RationalPoint& p) {
  return Point(parse(p[0]), parse(p[1]), parse(p[2]));
}

Row plucker(const Point& a, const Point& b) {
  const Vector p = b - a, va = a - CGAL::ORIGIN, vb = b - CGAL::ORIGIN;
  const Vector q = CGAL::cross_product(va, vb);
  return {p.x(), p.y(), p.z(), q.x(), q.y(), q.z()};
}

/// Reduced row echelon form in place; returns the pivot columns.
std::vector<int> rref(std::vector<Row>& m) {
  std::vector<int> pivots;
  std::size_t r = 0;
  for (int c = 0; c < 6 && r < m.size(); ++c) {
    std::size_t p = r;
    while (p < m.size() && CGAL::is_zero(m[p][static_cast<std::size_t>(c)])) ++p;
    if (p == m.size()) continue;
    std::swap(m[p], m[r]);
    const Q piv = m[r][static_cast<std::size_t>(c)];
    for (auto& x : m[r]) x /= piv;
    for (std::size_t i = 0; i < m.size(); ++i)
      if (i != r && !CGAL::is_zero(m[i][static_cast<std::size_t>(c)])) {
        const Q f = m[i][static_cast<std::size_t>(c)];
        for (std::size_t k = 0; k < 6; ++k) m[i][k] -= f * m[r][k];
      }
    pivots.push_back(c);
    ++r;
  }
  return pivots;
}

int rank_of(std::vector<Row> m) {
  return static_cast<int>(rref(m).size());
}

/// Basis of {s : row . s = 0 for every row}.
std::vector<Row> null_space(std::vector<Row> m) {
  const auto piv = rref(m);
  std::vector<Row> basis;
  for (int f = 0; f < 6; ++f) {
    if (std::find(piv.begin(), piv.end(), f) != piv.end()) continue;
    Row s{};
    for (auto& x : s) x = Q(0);
    s[static_cast<std::size_t>(f)] = Q(1);
    for (std::size_t i = 0; i < piv.size(); ++i)
      s[static_cast<std::size_t>(piv[i])] = -m[i][static_cast<std::size_t>(f)];
    basis.push_back(s);
  }
  return basis;
}

/// The complex quadratic form a.b of s = (a, b), polarized.
Q form(const Row& s, const Row& t) {
  Q r(0);
  for (std::size_t k = 0; k < 3; ++k) r += s[k] * t[k + 3] + t[k] * s[k + 3];
  return r / Q(2);
}

bool lines_meet(const Line& a, const Line& b) {
  return CGAL::parallel(a, b) || CGAL::do_intersect(a, b);
}

std::string label_exact(const std::vector<std::pair<Point, Point>>& seg) {
  std::vector<Line> L;
  std::vector<Row> rows;
  for (const auto& [a, b] : seg) {
    L.emplace_back(a, b);
    rows.push_back(plucker(a, b));
  }
  switch (seg.size()) {
    case 2:
      return "1";
    case 3:
      return "2";
    case 4: {
      int meeting = 0, pairs = 0;
      for (std::size_t i = 0; i < 4; ++i)
        for (std::size_t j = i + 1; j < 4; ++j, ++pairs) meeting += lines_meet(L[i], L[j]);
      if (meeting == 0) return "3a";
      if (meeting < pairs) return "3b";
      bool all_parallel = true;
      for (std::size_t i = 1; i < 4; ++i) all_parallel = all_parallel && CGAL::parallel(L[0], L[i]);
      if (all_parallel) return "3c";  // common point at infinity, not coplanar (rank 3)
      // concurrent (common finite point) or coplanar: find a finite meeting point of a pair
      for (std::size_t i = 0; i < 4; ++i)
        for (std::size_t j = i + 1; j < 4; ++j) {
          if (CGAL::parallel(L[i], L[j])) continue;
          const auto x = CGAL::intersection(L[i], L[j]);
          const Point* p = x ? boost::get<Point>(&*x) : nullptr;  // CGAL 5: boost::variant
          if (!p) continue;
          bool through = true;
          for (const auto& l : L) through = through && l.has_on(*p);
          return through ? "3c" : "3d";
        }
      return "3d";
    }
    case 5: {
      const auto N = null_space(rows);
      const Q q11 = form(N[0], N[0]), q12 = form(N[0], N[1]), q22 = form(N[1], N[1]);
      if (CGAL::is_zero(q11) && CGAL::is_zero(q12) && CGAL::is_zero(q22)) return "4d";
      const Q disc = q12 * q12 - q11 * q22;
      return CGAL::is_positive(disc) ? "4b" : (CGAL::is_negative(disc) ? "4a" : "4c");
    }
    case 6: {
      const auto N = null_space(rows);
      return CGAL::is_zero(form(N[0], N[0])) ? "5b" : "5a";
    }
    default:
      throw InputError("grassmann", "a circuit has 2 to 6 lines");
  }
}

GrassmannResult classify_points(const std::vector<std::pair<Point, Point>>& seg) {
  if (seg.empty() || seg.size() > 6) throw InputError("grassmann", "1 to 6 lines expected");
  std::vector<Row> rows;
  for (const auto& [a, b] : seg) {
    if (a == b) throw InputError("grassmann", "a line needs two different points");
    rows.push_back(plucker(a, b));
  }
  GrassmannResult r;
  r.rank = rank_of(rows);
  detail::append_circuits(
      rows, [](const std::vector<Row>& s) { return rank_of(s); },
      [&](int mask) { return label_exact(detail::subset_of(seg, mask)); }, r);
  return r;
}

}  // namespace

GrassmannResult classify_lines_exact(const std::vector<RationalSegment>& lines) {
  std::vector<std::pair<Point, Point>> seg;
  for (const auto& l : lines) seg.emplace_back(point_of(l.a), point_of(l.b));
  return classify_points(seg);
}

ExactPoseResult classify_pose_exact(const HexapodGeometry& g, const RationalPose& pose) {
  const Q w = parse(pose.quaternion[0]), x = parse(pose.quaternion[1]),
          y = parse(pose.quaternion[2]), z = parse(pose.quaternion[3]);
  const Q n = w * w + x * x + y * y + z * z;
  if (CGAL::is_zero(n)) throw InputError("pose.quaternion", "must not be zero");
  // R = rotation of the quaternion divided by its squared norm: rational
  const Q R[3][3] = {
      {(w * w + x * x - y * y - z * z) / n, Q(2) * (x * y - w * z) / n, Q(2) * (x * z + w * y) / n},
      {Q(2) * (x * y + w * z) / n, (w * w - x * x + y * y - z * z) / n, Q(2) * (y * z - w * x) / n},
      {Q(2) * (x * z - w * y) / n, Q(2) * (y * z + w * x) / n,
       (w * w - x * x - y * y + z * z) / n}};
  const Point p = point_of(pose.position);
  std::vector<std::pair<Point, Point>> seg;
  for (int i = 0; i < 6; ++i) {
    const Q b[3] = {Q(g.platform(0, i)), Q(g.platform(1, i)), Q(g.platform(2, i))};
    Q B[3];
    for (int r = 0; r < 3; ++r) B[r] = R[r][0] * b[0] + R[r][1] * b[1] + R[r][2] * b[2];
    seg.emplace_back(Point(Q(g.base(0, i)), Q(g.base(1, i)), Q(g.base(2, i))),
                     Point(p.x() + B[0], p.y() + B[1], p.z() + B[2]));
  }
  ExactPoseResult r;
  r.grassmann = classify_points(seg);
  // exact determinant sign via elimination of the raw line matrix
  std::vector<Row> m;
  for (const auto& [a, b] : seg) m.push_back(plucker(a, b));
  int sign = 1;
  for (std::size_t c = 0; c < 6; ++c) {
    std::size_t piv = c;
    while (piv < 6 && CGAL::is_zero(m[piv][c])) ++piv;
    if (piv == 6) {
      sign = 0;
      break;
    }
    if (piv != c) {
      std::swap(m[piv], m[c]);
      sign = -sign;
    }
    if (CGAL::is_negative(m[c][c])) sign = -sign;
    for (std::size_t i = c + 1; i < 6; ++i) {
      const Q f = m[i][c] / m[c][c];
      for (std::size_t k = c; k < 6; ++k) m[i][k] -= f * m[c][k];
    }
  }
  r.det_sign = sign;
  return r;
}

}  // namespace asmc::singularity
