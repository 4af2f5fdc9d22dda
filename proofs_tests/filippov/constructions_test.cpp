// SPDX-License-Identifier: GPL-3.0-or-later
// Predicates (2.29) and constructions (2.31), (2.36), codimension 1 and 2.
#include <array>
#include <cmath>

#include "asmc/common/errors.hpp"
#include "asmc/filippov/constructions.hpp"
#include "asmc/filippov/predicates.hpp"
#include "asmc_test/rc.hpp"
#include "systems.hpp"

using namespace asmc::filippov;
using asmc_test::input_system;
using asmc_test::piecewise_system;

TEST_CASE("(2.29) classification of a surface point", "[eq2.29][filippov]") {
  CHECK(classify_surface_point(1.0, -2.0) == SurfaceRegion::AttractingSliding);
  CHECK(classify_surface_point(-1.0, 2.0) == SurfaceRegion::RepellingSliding);
  CHECK(classify_surface_point(1.0, 3.0) == SurfaceRegion::CrossingToPlus);
  CHECK(classify_surface_point(-1.0, -3.0) == SurfaceRegion::CrossingToMinus);
  CHECK(classify_surface_point(0.0, -3.0) == SurfaceRegion::Tangent);
  CHECK(classify_surface_point(1e-12, -3.0, 1e-9) == SurfaceRegion::Tangent);
  CHECK(is_attracting_sliding(0.5, -0.5));
  CHECK_FALSE(is_attracting_sliding(0.5, 0.5));
}

TEST_CASE("touch rule: a minimum within the threshold is a touch only after a start above it",
          "[eq2.29][filippov][touch]") {
  CHECK(classify_witness_minimum(1.0, 2.0, 1e-9) == WitnessMinimum::Clear);
  CHECK(classify_witness_minimum(1.0, 5e-10, 1e-9) == WitnessMinimum::Touch);
  CHECK(classify_witness_minimum(1.0, -5e-10, 1e-9) == WitnessMinimum::Touch);
  CHECK(classify_witness_minimum(1.0, -2e-9, 1e-9) == WitnessMinimum::HiddenCrossing);
  // starting on the zero (a departure from an event at the step start): not a touch, either
  // sign of the rounding-level start
  CHECK(classify_witness_minimum(6e-17, 1e-30, 1e-9) == WitnessMinimum::Clear);
  CHECK(classify_witness_minimum(1e-9, 0.0, 1e-9) == WitnessMinimum::Clear);
  CHECK(classify_witness_minimum(6e-17, -2e-9, 1e-9) == WitnessMinimum::HiddenCrossing);
}

TEST_CASE("(2.31) Filippov weight: tangent combination, normalization cancels",
          "[eq2.31][filippov]") {
  rc::prop("grad h . ((1-w) f1 + w f2) = 0 and w in [0,1] under (2.29)", [] {
    const Vec g = *asmc_test::vector_in(3, -2.0, 2.0);
    RC_PRE(g.norm() > 0.1);
    const Vec f1 = *asmc_test::vector_in(3, -3.0, 3.0), f2 = *asmc_test::vector_in(3, -3.0, 3.0);
    const double s1 = g.dot(f1), s2 = g.dot(f2);
    RC_PRE(std::abs(s1 - s2) > 1e-3);
    const double w = compute_filippov_weight(g, f1, f2);
    RC_ASSERT(std::abs(g.dot((1 - w) * f1 + w * f2)) <=
              1e-12 * (1 + f1.norm() + f2.norm()) * g.norm());
    RC_ASSERT(std::abs(compute_filippov_weight(g / g.norm(), f1, f2) - w) <=
              1e-12 * (1 + std::abs(w)));
    if (is_attracting_sliding(s1, s2)) RC_ASSERT(is_in_hull(w));
  });
  CHECK(std::isnan(compute_filippov_weight(Vec::Ones(2), Vec::Ones(2), Vec::Ones(2))));
}

TEST_CASE("(2.34)=(2.36) Filippov == Utkin for random affine-in-u systems, codim 1 and 2",
          "[eq2.34][eq2.36][filippov]") {
  rc::prop("same weights, same sliding field", [] {
    const Vec p = *asmc_test::vector_in(8, -1.0, 1.0);
    const Vec x = *asmc_test::vector_in(3, -1.0, 1.0);
    std::vector<std::pair<std::string, double>> params;
    for (int i = 0; i < 8; ++i) params.push_back({"p" + std::to_string(i), p(i)});
    // f = a(x) + B(x) u with B diagonally dominant so that sliding on both surfaces is attracting
    auto spec = input_system({"x1", "x2", "x3"}, {"x1 + p6*x3", "x2 - p7*x3"},
                             {"p0*sin(x2) + (3 + p1*cos(x3))*u1 + p2*u2",
                              "p3*x1*x3 + p4*u1 + (3 + x1^2)*u2", "p5 + x1*u1 - x2*u2"},
                             {"u1", "u2"}, {{"2", "-2"}, {"2", "-2"}}, params);
    auto sys = make_formula_system(spec);
    RC_ASSERT(sys->affine_in_inputs());
    for (unsigned sliding : {1u, 2u, 3u}) {
      for (unsigned pattern = 0; pattern < 4; ++pattern) {
        const SlidingSolution F =
            compute_sliding(*sys, Construction::Filippov, 0.0, x, pattern, sliding);
        const SlidingSolution U =
            compute_sliding(*sys, Construction::Utkin, 0.0, x, pattern, sliding);
        RC_ASSERT(F.status == U.status);
        if (F.status != RootStatus::Unique) continue;
        RC_ASSERT((F.lambda - U.lambda).cwiseAbs().maxCoeff() <= 1e-10);
        RC_ASSERT((F.field - U.field).cwiseAbs().maxCoeff() <= 1e-9);
        RC_ASSERT(F.residual <= 1e-10);
      }
    }
  });
}

TEST_CASE("(2.35) vs (2.30): quadratic in u, same weight, different fields",
          "[eq2.35][eq2.30][filippov]") {
  // f = (u + 1/2, u^2 + u), h = x1, u = 1 below, -1 above. Both weights are 3/4 (the first
  // component is affine in u), but Filippov's field is (0, 1/2), Utkin's (0, u_eq^2 + u_eq)
  // with u_eq = -1/2, i.e. (0, -1/4).
  auto sys = make_formula_system(
      input_system({"x1", "x2"}, {"x1"}, {"u + 1/2", "u^2 + u"}, {"u"}, {{"1", "-1"}}));
  CHECK_FALSE(sys->affine_in_inputs());
  const Vec x = Vec::Zero(2);
  const auto F = compute_sliding(*sys, Construction::Filippov, 0.0, x, 0, 1);
  const auto U = compute_sliding(*sys, Construction::Utkin, 0.0, x, 0, 1);
  REQUIRE(F.status == RootStatus::Unique);
  REQUIRE(U.status == RootStatus::Unique);
  CHECK(std::abs(F.lambda(0) - 0.75) < 1e-15);
  CHECK(std::abs(U.lambda(0) - 0.75) < 1e-15);
  CHECK(std::abs(F.field(1) - 0.5) < 1e-15);
  CHECK(std::abs(U.field(1) + 0.25) < 1e-15);
}

TEST_CASE("(2.36) Utkin: two equivalent controls reported, none reported", "[eq2.36][filippov]") {
  // n.f = u^2 - c with u = 1 - 2 lambda: c = 1/4 has u = +-1/2, lambda = 1/4 and 3/4
  auto two = make_formula_system(
      input_system({"x1", "x2"}, {"x1"}, {"u^2 - 1/4", "u"}, {"u"}, {{"1", "-1"}}));
  const auto U = compute_sliding(*two, Construction::Utkin, 0.0, Vec::Zero(2), 0, 1);
  REQUIRE(U.status == RootStatus::Multiple);
  REQUIRE(U.roots.size() == 2);
  CHECK(std::abs(U.roots[0](0) - 0.25) < 1e-14);
  CHECK(std::abs(U.roots[1](0) - 0.75) < 1e-14);
  // c = 2: u^2 <= 1 < 2, no equivalent control in the hull
  auto none = make_formula_system(
      input_system({"x1", "x2"}, {"x1"}, {"u^2 - 2", "u"}, {"u"}, {{"1", "-1"}}));
  const auto N = compute_sliding(*none, Construction::Utkin, 0.0, Vec::Zero(2), 0, 1);
  CHECK(N.status == RootStatus::None);
  CHECK(N.roots.empty());
  CHECK_THROWS_AS(compute_mode_field(*none, Construction::Utkin, 0.0, Vec::Zero(2), 0, 1),
                  asmc::NumericalFailure);
}

TEST_CASE("codim 2: bilinear Filippov selection with two solutions is reported",
          "[eq2.31][codim2][filippov]") {
  // corner fields chosen so that the bilinear combination is
  // (1 - l1 - l2, 3/16 - l1 l2, l1): solutions (1/4, 3/4) and (3/4, 1/4), which slide
  // along x3 at 1/4 and 3/4: two different motions.
  auto sys = make_formula_system(piecewise_system(
      {"x1", "x2", "x3"}, {"x1", "x2"},
      {{"1", "3/16", "0"}, {"0", "3/16", "1"}, {"0", "3/16", "0"}, {"-1", "-13/16", "1"}}));
  const auto F = compute_sliding(*sys, Construction::Filippov, 0.0, Vec::Zero(3), 0, 3);
  REQUIRE(F.status == RootStatus::Multiple);
  REQUIRE(F.roots.size() == 2);
  std::vector<double> l1 = {F.roots[0](0), F.roots[1](0)};
  std::sort(l1.begin(), l1.end());
  CHECK(std::abs(l1[0] - 0.25) < 1e-12);
  CHECK(std::abs(l1[1] - 0.75) < 1e-12);
  for (const Vec& l : F.roots) CHECK(std::abs(l(0) + l(1) - 1.0) < 1e-12);
  // Utkin needs the input form
  CHECK_THROWS_AS(compute_sliding(*sys, Construction::Utkin, 0.0, Vec::Zero(3), 0, 3),
                  asmc::InputError);
}

TEST_CASE("formula system: bad input names file, key and column", "[filippov][input]") {
  auto bad = input_system({"x1"}, {"x1"}, {"u + q"}, {"u"}, {{"1", "-1"}});
  try {
    make_formula_system(bad);
    FAIL("no error");
  } catch (const asmc::InputError& e) {
    CHECK(
        std::string(e.what()) ==
        "test.toml: system.field[0]: column 5: unknown symbol 'q' (known: x1, t, u) in \"u + q\"");
  }
  auto wrong_n = input_system({"x1", "x2"}, {"x1"}, {"u"}, {"u"}, {{"1", "-1"}});
  CHECK_THROWS_AS(make_formula_system(wrong_n), asmc::InputError);
  auto u_in_h = input_system({"x1"}, {"x1 + u"}, {"u"}, {"u"}, {{"1", "-1"}});
  CHECK_THROWS_WITH(make_formula_system(u_in_h),
                    Catch::Contains("system.surfaces[0]: column 6: unknown symbol 'u'"));
  // moving surfaces are allowed: h_t is the symbolic derivative in t
  auto t_in_h = input_system({"x1"}, {"x1 - t^2"}, {"u"}, {"u"}, {{"1", "-1"}});
  const auto moving = make_formula_system(t_in_h);
  Vec ht;
  moving->surface_rates(1.5, Vec::Constant(1, 0.0), ht);
  CHECK(ht(0) == Approx(-3.0).epsilon(1e-15));
}

namespace {
/// Four corner fields on h = (x1, x2) in R^3 (pattern bit 0: x1 > 0, bit 1: x2 > 0):
/// f_00 = (c1, c2, a0), f_01 = (-c1, c2, a1), f_10 = (c1, -c2, a2), f_11 = (-c1, -c2, a3).
/// Tangency forces w_00 = w_11 = s, w_01 = w_10 = 1/2 - s, s in [0, 1/2], so the sliding
/// velocity is (0, 0, s (a0 + a3) + (1/2 - s)(a1 + a2)): the segment between (a0 + a3)/2 and
/// (a1 + a2)/2, a point when a0 + a3 = a1 + a2 (as for every field affine in u).
FormulaSystemSpec four_corners(int c1, int c2, const std::array<int, 4>& a) {
  auto s = [](int v) { return std::to_string(v); };
  return piecewise_system({"x1", "x2", "x3"}, {"x1", "x2"},
                          {{s(c1), s(c2), s(a[0])},
                           {s(-c1), s(c2), s(a[1])},
                           {s(c1), s(-c2), s(a[2])},
                           {s(-c1), s(-c2), s(a[3])}});
}
}  // namespace

TEST_CASE("codim 2: the Filippov set of four corner fields is a segment or a point",
          "[codim2][filippov_set][filippov]") {
  SECTION("a = (2, 0, 0, 0): the segment [0, 1] of x3' (the bilinear selection takes 1/2)") {
    auto sys = make_formula_system(four_corners(1, 1, {2, 0, 0, 0}));
    const FilippovSet F = compute_filippov_set(*sys, 0.0, Vec::Zero(3), 0, 3);
    REQUIRE_FALSE(F.empty);
    CHECK(F.dimension == 1);
    CHECK(F.vertices.size() == 2);
    CHECK(std::abs(F.min(2)) < 1e-15);
    CHECK(std::abs(F.max(2) - 1.0) < 1e-15);
    CHECK(F.max.head(2).cwiseAbs().maxCoeff() < 1e-15);
    CHECK(F.min.head(2).cwiseAbs().maxCoeff() < 1e-15);
    const SlidingSolution B =
        compute_sliding(*sys, Construction::Filippov, 0.0, Vec::Zero(3), 0, 3);
    REQUIRE(B.status == RootStatus::Unique);
    CHECK(std::abs(B.field(2) - 0.5) < 1e-14);
  }
  SECTION("the affine two-surface system of test problem 4: a point") {
    auto sys = make_formula_system(input_system({"x1", "x2", "x3"}, {"x1", "x2"},
                                                {"u1 + 1/2", "u2 - 1/2", "u1 + 2*u2"}, {"u1", "u2"},
                                                {{"1", "-1"}, {"1", "-1"}}));
    const FilippovSet F = compute_filippov_set(*sys, 0.0, Vec::Zero(3), 0, 3);
    REQUIRE_FALSE(F.empty);
    CHECK(F.dimension == 0);
    CHECK(std::abs(F.min(2) - 0.5) < 1e-15);  // u = (-1/2, 1/2): x3' = 1/2
    CHECK(std::abs(F.max(2) - 0.5) < 1e-15);
  }
  SECTION("no tangent vector in the hull: empty") {
    // every corner field has x1' = 1: nothing is tangent to x1 = 0
    auto sys = make_formula_system(
        piecewise_system({"x1", "x2", "x3"}, {"x1", "x2"},
                         {{"1", "1", "0"}, {"1", "1", "0"}, {"1", "-1", "0"}, {"1", "-1", "0"}}));
    CHECK(compute_filippov_set(*sys, 0.0, Vec::Zero(3), 0, 3).empty);
  }
  rc::prop("range [(a1+a2)/2, (a0+a3)/2] of x3', dimension 1 unless equal", [] {
    const int c1 = *rc::gen::inRange(1, 6), c2 = *rc::gen::inRange(1, 6);
    std::array<int, 4> a;
    for (int& v : a) v = *rc::gen::inRange(-20, 21);
    auto sys = make_formula_system(four_corners(c1, c2, a));
    const FilippovSet F = compute_filippov_set(*sys, 0.0, Vec::Zero(3), 0, 3);
    RC_ASSERT(!F.empty);
    const double p = 0.5 * (a[0] + a[3]), q = 0.5 * (a[1] + a[2]);
    RC_ASSERT(F.dimension == (p == q ? 0 : 1));
    RC_ASSERT(std::abs(F.min(2) - std::min(p, q)) <= 1e-13);
    RC_ASSERT(std::abs(F.max(2) - std::max(p, q)) <= 1e-13);
    RC_ASSERT(F.min.head(2).cwiseAbs().maxCoeff() <= 1e-13);
    RC_ASSERT(F.max.head(2).cwiseAbs().maxCoeff() <= 1e-13);
    // the bilinear selection (lambda = (1/2, 1/2): x3' = mean of a) lies in the set
    const SlidingSolution B =
        compute_sliding(*sys, Construction::Filippov, 0.0, Vec::Zero(3), 0, 3);
    RC_ASSERT(B.status == RootStatus::Unique);
    RC_ASSERT(std::abs(B.field(2) - 0.25 * (a[0] + a[1] + a[2] + a[3])) <= 1e-12);
  });
}
