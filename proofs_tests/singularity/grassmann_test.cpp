// SPDX-License-Identifier: GPL-3.0-or-later
// Appendix C from the definitions: Plücker vectors, reciprocal product, constructed line sets
// of each rank classified with the seed's labels, invariance under rigid motions.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "asmc/common/errors.hpp"
#include "asmc/singularity/grassmann.hpp"
#include "asmc/singularity/grassmann_exact.hpp"
#include "asmc/singularity/plucker.hpp"
#include "asmc_test/rc.hpp"

namespace {

using asmc::singularity::classify_lines;
using asmc::singularity::GrassmannOptions;
using asmc::singularity::plucker_through;
using asmc::singularity::reciprocal_product;
using V3 = Eigen::Vector3d;
using L6 = asmc::singularity::Vec6<double>;

/// Random numbers for the constructions, seeded by RapidCheck (RapidCheck's own
/// generators scale with the test size and give degenerate, equal values at small sizes).
struct Rng {
  std::mt19937_64 engine;
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(engine);
  }
  V3 point(double r = 1.0) { return V3(uniform(-r, r), uniform(-r, r), uniform(-r, r)); }
  /// A direction of length >= 0.3.
  V3 direction() {
    V3 d;
    do d = point();
    while (d.norm() < 0.3);
    return d;
  }
};
thread_local Rng rng;
void reseed() {
  rng.engine.seed(*rc::gen::arbitrary<std::uint64_t>());
}
V3 point_gen_value(double r = 1.0) {
  return rng.point(r);
}
V3 direction() {
  return rng.direction();
}
L6 line(const V3& point, const V3& dir) {
  return plucker_through<double>(point, V3(point + dir));
}

std::vector<std::string> labels(const std::vector<L6>& ls, double tol = 1e-7) {
  GrassmannOptions o;
  o.tolerance = tol;
  std::vector<std::string> r;
  for (const auto& c : classify_lines(ls, o).circuits) r.push_back(c.label);
  return r;
}
/// Every `size`-subset of the (direction-normalized) lines has a smallest singular value above
/// `margin` relative to its largest: the construction is a generic member of its variety, not a
/// random near-coincidence that the 1e-6 classification tolerance would see as a smaller circuit.
bool generic_subsets(const std::vector<L6>& ls, int size, double margin = 1e-3) {
  const int n = static_cast<int>(ls.size());
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    if (__builtin_popcount(mask) != size) continue;
    Eigen::MatrixXd A(6, size);
    int c = 0;
    for (int i = 0; i < n; ++i)
      if (mask & (1u << i)) A.col(c++) = ls[i] / ls[i].head<3>().norm();
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues();
    if (sv(size - 1) <= margin * sv(0)) return false;
  }
  return true;
}

int rank_of(const std::vector<L6>& ls) {
  return classify_lines(ls).rank;
}

/// A line with n.a + m.b = 0 for each complex (a, b) in `complexes` (1 or 2 of them),
/// through a random point P: the conditions are linear in the direction n.
L6 line_in_complexes(const std::vector<std::pair<V3, V3>>& complexes) {
  for (;;) {
    const V3 P = point_gen_value();
    // n.a + (P x n).b = n.(a + b x P)
    std::vector<V3> normals;
    for (const auto& [a, b] : complexes) normals.push_back(a + b.cross(P));
    V3 n;
    if (normals.size() == 1) {
      const V3 t = direction();
      n = normals[0].cross(t);
    } else {
      n = normals[0].cross(normals[1]);
    }
    if (n.norm() < 1e-2) continue;
    return line(P, n);
  }
}

}  // namespace

TEST_CASE("(C.1) p.q = 0 for every Plücker vector, normalized or not", "[appC][singularity]") {
  rc::prop("Klein quadric", [] {
    reseed();
    const V3 a = point_gen_value(2), b = point_gen_value(2);
    RC_PRE((a - b).norm() > 1e-3);
    const L6 l = plucker_through<double>(a, b);
    RC_ASSERT(std::abs(asmc::singularity::klein_form<double>(l)) <= 1e-14 * l.squaredNorm());
    const L6 n = asmc::singularity::normalized_plucker_through<double>(a, b);
    RC_ASSERT(std::abs(asmc::singularity::klein_form<double>(n)) <= 1e-13 * n.squaredNorm());
    RC_ASSERT(std::abs(n.head<3>().norm() - 1.0) < 1e-14);
    // a line through O is a real line with q = 0 (errata 1: the condition is p != 0)
    const L6 o = plucker_through<double>(V3(0.5 * (b - a)), V3(-(b - a)));
    RC_ASSERT(o.tail<3>().norm() <= 1e-15 * o.head<3>().squaredNorm());
    RC_ASSERT(o.head<3>().norm() > 0);
    RC_ASSERT(classify_lines({o, l}).rank == 2);
    // the same line from two other points of it gives a multiple
    const L6 l2 = plucker_through<double>(V3(a + 0.5 * (b - a)), V3(a + 2.0 * (b - a)));
    RC_ASSERT((l2 - 1.5 * l).norm() <= 1e-12 * l.norm());
  });
}

TEST_CASE("(C.1) reciprocal product vanishes iff the lines are coplanar", "[appC][singularity]") {
  rc::prop("meeting, parallel, skew", [] {
    reseed();
    const V3 X = point_gen_value(), d1 = direction(), d2 = direction();
    RC_PRE(d1.normalized().cross(d2.normalized()).norm() > 0.1);
    // two lines through X: they meet
    const L6 a = line(V3(X - 0.7 * d1), d1), b = line(V3(X + 0.4 * d2), d2);
    RC_ASSERT(std::abs(reciprocal_product<double>(a, b)) < 1e-13);
    // parallel lines meet at infinity
    const L6 c = line(V3(X + d2), d1);
    RC_ASSERT(std::abs(reciprocal_product<double>(a, c)) < 1e-13);
    // skew: offset along the common normal by h: p1.q2 + q1.p2 = -h |d1 x d2| (unit p)
    const double h = rng.uniform(0.05, 1.0);
    const V3 nrm = d1.cross(d2).normalized();
    const L6 s = asmc::singularity::normalized_plucker_through<double>(V3(X + h * nrm),
                                                                       V3(X + h * nrm + d2));
    const L6 an = asmc::singularity::normalized_plucker_through<double>(X, V3(X + d1));
    const double expect = d1.normalized().cross(d2.normalized()).norm() * h;
    RC_ASSERT(std::abs(std::abs(reciprocal_product<double>(an, s)) - expect) < 1e-12);
  });
}

TEST_CASE("(C.2) constructed line sets get the seed's labels", "[appC][singularity]") {
  rc::prop("1, 2, 3a-3d, 4a-4d, 5a, 5b", [] {
    reseed();
    const V3 O = point_gen_value(0.5);
    // 1: the same line twice
    {
      const V3 d = direction();
      RC_ASSERT(labels({line(O, d), line(V3(O + 0.3 * d), V3(-2.0 * d))}) ==
                std::vector<std::string>{"1"});
    }
    // 2: a planar pencil (three coplanar lines through O)
    // a well-conditioned random frame: e1, e2, e3 independent, not orthogonal
    const Eigen::Matrix3d F =
        Eigen::AngleAxisd(rng.uniform(-3, 3), direction().normalized()).toRotationMatrix();
    const V3 e1 = F * V3(1, 0, 0), e2 = F * V3(0.3, 1, 0), e3 = F * V3(0.2, -0.4, 1);
    {
      const std::vector<L6> pencil{line(O, e1), line(O, e2), line(O, V3(e1 - 0.7 * e2))};
      RC_ASSERT(rank_of(pencil) == 2);
      RC_ASSERT(labels(pencil) == std::vector<std::string>{"2"});
    }
    // 3c: four lines through O, not coplanar (any three independent)
    {
      const std::vector<L6> star{line(O, e1), line(O, e2), line(O, e3), line(O, V3(e1 + e2 + e3))};
      RC_ASSERT(rank_of(star) == 3);
      RC_ASSERT(labels(star) == std::vector<std::string>{"3c"});
      // the parallel case: four parallel lines, not coplanar (common point at infinity)
      const std::vector<L6> par{line(O, e1), line(V3(O + e2), e1), line(V3(O + e3), e1),
                                line(V3(O + 0.3 * e2 - 0.6 * e3), e1)};
      RC_ASSERT(labels(par) == std::vector<std::string>{"3c"});
    }
    // 3d: four coplanar lines in general position in the plane of e1, e2
    {
      const std::vector<L6> plane{line(O, e1), line(V3(O + e2), e1 + 0.5 * e2),
                                  line(V3(O - e2), V3(e2 - 0.3 * e1)),
                                  line(V3(O + 0.2 * e1 + 0.7 * e2), V3(e1 - 2.0 * e2))};
      RC_ASSERT(rank_of(plane) == 3);
      RC_ASSERT(labels(plane) == std::vector<std::string>{"3d"});
    }
    // 3b: two planar pencils in different planes sharing the line through a and p
    {
      const V3 a = O, p = V3(O + e1);  // the common line is a-p, along e1
      const std::vector<L6> two{line(a, e2), line(a, V3(e2 + 0.4 * e1)), line(p, e3),
                                line(p, V3(e3 - 0.6 * e1))};
      RC_ASSERT(rank_of(two) == 3);
      RC_ASSERT(labels(two) == std::vector<std::string>{"3b"});
    }
    // 3a: four lines of one ruling of the hyperboloid x^2 + y^2 - z^2 = r^2, moved rigidly
    {
      const double r = rng.uniform(0.3, 1.0);
      const Eigen::Matrix3d Q =
          Eigen::AngleAxisd(rng.uniform(-3, 3), e1.normalized()).toRotationMatrix();
      std::vector<L6> reg;
      for (double t : {0.0, 1.3, 2.9, 4.4}) {
        const V3 P(r * std::cos(t), r * std::sin(t), 0), d(-r * std::sin(t), r * std::cos(t), r);
        reg.push_back(line(V3(Q * P + O), V3(Q * d)));
      }
      RC_ASSERT(rank_of(reg) == 3);
      RC_ASSERT(labels(reg) == std::vector<std::string>{"3a"});
    }
    // 4b: five lines meeting two skew lines, through jittered, well-separated points of each
    // (fully random points can make four of them nearly a regulus at the 1e-6 tolerance)
    {
      const V3 P1 = O, P2 = V3(O + e3);
      std::vector<L6> hyp;
      for (int k = 0; k < 5; ++k) {
        const double s = -0.9 + 0.45 * k + rng.uniform(-0.05, 0.05),
                     t = 0.9 - 0.45 * ((2 * k) % 5) + rng.uniform(-0.05, 0.05);
        const V3 X1 = P1 + s * e1, X2 = P2 + t * e2;
        RC_PRE((X2 - X1).norm() > 0.2);
        hyp.push_back(plucker_through<double>(X1, X2));
      }
      RC_PRE(generic_subsets(hyp, 4));
      RC_ASSERT(rank_of(hyp) == 4);
      RC_ASSERT(labels(hyp, 1e-6) == std::vector<std::string>{"4b"});
    }
    // 4a, 4b, 4c from the pencil of complexes: Q(s) = a.b has no, two, one double root
    {
      const V3 x = V3::UnitX(), y = V3::UnitY(), z = V3::UnitZ();
      std::vector<L6> ell, hyp, par;
      for (int k = 0; k < 5; ++k) {
        ell.push_back(line_in_complexes({{x, x}, {y, y}}));           // a.b = al^2 + be^2 > 0
        hyp.push_back(line_in_complexes({{x, x}, {y, V3(-y)}}));      // al^2 - be^2
        par.push_back(line_in_complexes({{V3::Zero(), z}, {x, x}}));  // be^2 (meets the z axis)
      }
      RC_PRE(generic_subsets(ell, 4) && generic_subsets(hyp, 4) && generic_subsets(par, 4));
      RC_ASSERT(rank_of(ell) == 4);
      RC_ASSERT(labels(ell, 1e-6) == std::vector<std::string>{"4a"});
      RC_ASSERT(labels(hyp, 1e-6) == std::vector<std::string>{"4b"});
      RC_ASSERT(rank_of(par) == 4);
      RC_ASSERT(labels(par, 1e-6) == std::vector<std::string>{"4c"});
    }
    // 4d: three lines of a plane and two lines through a point of it (not in it)
    {
      const std::vector<L6> deg{line(V3(O + e2), e1), line(V3(O - e2), V3(e1 + e2)),
                                line(V3(O + 0.5 * e1), V3(e2 - 0.4 * e1)), line(O, e3),
                                line(O, V3(e3 + 0.5 * e1 - 0.3 * e2))};
      RC_ASSERT(rank_of(deg) == 4);
      RC_ASSERT(labels(deg, 1e-6) == std::vector<std::string>{"4d"});
    }
    // 5b: six lines meeting one line; 5a: six lines of a general complex
    {
      std::vector<L6> sing, gen;
      for (int k = 0; k < 6; ++k) {
        sing.push_back(line(V3(O + rng.uniform(-1, 1) * e1), direction()));
        gen.push_back(line_in_complexes({{V3(0.3, -0.5, 0.8), V3(0.9, 0.2, 0.4)}}));
      }
      RC_PRE(generic_subsets(sing, 5) && generic_subsets(gen, 5));
      RC_ASSERT(rank_of(sing) == 5);
      const auto ls = labels(sing, 1e-6);
      RC_ASSERT(ls == std::vector<std::string>{"5b"});
      RC_ASSERT(rank_of(gen) == 5);
      RC_ASSERT(labels(gen, 1e-6) == std::vector<std::string>{"5a"});
    }
  });
}

TEST_CASE("(C.2) classification is invariant under a rigid motion", "[appC][singularity]") {
  rc::prop("labels and rank unchanged", [] {
    reseed();
    // six lines meeting one line (5b) plus a perturbed, regular set
    const V3 O = point_gen_value(0.5), e = direction();
    std::vector<std::pair<V3, V3>> segs;
    for (int k = 0; k < 6; ++k) {
      const V3 a(O + rng.uniform(-1, 1) * e);
      segs.push_back({a, V3(a + direction())});
    }
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(rng.uniform(-3, 3), direction().normalized()).toRotationMatrix();
    const V3 t = point_gen_value(2);
    std::vector<L6> before, after;
    for (const auto& [a, b] : segs) {
      before.push_back(plucker_through<double>(a, b));
      after.push_back(plucker_through<double>(V3(R * a + t), V3(R * b + t)));
    }
    const auto c0 = classify_lines(before, {1.0, 1e-6}), c1 = classify_lines(after, {1.0, 1e-6});
    RC_ASSERT(c0.rank == c1.rank);
    RC_ASSERT(c0.circuits.size() == c1.circuits.size());
    for (std::size_t i = 0; i < c0.circuits.size(); ++i) {
      RC_ASSERT(c0.circuits[i].label == c1.circuits[i].label);
      RC_ASSERT(c0.circuits[i].lines == c1.circuits[i].lines);
    }
  });
}

TEST_CASE("(C.2) exact mode (CGAL) agrees with the numeric mode on constructed sets",
          "[appC][singularity]") {
  using asmc::singularity::classify_lines_exact;
  using asmc::singularity::RationalSegment;
  auto exact_labels = [](const std::vector<RationalSegment>& s) {
    std::vector<std::string> r;
    for (const auto& c : classify_lines_exact(s).circuits) r.push_back(c.label);
    return r;
  };
  auto numeric_labels = [](const std::vector<RationalSegment>& s) {
    std::vector<L6> ls;
    for (const auto& g : s) {
      V3 a, b;
      for (int k = 0; k < 3; ++k) {
        a(k) = std::stod(g.a[static_cast<std::size_t>(k)]);
        b(k) = std::stod(g.b[static_cast<std::size_t>(k)]);
      }
      ls.push_back(plucker_through<double>(a, b));
    }
    return labels(ls, 1e-9);
  };
  // 3c: four lines through (1, 2, 3); 3d: four lines of the plane z = 1
  const std::vector<RationalSegment> star{{{"1", "2", "3"}, {"2", "2", "3"}},
                                          {{"1", "2", "3"}, {"1", "5", "3"}},
                                          {{"1", "2", "3"}, {"1", "2", "7"}},
                                          {{"1", "2", "3"}, {"2", "3", "4"}}};
  const std::vector<RationalSegment> plane{{{"0", "0", "1"}, {"1", "0", "1"}},
                                           {{"0", "1", "1"}, {"1", "3", "1"}},
                                           {{"2", "0", "1"}, {"0", "5", "1"}},
                                           {{"0.5", "0.25", "1"}, {"-1", "2", "1"}}};
  // 3a: a regulus of the hyperboloid x^2 + y^2 - z^2 = 25 through rational points:
  // (3, 4, 0) + t (-4, 3, 5), (5, 0, 0) + t (0, 5, 5), (0, -5, 0) + t (5, 0, 5), (-4, 3, 0) + t
  // (-3, -4, 5)
  const std::vector<RationalSegment> reg{{{"3", "4", "0"}, {"-1", "7", "5"}},
                                         {{"5", "0", "0"}, {"5", "5", "5"}},
                                         {{"0", "-5", "0"}, {"5", "-5", "5"}},
                                         {{"-4", "3", "0"}, {"-7", "-1", "5"}}};
  // 4b: five lines meeting the x axis and the line (0, t, 1)
  const std::vector<RationalSegment> hyp{{{"0", "0", "0"}, {"0", "1", "1"}},
                                         {{"1", "0", "0"}, {"0", "-2", "1"}},
                                         {{"-2", "0", "0"}, {"0", "3", "1"}},
                                         {{"3/2", "0", "0"}, {"0", "1/3", "1"}},
                                         {{"5", "0", "0"}, {"0", "-1", "1"}}};
  // 5b: six lines meeting the z axis
  const std::vector<RationalSegment> sing{
      {{"0", "0", "0"}, {"1", "2", "3"}},    {{"0", "0", "1"}, {"-2", "1", "0"}},
      {{"0", "0", "-1"}, {"3", "1", "1"}},   {{"0", "0", "2"}, {"1", "-1", "5"}},
      {{"0", "0", "1/2"}, {"4", "3", "-2"}}, {{"0", "0", "-3"}, {"-1", "-5", "2"}}};
  for (const auto& set : {star, plane, reg, hyp, sing}) {
    const auto e = exact_labels(set);
    CHECK(e.size() == 1);
    CHECK(e == numeric_labels(set));
  }
  CHECK(exact_labels(star) == std::vector<std::string>{"3c"});
  CHECK(exact_labels(plane) == std::vector<std::string>{"3d"});
  CHECK(exact_labels(reg) == std::vector<std::string>{"3a"});
  CHECK(exact_labels(hyp) == std::vector<std::string>{"4b"});
  CHECK(exact_labels(sing) == std::vector<std::string>{"5b"});
  CHECK_THROWS_AS(classify_lines_exact({{{"1/0", "0", "0"}, {"1", "1", "1"}}}), asmc::InputError);
}
