// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 19: the analyser on designs whose answers are known from outside the code: the 3-3
// octahedral manipulator (singular exactly at yaw +-90 degrees), an architecture-singular
// design (base joints on one line: singular at every pose), raw line sets, and certificates
// of boxes whose sampled sigma_min is far from 0.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "asmc/common/errors.hpp"
#include "asmc/model/hexapod.hpp"
#include "asmc/singularity/analyser.hpp"
#include "asmc/singularity/certify.hpp"
#include "asmc/singularity/grassmann_exact.hpp"
#include "asmc/singularity/locus_mesh.hpp"
#include "asmc_test/rc.hpp"

namespace {

namespace sg = asmc::singularity;
constexpr double pi = std::numbers::pi;

/// The 3-3 octahedral manipulator: the semi-regular generator with both half-angles 0
/// (base vertices at 90, 210, 330 degrees, platform vertices at 30, 150, 270 degrees; the
/// platform vertex at 30 degrees joined to the base vertices at 330 and 90 degrees).
asmc::HexapodParameters octahedral() {
  asmc::SemiRegularHexapod s;
  s.base_half_angle = 0;
  s.platform_half_angle = 0;
  s.base_radius = 1.0;
  s.platform_radius = 0.5;
  s.height = 0.8;
  asmc::HexapodParameters p;
  p.geometry = asmc::make_semi_regular_hexapod(s, "octahedral");
  return p;
}

asmc::VecN<double> pose(double x, double y, double z, double a, double b, double c) {
  asmc::VecN<double> q(6);
  q << x, y, z, a, b, c;
  return q;
}

/// Base joints on the x axis, platform joints spread in the platform plane.
asmc::HexapodGeometry collinear_base() {
  asmc::HexapodGeometry g;
  for (int i = 0; i < 6; ++i) {
    const double a = 2 * pi * i / 6 + 0.3;
    g.base.col(i) << 0.2 * i - 0.5, 0, 0;
    g.platform.col(i) << 0.4 * std::cos(a), 0.4 * std::sin(a), 0;
  }
  g.home_position << 0, 0, 0.5;
  return g;
}

}  // namespace

TEST_CASE("(C.2) 3-3 octahedral manipulator: singular exactly at yaw +-90 degrees",
          "[appC][singularity][hard]") {
  // Merlet (1989, "Singular configurations of parallel manipulators and Grassmann
  // geometry", IJRR 8(5)): a 3-3 design, each platform vertex B_j joined to the two ends of a
  // base edge e_j, is singular iff the platform plane and the three planes (B_j, e_j) meet in
  // one point. Platform and base horizontal: plane (B_j, e_j) cuts the platform plane in the
  // line through B_j parallel to e_j. In the octahedral design B_j lies (at yaw psi = 0)
  // above the midpoint direction theta_j of e_j, and e_j is normal to that direction. The
  // three lines are images of each other under the 120-degree rotation about the vertical
  // axis, so they meet in one point only on that axis, i.e. iff each passes through the
  // centre: iff B_j is parallel to e_j, iff psi = +-90 degrees. So: regular at every other
  // yaw, singular (rank 5) at +-90 degrees.
  const auto p = octahedral();
  const asmc::Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  const auto home = sg::analyse_pose(h, pose(0, 0, 0.8, 0, 0, 0), L);
  CHECK(home.rank == 6);
  for (double yaw : {pi / 2, -pi / 2}) {
    const auto a = sg::analyse_pose(h, pose(0, 0, 0.8, 0, 0, yaw), L);
    CHECK(a.rank == 5);
    CHECK(a.sigma_min < 1e-12);
    CHECK(sg::singularity_kind(a) == "mechanism");
  }
  // from home along yaw, the first singular pose is at pi/2 (TOMS 748 on det W)
  const double t =
      sg::distance_to_singularity(h, pose(0, 0, 0.8, 0, 0, 0), pose(0, 0, 0, 0, 0, 1), L, 2.0, 200);
  CHECK(t == Approx(pi / 2).margin(1e-9));
  // and no other yaw in (-pi/2, pi/2) is singular, at any height
  for (double z : {0.3, 0.8, 1.5})
    for (int k = -89; k <= 89; ++k) {
      const auto a = sg::analyse_pose(h, pose(0, 0, z, 0, 0, k * pi / 180), L);
      INFO("z " << z << " yaw " << k);
      CHECK(a.sigma_min > 1e-4);
    }
}

TEST_CASE("(C.2) 3-3 design in exact mode: Merlet's four planes through one point",
          "[appC][singularity][hard][exact]") {
  // A non-symmetric rational 3-3 design: base A1 = (2,0,0), A2 = (-1,2,0), A3 = (-1,-2,0),
  // edges e1 = A2 - A1, e2 = A3 - A2, e3 = A1 - A3; platform vertices B_j = C + e_j / 3 at
  // height 1 with C = (0,0,1): the lines through B_j parallel to e_j meet at C, so Merlet's
  // four planes share C and det W = 0 exactly. Moving B_1 by 1/10 along x breaks the
  // concurrency (the three lines then bound a triangle): det W != 0.
  asmc::HexapodGeometry g;
  const Eigen::Vector3d A1(2, 0, 0), A2(-1, 2, 0), A3(-1, -2, 0);
  const Eigen::Vector3d C(0, 0, 1);
  const Eigen::Vector3d B1 = C + (A2 - A1) / 3, B2 = C + (A3 - A2) / 3, B3 = C + (A1 - A3) / 3;
  g.base << A1, A2, A2, A3, A3, A1;
  g.platform << B1, B1, B2, B2, B3, B3;  // platform frame = base frame at the identity pose
  // exact: the doubles of 2/3 and -4/3 are not 2/3 and -4/3, so give the pose's offset to
  // the exact thirds instead: platform joints scaled by 3, pose position 0, quaternion 1
  asmc::HexapodGeometry g3 = g;
  g3.base *= 3;
  g3.platform *= 3;  // integers now: 3 B_j = 3 C + e_j
  sg::RationalPose at;
  at.position = {"0", "0", "0"};
  const auto e = sg::classify_pose_exact(g3, at);
  CHECK(e.det_sign == 0);
  CHECK(e.grassmann.rank == 5);
  REQUIRE(e.null_twists.size() == 1);
  sg::RationalPose moved = at;
  moved.position = {"0", "0", "0"};
  asmc::HexapodGeometry g4 = g3;
  g4.platform.col(0).x() += 0.25;  // B1 moves (both legs of B1): concurrency broken
  g4.platform.col(1).x() += 0.25;
  CHECK(sg::classify_pose_exact(g4, moved).det_sign != 0);
  // the numeric mode sees the same: rank 5 at the concurrent design
  g.allow_singular_home = true;
  g.home_position.setZero();
  CHECK_NOTHROW(g.validate("3-3"));
  asmc::HexapodParameters p;
  p.geometry = g;
  const auto a = sg::analyse_pose(asmc::Hexapod(p), pose(0, 0, 0, 0, 0, 0), 1.0);
  CHECK(a.rank == 5);
}

TEST_CASE("(C.1) architecture-singular design: base joints on a line, singular at every pose",
          "[appC][singularity][hard]") {
  // Every leg meets the base line (the x axis), so every leg is reciprocal to the zero-pitch
  // screw along it (C.1: reciprocal product 0 iff coplanar): W s = 0 for s = (v_O, L w) =
  // (0, L e_x) at every pose. The design is refused where a regular home is needed and
  // accepted with allow_singular_home.
  asmc::HexapodGeometry g = collinear_base();
  CHECK_THROWS_WITH(g.validate("s.toml: plant.geometry"),
                    Catch::Contains("allow_singular_home") && Catch::Contains("s.toml: plant"));
  g.allow_singular_home = true;
  CHECK_NOTHROW(g.validate("s.toml: plant.geometry"));
  asmc::HexapodParameters p;
  p.geometry = g;
  const asmc::Hexapod h(p);
  const double L = g.characteristic_length();
  rc::prop("rank <= 5 and the rotation about the base line is a null twist", [&] {
    const double x = *rc::gen::inRange(-100, 101) * 1e-3, y = *rc::gen::inRange(-100, 101) * 1e-3,
                 z = *rc::gen::inRange(200, 801) * 1e-3;
    const double a = *rc::gen::inRange(-300, 301) * 1e-3, b = *rc::gen::inRange(-300, 301) * 1e-3,
                 c = *rc::gen::inRange(-1500, 1501) * 1e-3;
    const auto an = sg::analyse_pose(h, pose(x, y, z, a, b, c), L);
    RC_ASSERT(an.rank <= 5);
    sg::Vec6<double> s = sg::Vec6<double>::Zero();
    s(3) = L;
    RC_ASSERT((an.lines * s).cwiseAbs().maxCoeff() < 1e-12);
  });
  // the locus mesh: det W_raw = 0 on the whole box, reported at once (no refinement of noise)
  sg::MeshSpec m;
  m.lower << -0.1, -0.1, 0.3;
  m.upper << 0.1, 0.1, 0.6;
  CHECK(sg::max_relative_raw_determinant(h, m) < sg::identically_singular_tolerance);
  CHECK(sg::mesh_singular_locus(h, m, "s.toml: singularity.mesh").triangles.empty());
  // a regular design is not mistaken for it: the telescope box of the docs' mesh example
  const asmc::Hexapod t{asmc::HexapodParameters{}};
  CHECK(sg::max_relative_raw_determinant(t, sg::MeshSpec{}) > 1e-3);
}

TEST_CASE("(4.9) a 3-3 design is accepted where a regular home is needed, a singular one not",
          "[eq4.9][singularity][hard]") {
  // the octahedral design (coincident joints) is regular at home: accepted as it is
  CHECK_NOTHROW(octahedral().validate("octahedral"));
  // an architecture-singular design only with the flag
  asmc::HexapodParameters p;
  p.geometry = collinear_base();
  CHECK_THROWS_AS(p.validate("s.toml: plant"), asmc::InputError);
  p.geometry.allow_singular_home = true;
  CHECK_NOTHROW(p.validate("s.toml: plant"));
}

TEST_CASE("SPEC 5: certify proves a +-0.05 m, yaw +-0.3 rad box of the telescope hexapod",
          "[singularity][hard][certify]") {
  // issue 19: sampled sigma_min >= 0.49 on this box, yet 0 % certified after 20,000 boxes by
  // the natural-form test with L-scaled splits. The mean-value test and effect-weighted
  // splits certify it; the same with L = 1 mm (splits no longer in units of L).
  const asmc::HexapodParameters p;
  const asmc::Hexapod h(p);
  sg::CertifySpec s;
  s.lower = pose(-0.05, -0.05, 0.4036 - 0.05, 0, 0, -0.3);
  s.upper = pose(0.05, 0.05, 0.4036 + 0.05, 0, 0, 0.3);
  double sampled = 1e300;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j)
      for (int k = 0; k <= 4; ++k)
        for (int c = 0; c <= 6; ++c) {
          const asmc::VecN<double> q =
              s.lower +
              (s.upper - s.lower).cwiseProduct(pose(i / 4.0, j / 4.0, k / 4.0, 0, 0, c / 6.0));
          sampled = std::min(sampled,
                             sg::analyse_pose(h, q, p.geometry.characteristic_length()).sigma_min);
        }
  CHECK(sampled > 0.4);  // the 0.49, on this coarser grid
  const double L = p.geometry.characteristic_length();
  s.length = L;
  const auto r = sg::certify_box(h, L, s, "certify");
  CHECK(r.outcome == "certified");
  CHECK(r.certified_fraction == Approx(1.0).epsilon(1e-12));
  CHECK(r.boxes < 20000);
  s.length = 1e-3;
  const auto mm = sg::certify_box(h, L, s, "certify");
  CHECK(mm.outcome == "certified");
  CHECK(mm.boxes < 20000);
}
