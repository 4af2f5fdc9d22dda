// SPDX-License-Identifier: GPL-3.0-or-later
// The hexapod analyser: line matrix against the leg Jacobian, null twist, mechanism vs
// orientation-coordinate singularities, the 90-degree (Fichter) singularity of the
// semi-regular hexapod, maps (deterministic in the thread count), certificates, epsilon.
#include <cmath>
#include <numbers>
#include <random>

#include "asmc/common/errors.hpp"
#include "asmc/singularity/analyser.hpp"
#include "asmc/singularity/certify.hpp"
#include "asmc/singularity/epsilon_policy.hpp"
#include "asmc/singularity/grassmann.hpp"
#include "asmc/singularity/map.hpp"
#include "asmc_test/rc.hpp"

namespace {

using asmc::Hexapod;
using asmc::HexapodOrientation;
using asmc::HexapodParameters;
using asmc::VecN;
namespace sg = asmc::singularity;
constexpr double pi = std::numbers::pi;

HexapodParameters params(HexapodOrientation o = HexapodOrientation::TaitBryanXYZ) {
  HexapodParameters p;
  p.orientation = o;
  return p;
}

VecN<double> pose(double x, double y, double z, double a, double b, double c) {
  VecN<double> q(6);
  q << x, y, z, a, b, c;
  return q;
}

/// x-y-z pose rotated by `yaw` about the vertical through the platform origin.
VecN<double> yawed(double yaw, double z = 0.4036) {
  return pose(0, 0, z, 0, 0, yaw);
}

}  // namespace

TEST_CASE("(4.9) line matrix: l' = W (v_O, L w) equals the leg Jacobian L(q) q'",
          "[eq4.9][appC][singularity]") {
  const auto p = params();
  const Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  rc::prop("both give the leg rates", [&] {
    const Eigen::VectorXd d = *asmc_test::vector_in(6, -0.05, 0.05);
    const VecN<double> q = pose(d(0), d(1), 0.4036 + d(2), 5 * d(3), 5 * d(4), 5 * d(5));
    const VecN<double> dq = *asmc_test::vector_in(6, -1, 1);
    // twist of the platform: w = R E phi', v_O = p' - w x p
    const Eigen::Vector3d w =
        h.rotation(q) * asmc::hexapod_rate_map<double>(h.orientation(), q.tail<3>()) * dq.tail<3>();
    const Eigen::Vector3d vO = dq.head<3>() - w.cross(q.head<3>());
    sg::Vec6<double> s;
    s << vO, L * w;
    const auto W = sg::leg_line_matrix<double>(h, q, sg::LineForm::UnitConsistent, L);
    RC_ASSERT((W * s - h.leg_jacobian(q) * dq).norm() < 1e-12);
  });
}

TEST_CASE("(C.2) semi-regular hexapod: platform yawed 90 degrees is a mechanism singularity",
          "[appC][singularity]") {
  // Fichter (1986): a semi-regular 6-6 platform rotated by +-90 deg about the vertical is
  // singular at every height; the legs then lie in a linear complex.
  for (double height : {0.3, 0.4036, 0.6}) {
    HexapodParameters p = params();
    asmc::SemiRegularHexapod s;
    s.height = height;
    p.geometry = asmc::make_semi_regular_hexapod(s, "gen");
    const Hexapod h(p);
    const double L = p.geometry.characteristic_length();
    const auto at = sg::analyse_pose(h, yawed(pi / 2, height), L);
    CHECK(at.rank == 5);
    CHECK(at.mechanism_singular);
    CHECK_FALSE(at.coordinates_singular);
    CHECK(sg::singularity_kind(at) == "mechanism");
    // det changes sign across it and the root is found at 90 deg
    const double t =
        sg::distance_to_singularity(h, yawed(pi / 2 - 0.2, height), pose(0, 0, 0, 0, 0, 1), L, 0.4);
    CHECK(t == Approx(0.2).margin(1e-9));
    // the null twist is a rotation about the vertical axis through the centre? check the
    // defining property instead: W s = 0 for s = (v_O, L w) of the reported twist
    const auto& tw = at.null_twist;
    sg::Vec6<double> sv;
    sv << tw.v, L * tw.w;
    CHECK((at.lines * sv).norm() < 1e-9 * sv.norm());
    // the six legs form a circuit of a linear complex (5a or 5b)
    std::vector<sg::Vec6<double>> ls;
    for (int i = 0; i < 6; ++i) ls.push_back(at.lines.row(i).transpose());
    const auto g = sg::classify_lines(ls, {1.0, 1e-7});
    REQUIRE(g.circuits.size() == 1);
    CHECK(g.circuits[0].lines.size() == 6);
    CHECK((g.circuits[0].label == "5a" || g.circuits[0].label == "5b"));
    // home is regular
    const auto home = sg::analyse_pose(h, yawed(0, height), L);
    CHECK(home.rank == 6);
    CHECK(home.condition < 1e3);
  }
}

TEST_CASE("SPEC 5: mechanism and orientation-coordinate singularities are told apart",
          "[appA][appC][singularity]") {
  const Hexapod zxz(params(HexapodOrientation::EulerZXZ));
  const Hexapod xyz(params(HexapodOrientation::TaitBryanXYZ));
  const double L = HexapodParameters{}.geometry.characteristic_length();
  // home in z-x-z coordinates (phi2 = 0): coordinates singular, mechanism regular
  const auto a = sg::analyse_pose(zxz, pose(0, 0, 0.4036, 0, 0, 0), L);
  CHECK(a.coordinates_singular);
  CHECK_FALSE(a.mechanism_singular);
  CHECK(sg::singularity_kind(a) == "orientation coordinates");
  // the same physical pose in x-y-z coordinates: regular, same line matrix
  const auto b = sg::analyse_pose(xyz, pose(0, 0, 0.4036, 0, 0, 0), L);
  CHECK(sg::singularity_kind(b) == "regular");
  CHECK((a.lines - b.lines).norm() < 1e-15);
  // a physical pose is one line matrix whatever the coordinates: z-x-z (a, b, c) equals
  // x-y-z coordinates of the same rotation Rz(a) Rx(b) Rz(c)
  rc::prop("line matrix depends on the pose, not on the coordinates", [&] {
    const Eigen::VectorXd e = *asmc_test::vector_in(3, -1, 1);
    const Eigen::Matrix3d R =
        asmc::hexapod_rotation<double>(HexapodOrientation::EulerZXZ, Eigen::Vector3d(e));
    // x-y-z angles of R = Rx(a) Ry(b) Rz(c): b = asin(R02), a = atan2(-R12, R22), c = atan2(-R01,
    // R00)
    const double bb = std::asin(R(0, 2)), aa = std::atan2(-R(1, 2), R(2, 2)),
                 cc = std::atan2(-R(0, 1), R(0, 0));
    const auto wz = sg::leg_line_matrix<double>(zxz, pose(0.01, 0, 0.4, e(0), e(1), e(2)),
                                                sg::LineForm::UnitConsistent, L);
    const auto wx = sg::leg_line_matrix<double>(xyz, pose(0.01, 0, 0.4, aa, bb, cc),
                                                sg::LineForm::UnitConsistent, L);
    RC_ASSERT((wz - wx).norm() < 1e-12);
  });
}

TEST_CASE("SPEC 5: rank tolerance and unit-consistent condition number", "[singularity]") {
  const auto p = params();
  const Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  const auto home = sg::analyse_pose(h, yawed(0), L);
  // the condition number of W does not depend on the unit of length when L scales with it:
  // scale the whole geometry by 1000 (metres -> millimetres) and L with it
  HexapodParameters mm = p;
  mm.geometry.base *= 1000;
  mm.geometry.platform *= 1000;
  const Hexapod hmm(mm);
  const auto home_mm = sg::analyse_pose(hmm, pose(0, 0, 403.6, 0, 0, 0), 1000 * L);
  CHECK(home_mm.condition == Approx(home.condition).epsilon(1e-10));
  CHECK(home_mm.det == Approx(home.det).epsilon(1e-10));
  CHECK(home.rank == 6);
}

TEST_CASE("SPEC 5: map is the same for 1 and 2 threads and finds the 90-degree locus",
          "[singularity]") {
  HexapodParameters p = params();
  p.geometry = asmc::make_semi_regular_hexapod({}, "gen");
  const Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  sg::MapSpec s;
  s.pose = yawed(0);
  s.axes = {2, 5};  // Z and phi3 (yaw)
  s.lower = {0.3, 1.2};
  s.upper = {0.6, 1.9};
  s.points = {21, 36};
  s.threads = 1;
  const auto one = sg::compute_map(h, L, s, "map");
  s.threads = 2;
  const auto two = sg::compute_map(h, L, s, "map");
  REQUIRE(one.points.size() == two.points.size());
  for (std::size_t k = 0; k < one.points.size(); ++k) {
    CHECK(one.points[k].det == two.points[k].det);
    CHECK(one.points[k].sigma_min == two.points[k].sigma_min);
  }
  // the locus is the line phi3 = pi/2 for every height: one cell per Z column
  CHECK(one.locus.size() == 20);
  for (const auto& c : one.locus) CHECK(std::abs(c[1] - pi / 2) < 0.7 / 35);
  // bad specs name the key
  s.points = {1, 10};
  CHECK_THROWS_WITH(sg::compute_map(h, L, s, "f.toml: map"), Catch::Contains("f.toml: map.points"));
}

TEST_CASE("SPEC 5: certified boxes contain no singular sample; a box around 90 deg is refuted",
          "[singularity]") {
  HexapodParameters p = params();
  p.geometry = asmc::make_semi_regular_hexapod({}, "gen");
  const Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  sg::CertifySpec s;
  s.lower = pose(-0.02, -0.02, 0.39, -0.02, -0.02, -0.05);
  s.upper = pose(0.02, 0.02, 0.42, 0.02, 0.02, 0.05);
  const auto r = sg::certify_box(h, L, s, "certify");
  CHECK(r.outcome == "certified");
  CHECK(r.certified_fraction == Approx(1.0).epsilon(1e-12));
  // dense sampling of the certified box: det never changes sign, never zero
  const double d0 = sg::analyse_fast(h, yawed(0), L).det;
  // 20000 uniform samples (fixed seed) and the 64 corners
  std::mt19937_64 gen(20261214);
  int same_sign = 0;
  for (int n = 0; n < 20000 + 64; ++n) {
    VecN<double> q(6);
    for (int k = 0; k < 6; ++k)
      q(k) = n < 64 ? ((n >> k) & 1 ? s.upper(k) : s.lower(k))
                    : std::uniform_real_distribution<double>(s.lower(k), s.upper(k))(gen);
    same_sign += sg::analyse_fast(h, q, L).det * d0 > 0;
  }
  CHECK(same_sign == 20000 + 64);
  // a box around the 90-degree singularity: refuted with a singular pose inside
  sg::CertifySpec t = s;
  t.lower(5) = pi / 2 - 0.1;
  t.upper(5) = pi / 2 + 0.3;
  const auto bad = sg::certify_box(h, L, t, "certify");
  REQUIRE(bad.outcome == "singular");
  REQUIRE(bad.singular_pose.has_value());
  for (int k = 0; k < 6; ++k) {
    CHECK(bad.singular_pose->coeff(k) >= t.lower(k));
    CHECK(bad.singular_pose->coeff(k) <= t.upper(k));
  }
  CHECK(std::abs(bad.singular_det) < 1e-12);
  CHECK(sg::analyse_pose(h, *bad.singular_pose, L, {0, 1e-9, 1e-9}).rank <= 5);
  // bad boxes are refused
  t.upper(0) = t.lower(0) - 1;
  CHECK_THROWS_AS(sg::certify_box(h, L, t, "certify"), asmc::InputError);
}

TEST_CASE("(2.23) epsilon policy grows as the smallest singular value falls",
          "[eq2.23][singularity]") {
  HexapodParameters p = params();
  p.geometry = asmc::make_semi_regular_hexapod({}, "gen");
  const Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  sg::EpsilonLaw law;
  law.threshold = 0.2;
  law.eps_min = 1e-4;
  law.eps_max = 0.1;
  const auto eps = sg::sigma_min_epsilon(h, L, law);
  const asmc::MatN<double> g = asmc::MatN<double>::Identity(6, 6);
  CHECK(eps(yawed(0), g, 0) == Approx(1e-4));  // far from singular: eps_min
  double prev = 0;
  for (double yaw : {1.2, 1.4, 1.5, 1.55, pi / 2}) {
    const double e = eps(yawed(yaw), g, 0);
    CHECK(e >= prev);
    prev = e;
  }
  CHECK(prev == Approx(0.1).margin(1e-6));  // at the singular pose: eps_max
  law.eps_max = -1;
  CHECK_THROWS_AS(sg::sigma_min_epsilon(h, L, law), asmc::InputError);
}
