// SPDX-License-Identifier: GPL-3.0-or-later
// Exact null twists (appendix C.1, SPEC 5): lines built to be reciprocal to a screw of known
// axis and pitch; the exact null space must give back that screw, exactly.
#include <array>
#include <boost/multiprecision/cpp_int.hpp>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "asmc/singularity/grassmann_exact.hpp"
#include "asmc_test/rc.hpp"

namespace {

namespace sg = asmc::singularity;
using Rat = boost::multiprecision::cpp_rational;
using V = std::array<Rat, 3>;

V cross(const V& a, const V& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Rat dot(const V& a, const V& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
V plus(const V& a, const V& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
V times(const Rat& s, const V& a) {
  return {s * a[0], s * a[1], s * a[2]};
}
bool is_zero(const V& a) {
  return a[0] == 0 && a[1] == 0 && a[2] == 0;
}

V parse(const std::array<std::string, 3>& t) {
  return {Rat(t[0]), Rat(t[1]), Rat(t[2])};
}
sg::RationalPoint text(const V& a) {
  return {a[0].str(), a[1].str(), a[2].str()};
}

/// Small random integers and rationals, seeded by RapidCheck.
struct Rng {
  std::mt19937_64 engine;
  Rat integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(engine); }
  Rat fraction() { return integer(-6, 6) / integer(1, 4); }
  V point() { return {fraction(), fraction(), fraction()}; }
};

}  // namespace

TEST_CASE("(C.1) exact null twist: lines reciprocal to a screw give back its axis and pitch",
          "[appC][singularity][exact]") {
  rc::prop("axis through r along u, pitch h (or a translation along u)", [] {
    Rng g{std::mt19937_64(*rc::gen::arbitrary<std::uint64_t>())};
    const bool translation = *rc::gen::arbitrary<bool>();
    const V r = g.point(), u = g.point();
    RC_PRE(!is_zero(u));
    const Rat h = g.fraction();
    // the screw's velocity at a point A: v_A = h u + u x (A - r) (w = u), or u (translation)
    auto velocity = [&](const V& a) {
      return translation ? u : plus(times(h, u), cross(u, plus(a, times(-1, r))));
    };
    // six lines through random A with directions p normal to v_A: reciprocal to the screw
    std::vector<sg::RationalSegment> lines;
    for (int i = 0; i < 6; ++i) {
      const V a = g.point(), p = cross(velocity(a), g.point());
      RC_PRE(!is_zero(p));
      lines.push_back({text(a), text(plus(a, p))});
    }
    const auto twists = sg::null_twists_exact(lines);
    RC_PRE(twists.size() == 1u);  // six generic lines of a linear complex: rank 5
    const auto& t = twists[0];
    const V w = parse(t.w), v = parse(t.v);
    RC_ASSERT(t.translation == translation);
    if (translation) {
      RC_ASSERT(is_zero(w));
      RC_ASSERT(is_zero(cross(v, u)));
      RC_ASSERT(t.pitch == "inf");
      return;
    }
    RC_ASSERT(is_zero(cross(w, u)));  // axis direction
    RC_ASSERT(Rat(t.pitch) == h);     // pitch, exactly
    const V p = parse(t.point);       // axis point: on the axis, closest to O
    RC_ASSERT(is_zero(cross(plus(p, times(-1, r)), u)));
    RC_ASSERT(dot(p, u) == 0);
    // the twist itself: v_O = h w + p x w
    RC_ASSERT(v == plus(times(h, w), cross(p, w)));
    RC_ASSERT(std::abs(t.numeric.pitch - h.convert_to<double>()) <=
              1e-12 * (1 + std::abs(h.convert_to<double>())));
  });
}

TEST_CASE("(C.1) exact null twists: none for six independent lines", "[appC][singularity][exact]") {
  // the six edges of a tetrahedron are independent
  const std::vector<sg::RationalSegment> edges{
      {{"0", "0", "0"}, {"1", "0", "0"}}, {{"0", "0", "0"}, {"0", "1", "0"}},
      {{"0", "0", "0"}, {"0", "0", "1"}}, {{"1", "0", "0"}, {"0", "1", "0"}},
      {{"0", "1", "0"}, {"0", "0", "1"}}, {{"0", "0", "1"}, {"1", "0", "0"}}};
  CHECK(sg::null_twists_exact(edges).empty());
  // four concurrent lines (rank 3): a 3-D null space of rotations about axes through the point
  const std::vector<sg::RationalSegment> star{{{"1", "2", "3"}, {"2", "2", "3"}},
                                              {{"1", "2", "3"}, {"1", "5", "3"}},
                                              {{"1", "2", "3"}, {"1", "2", "7"}},
                                              {{"1", "2", "3"}, {"2", "3", "4"}}};
  const auto t = sg::null_twists_exact(star);
  REQUIRE(t.size() == 3u);
  for (const auto& s : t) {
    CHECK(s.pitch == "0");
    // the axis passes through (1, 2, 3): (c - point) parallel to w
    const V c{1, 2, 3};
    CHECK(is_zero(cross(plus(c, times(-1, parse(s.point))), parse(s.w))));
  }
}
