// SPDX-License-Identifier: GPL-3.0-or-later
// Exact Grassmann classification with CGAL (kept inside this file, STYLE A.11). The
// geometry is not written again here: the rotation, the joint positions and the Plücker rows
// are the model's and plucker.hpp's templates instantiated with CGAL::Exact_rational (whose
// Eigen::NumTraits CGAL provides next to the type).
#include <CGAL/Exact_rational.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <sstream>

#include "asmc/common/errors.hpp"
#include "asmc/model/hexapod.hpp"
#include "asmc/singularity/grassmann_exact.hpp"
#include "asmc/singularity/plucker.hpp"
#include "circuit_label.hpp"
#include "circuits.hpp"

namespace asmc::singularity {
namespace {

using Q = CGAL::Exact_rational;
using K = CGAL::Simple_cartesian<Q>;
using Point = K::Point_3;
using Vector = K::Vector_3;
using Line = K::Line_3;
using Row = std::array<Q, 6>;
using Vec3Q = Eigen::Matrix<Q, 3, 1>;
using Mat36Q = Eigen::Matrix<Q, 3, 6>;

/// Largest |exponent| of scientific text ("1e-400" is refused: its digits would be huge).
constexpr long kMaxExponent = 400;

/// Decimal digits with leading zeros dropped ("0" when all are zeros): GMP reads a leading
/// 0 as octal, so "031" must reach it as "31".
std::string decimal(const std::string& d) {
  const auto k = d.find_first_not_of('0');
  return k == std::string::npos ? "0" : d.substr(k);
}

Q power_of_ten(long e) {
  return Q(decimal("1" + std::string(static_cast<std::size_t>(e), '0')));
}

/// Text -> exact rational: "3", "-7/4", "0.125", ".5", "2.", "31e-2", "-1.5E+3".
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
      throw InputError(where, "expected an integer, p/q, a decimal fraction or 1.5e-3");
    return d;
  };
  Q r;
  if (auto slash = s.find('/'); slash != std::string::npos) {
    const std::string num = digits(s.substr(0, slash)), den = digits(s.substr(slash + 1));
    if (decimal(den) == "0") throw InputError(where, "zero denominator");
    r = Q(decimal(num)) / Q(decimal(den));
  } else {
    long exponent = 0;
    if (auto e = s.find_first_of("eE"); e != std::string::npos) {
      std::string ex = s.substr(e + 1);
      const bool minus = !ex.empty() && ex[0] == '-';
      if (!ex.empty() && (ex[0] == '-' || ex[0] == '+')) ex = ex.substr(1);
      const std::string mag = decimal(digits(ex));
      if (mag.size() > 3 || std::stol(mag) > kMaxExponent)
        throw InputError(where, "exponent beyond +-" + std::to_string(kMaxExponent));
      exponent = minus ? -std::stol(mag) : std::stol(mag);
      s = s.substr(0, e);
    }
    const auto dot = s.find('.');
    const std::string whole = dot == std::string::npos ? s : s.substr(0, dot);
    const std::string frac = dot == std::string::npos ? "" : s.substr(dot + 1);
    if (whole.empty() && frac.empty()) digits("");  // refuses "", ".", "e5"
    const std::string mantissa = digits(whole + frac);
    const long scale = exponent - static_cast<long>(frac.size());
    r = Q(decimal(mantissa));
    r = scale >= 0 ? Q(r * power_of_ten(scale)) : Q(r / power_of_ten(-scale));
  }
  return negative ? Q(-r) : r;
}

Point point_of(const RationalPoint& p) {
  return Point(parse(p[0]), parse(p[1]), parse(p[2]));
}

Vec3Q vec_of(const Point& a) {
  return Vec3Q(a.x(), a.y(), a.z());
}

Point point_at(const Vec3Q& v) {
  return Point(v(0), v(1), v(2));
}

Row row_of(const Vec6<Q>& l) {
  return {l(0), l(1), l(2), l(3), l(4), l(5)};
}

/// The Plücker row [b - a, a x b]: plucker_through<Exact_rational>.
Row plucker(const Point& a, const Point& b) {
  return row_of(plucker_through<Q>(vec_of(a), vec_of(b)));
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

/// Exact predicates on lines through rational points: CGAL's parallel / do_intersect /
/// orientation over Exact_rational, exact null spaces for the complex forms.
struct ExactPredicates {
  using Number = Q;
  std::vector<Line> lines;
  std::vector<Row> rows;

  std::size_t size() const { return lines.size(); }
  bool meet(std::size_t i, std::size_t j) const {
    return CGAL::parallel(lines[i], lines[j]) || CGAL::do_intersect(lines[i], lines[j]);
  }
  bool parallel(std::size_t i, std::size_t j) const { return CGAL::parallel(lines[i], lines[j]); }
  bool directions_coplanar(std::size_t i, std::size_t j, std::size_t k) const {
    return CGAL::orientation(lines[i].to_vector(), lines[j].to_vector(), lines[k].to_vector()) ==
           CGAL::COPLANAR;
  }
  std::array<Q, 3> pencil_form() const {
    const auto N = null_space(rows);
    return {form(N[0], N[0]), form(N[0], N[1]), form(N[1], N[1])};
  }
  Q complex_form() const {
    const auto N = null_space(rows);
    return form(N[0], N[0]);
  }
  int sign(const Q& x) const { return CGAL::sign(x); }
};

std::string label_exact(const std::vector<std::pair<Point, Point>>& seg) {
  ExactPredicates p;
  for (const auto& [a, b] : seg) {
    p.lines.emplace_back(a, b);
    p.rows.push_back(plucker(a, b));
  }
  return detail::label_with(p);
}

/// Canonical text of a rational: "n" or "n/d" (d > 0, reduced), as parse() reads it.
std::string text(const Q& q) {
  using FT = CGAL::Fraction_traits<Q>;
  FT::Numerator_type n;
  FT::Denominator_type d;
  FT::Decompose()(q, n, d);
  std::ostringstream s;
  s << n;
  if (d != FT::Denominator_type(1)) s << "/" << d;
  return s.str();
}

std::array<RationalText, 3> texts(const Q& x, const Q& y, const Q& z) {
  return {text(x), text(y), text(z)};
}

/// s = (v_O, w) as an ExactTwist: scaled, axis point and pitch in exact arithmetic.
ExactTwist exact_twist(Row s) {
  const std::size_t offset =
      std::any_of(s.begin() + 3, s.end(), [](const Q& x) { return !CGAL::is_zero(x); }) ? 3 : 0;
  std::size_t k = offset;
  while (CGAL::is_zero(s[k])) ++k;  // s != 0: a null-space basis vector
  const Q f = s[k];
  for (auto& x : s) x /= f;
  const Vector v(s[0], s[1], s[2]), w(s[3], s[4], s[5]);
  ExactTwist t;
  t.v = texts(v.x(), v.y(), v.z());
  t.w = texts(w.x(), w.y(), w.z());
  t.translation = offset == 0;
  if (!t.translation) {
    const Q w2 = w.squared_length();
    const Vector p = CGAL::cross_product(w, v) / w2;
    t.point = texts(p.x(), p.y(), p.z());
    t.pitch = text(w * v / w2);
  }
  auto dbl = [](const Vector& u) {
    return Eigen::Vector3d(CGAL::to_double(u.x()), CGAL::to_double(u.y()), CGAL::to_double(u.z()));
  };
  t.numeric = make_twist(dbl(w), dbl(v));
  return t;
}

std::vector<ExactTwist> twists_of(const std::vector<Row>& rows) {
  std::vector<ExactTwist> r;
  for (const Row& s : null_space(rows)) r.push_back(exact_twist(s));
  return r;
}

std::vector<Row> rows_of(const std::vector<std::pair<Point, Point>>& seg) {
  std::vector<Row> rows;
  for (const auto& [a, b] : seg) {
    if (a == b) throw InputError("grassmann", "a line needs two different points");
    rows.push_back(plucker(a, b));
  }
  return rows;
}

std::vector<std::pair<Point, Point>> points_of(const std::vector<RationalSegment>& lines) {
  std::vector<std::pair<Point, Point>> seg;
  for (const auto& l : lines) seg.emplace_back(point_of(l.a), point_of(l.b));
  return seg;
}

GrassmannResult classify_points(const std::vector<std::pair<Point, Point>>& seg) {
  if (seg.empty() || seg.size() > 6) throw InputError("grassmann", "1 to 6 lines expected");
  const std::vector<Row> rows = rows_of(seg);
  GrassmannResult r;
  r.rank = rank_of(rows);
  detail::append_circuits(
      rows, [](const std::vector<Row>& s) { return rank_of(s); },
      [&](int mask) { return label_exact(detail::subset_of(seg, mask)); }, r);
  return r;
}

/// Exact sign of det of six rows, by Gaussian elimination.
int determinant_sign(std::vector<Row> m) {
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
  return sign;
}

/// The legs at the pose, exactly: R of the quaternion (quaternion_rotation), B_i = p + R b_i
/// (hexapod_joint_positions), both the model's templates.
std::pair<Mat36Q, Mat36Q> exact_joints(const HexapodGeometry& g, const RationalPose& pose) {
  Eigen::Matrix<Q, 4, 1> quaternion;
  for (int k = 0; k < 4; ++k) quaternion(k) = parse(pose.quaternion[static_cast<std::size_t>(k)]);
  if (CGAL::is_zero(quaternion.squaredNorm()))
    throw InputError("pose.quaternion", "must not be zero");
  const Mat36Q A = g.base.cast<Q>();
  const Mat36Q B = hexapod_joint_positions<Q>(
      quaternion_rotation<Q>(quaternion), vec_of(point_of(pose.position)), g.platform.cast<Q>());
  return {A, B};
}

}  // namespace

GrassmannResult classify_lines_exact(const std::vector<RationalSegment>& lines) {
  return classify_points(points_of(lines));
}

std::vector<ExactTwist> null_twists_exact(const std::vector<RationalSegment>& lines) {
  if (lines.empty() || lines.size() > 6) throw InputError("grassmann", "1 to 6 lines expected");
  return twists_of(rows_of(points_of(lines)));
}

ExactPoseResult classify_pose_exact(const HexapodGeometry& g, const RationalPose& pose) {
  const auto [A, B] = exact_joints(g, pose);
  const Mat6<Q> W = raw_line_matrix_of_joints<Q>(A, B);
  std::vector<std::pair<Point, Point>> seg;
  for (int i = 0; i < 6; ++i)
    seg.emplace_back(point_at(Vec3Q(A.col(i))), point_at(Vec3Q(B.col(i))));
  ExactPoseResult r;
  r.grassmann = classify_points(seg);
  r.raw_lines = W.unaryExpr([](const Q& x) { return CGAL::to_double(x); });
  std::vector<Row> rows;
  for (int i = 0; i < 6; ++i) rows.push_back(row_of(W.row(i).transpose()));
  r.det_sign = determinant_sign(rows);
  if (r.det_sign == 0) r.null_twists = twists_of(rows);
  return r;
}

}  // namespace asmc::singularity
