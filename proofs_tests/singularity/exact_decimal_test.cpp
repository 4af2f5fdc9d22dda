// SPDX-License-Identifier: GPL-3.0-or-later
// Exact mode reads decimal and scientific text exactly in base 10 (issue 18: "0.31" was
// read as 1/4, GMP taking the leading zero of "031/100" as octal; "0.8" failed).
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "asmc/common/errors.hpp"
#include "asmc/model/hexapod.hpp"
#include "asmc/model/hexapod_geometry.hpp"
#include "asmc/singularity/grassmann_exact.hpp"
#include "asmc/singularity/plucker.hpp"
#include "asmc_test/rc.hpp"

namespace {

namespace sg = asmc::singularity;

/// m * 10^-5 as text, in one of four spellings: 0.31000, 31000e-5, 3.1000E-1, +0.31e0 style.
std::string decimal_text(std::int64_t m, int style) {
  const bool neg = m < 0;
  std::string d = std::to_string(neg ? -m : m);
  const std::string sign = neg ? "-" : (style == 3 ? "+" : "");
  if (style == 1) return sign + d + "e-5";
  while (d.size() < 6) d = "0" + d;  // at least one digit before the point
  const std::string whole = d.substr(0, d.size() - 5), frac = d.substr(d.size() - 5);
  if (style == 2) return sign + whole + "." + frac + "E+0";
  if (style == 3) return sign + whole + frac + "0e-6";
  return sign + whole + "." + frac;
}

/// The numeric mode's raw line matrix at the pose: the same templates as the exact mode
/// (quaternion_rotation, hexapod_joint_positions, raw_line_matrix_of_joints) in double.
Eigen::Matrix<double, 6, 6> numeric_lines(const asmc::HexapodGeometry& g, const Eigen::Vector3d& p,
                                          const Eigen::Vector4d& q) {
  return sg::raw_line_matrix_of_joints<double>(
      g.base,
      asmc::hexapod_joint_positions<double>(asmc::quaternion_rotation<double>(q), p, g.platform));
}

/// The telescope geometry with every coordinate rounded to a multiple of 2^-10 m: few
/// enough bits that every product of the raw line matrix is a double.
asmc::HexapodGeometry dyadic_telescope() {
  asmc::HexapodGeometry g = asmc::HexapodGeometry::telescope();
  auto round = [](double x) { return std::round(x * 1024) / 1024; };
  g.base = g.base.unaryExpr(round);
  g.platform = g.platform.unaryExpr(round);
  return g;
}

}  // namespace

TEST_CASE("(C.2) exact mode: decimal and scientific text are the same rational",
          "[appC][singularity][exact]") {
  // four lines of the plane z = 0.31, its height spelled six ways: coplanar (3d) only when
  // every spelling is exactly 31/100 (the octal misreading made 0.31 -> 1/4, 0.310 -> 1/5)
  const std::vector<sg::RationalSegment> plane{{{"0", "0", "0.31"}, {"1", "0", "0.310"}},
                                               {{"0", "1", "31e-2"}, {"1", "3", "3.1E-1"}},
                                               {{"2", "0", "31/100"}, {"0", "5", "0.0031e+2"}},
                                               {{"0.5", "0.25", ".31"}, {"-1", "2", "310e-3"}}};
  const auto r = sg::classify_lines_exact(plane);
  REQUIRE(r.circuits.size() == 1u);
  CHECK(r.circuits[0].label == "3d");
  // digits 8 and 9 after a leading zero (not octal digits) are ordinary decimals
  const std::vector<sg::RationalSegment> star{{{"0.8", "0.09", "0.89"}, {"1.8", "0.09", "0.89"}},
                                              {{"0.8", "0.09", "0.89"}, {"0.8", "3", "0.89"}},
                                              {{"0.8", "0.09", "0.89"}, {"0.8", "0.09", "7"}},
                                              {{"0.8", "0.09", "0.89"}, {"8e-1", "9e-2", "89e-2"}}};
  CHECK_THROWS_AS(sg::classify_lines_exact(star), asmc::InputError);  // a coincident pair
  const std::vector<sg::RationalSegment> star4{{{"0.8", "0.09", "0.89"}, {"1.8", "0.09", "0.89"}},
                                               {{"0.8", "0.09", "0.89"}, {"0.8", "3", "0.89"}},
                                               {{"0.8", "0.09", "0.89"}, {"0.8", "0.09", "7"}},
                                               {{"8e-1", "9e-2", "89e-2"}, {"2", "1", "1"}}};
  const auto s = sg::classify_lines_exact(star4);
  REQUIRE(s.circuits.size() == 1u);
  CHECK(s.circuits[0].label == "3c");  // four lines through (0.8, 0.09, 0.89)
}

TEST_CASE("(C.2) exact mode refuses malformed and oversized numbers",
          "[appC][singularity][exact]") {
  for (const std::string bad : {"", ".", "e5", "1e", "1e+", "0x10", "1.2.3", "1e-401", "1/0",
                                "1/000", "--1", "1 ", "0.3_1"}) {
    INFO(bad);
    const std::vector<sg::RationalSegment> one{{{bad, "0", "0"}, {"1", "1", "1"}}};
    CHECK_THROWS_AS(sg::classify_lines_exact(one), asmc::InputError);
  }
}

TEST_CASE("(C.2) random decimal poses: exact and numeric modes agree on rank and det sign",
          "[appC][singularity][exact]") {
  const asmc::HexapodGeometry g = asmc::HexapodGeometry::telescope();
  rc::prop("well-conditioned poses near home, yaw up to 90 degrees", [&] {
    std::array<std::int64_t, 6> m{};
    const std::array<std::int64_t, 6> lo{-5000, -5000, 35360, -5000, -5000, -100000},
        hi{5000, 5000, 45360, 5000, 5000, 100000};  // x y z [1e-5 m], quaternion x y z / w
    for (std::size_t i = 0; i < 6; ++i) m[i] = *rc::gen::inRange(lo[i], hi[i] + 1);
    const int style = *rc::gen::inRange(0, 4);
    sg::RationalPose pose;
    for (std::size_t i = 0; i < 3; ++i) pose.position[i] = decimal_text(m[i], style);
    pose.quaternion = {"1", decimal_text(m[3], style), decimal_text(m[4], style),
                       decimal_text(m[5], style)};
    const Eigen::Vector3d p(std::stod(pose.position[0]), std::stod(pose.position[1]),
                            std::stod(pose.position[2]));
    const Eigen::Vector4d q(1.0, std::stod(pose.quaternion[1]), std::stod(pose.quaternion[2]),
                            std::stod(pose.quaternion[3]));
    const auto W = numeric_lines(g, p, q);
    const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(W);
    const auto sv = svd.singularValues();
    RC_PRE(sv(5) > 1e-6 * sv(0));  // well conditioned: the double sign is right
    const double det = W.fullPivLu().determinant();
    const auto e = sg::classify_pose_exact(g, pose);
    RC_ASSERT(e.grassmann.rank == 6);
    RC_ASSERT(e.det_sign == (det > 0 ? 1 : -1));
    RC_ASSERT(e.null_twists.empty());
    // the exact rows, rounded, are the double rows up to the rounding of the decimal text
    // and of the double arithmetic (a few ulps of each row's size)
    for (int i = 0; i < 6; ++i)
      RC_ASSERT((e.raw_lines.row(i) - W.row(i)).cwiseAbs().maxCoeff() <=
                1e-13 * W.row(i).cwiseAbs().maxCoeff());
  });
}

TEST_CASE("(4.6) dyadic poses: the exact rows equal the double template's rows bit for bit",
          "[eq4.6][appC][singularity][exact]") {
  // Rotations of the quaternions (1,0,0,0), (1,1,0,0), (1,1,1,1) (signs and order drawn) times
  // an integer 1..5: R has entries k/|q|^2 exactly representable (|q|^2 = 1, 2, 4 times a
  // square), positions are multiples of 2^-10 m. Every entry of the raw line matrix is then a
  // double, so exact and double instantiations of the same templates must agree exactly; at the
  // poses where the exact determinant is not 0 and the double matrix is well conditioned,
  // the det signs agree; where it is 0 (e.g. the 90-degree yaw singularity of the telescope
  // hexapod, docs/singularity.md), the double matrix is numerically singular.
  const asmc::HexapodGeometry g = dyadic_telescope();
  rc::prop("exact rows = double rows; classification agrees", [&] {
    const int pattern = *rc::gen::inRange(0, 3), scale = *rc::gen::inRange(1, 6);
    std::array<int, 4> q{scale, pattern >= 1 ? scale : 0, pattern == 2 ? scale : 0,
                         pattern == 2 ? scale : 0};
    for (auto& c : q) c *= *rc::gen::element(-1, 1);
    const auto perm = *rc::gen::inRange(0, 24);
    std::array<int, 4> order{0, 1, 2, 3};
    for (int k = 0; k < perm; ++k) std::next_permutation(order.begin(), order.end());
    Eigen::Vector4d qd;
    sg::RationalPose pose;
    for (std::size_t k = 0; k < 4; ++k) {
      qd(static_cast<Eigen::Index>(k)) = q[static_cast<std::size_t>(order[k])];
      pose.quaternion[k] = std::to_string(q[static_cast<std::size_t>(order[k])]);
    }
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) {
      const int lo = k == 2 ? 300 : -100, hi = k == 2 ? 500 : 100;  // [mm / 1.024]
      const int m = *rc::gen::inRange(lo, hi);
      p(k) = m / 1024.0;
      pose.position[static_cast<std::size_t>(k)] = std::to_string(m) + "/1024";
    }
    const auto W = numeric_lines(g, p, qd);
    const auto e = sg::classify_pose_exact(g, pose);
    RC_ASSERT(e.raw_lines == W);
    const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(W);
    const auto sv = svd.singularValues();
    if (e.det_sign == 0) {
      RC_ASSERT(sv(5) <= 1e-12 * sv(0));
      RC_ASSERT(!e.null_twists.empty());
    } else if (sv(5) > 1e-6 * sv(0)) {
      RC_ASSERT(e.det_sign == (W.fullPivLu().determinant() > 0 ? 1 : -1));
      RC_ASSERT(e.grassmann.rank == 6);
    }
  });
}
