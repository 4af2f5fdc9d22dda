// SPDX-License-Identifier: GPL-3.0-or-later
// The map's fast kernel (Gram matrix + Eigen's SelfAdjointEigenSolver, JacobiSVD below
// fast_gram_ratio) against the full analysis (JacobiSVD of W), on well-conditioned and
// near-singular poses.
#include <Eigen/LU>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "asmc/singularity/analyser.hpp"
#include "asmc/singularity/map.hpp"
#include "asmc_test/rc.hpp"

namespace {

using asmc::Hexapod;
using asmc::HexapodParameters;
using asmc::VecN;
namespace sg = asmc::singularity;
constexpr double pi = std::numbers::pi;

VecN<double> pose(const Eigen::VectorXd& d) {
  VecN<double> q(6);
  q << d(0), d(1), 0.4036 + d(2), d(3), d(4), d(5);
  return q;
}

/// Relative difference |a - b| / |b|.
double rel(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

/// The fast kernel at q (workspace ws) against JacobiSVD: |sigma_min - ref| <= tol sigma_min +
/// abs_tol sigma_max; returns sigma_min / sigma_max.
double check_against_svd(const Hexapod& h, const VecN<double>& q, double L, sg::FastWorkspace& ws,
                         double tol, double abs_tol = 0) {
  const auto fast = sg::analyse_fast(h, q, L, ws);
  const auto full = sg::analyse_pose(h, q, L);
  RC_ASSERT(std::abs(fast.sigma_min - full.sigma_min) <=
            tol * full.sigma_min + abs_tol * full.singular_values(0));
  RC_ASSERT(rel(fast.sigma_max, full.singular_values(0)) <= tol);
  RC_ASSERT(rel(fast.det, full.det) <= 1e-12);
  RC_ASSERT(fast.rate_map_det == full.rate_map_det);
  return full.sigma_min / full.singular_values(0);
}

}  // namespace

TEST_CASE("SPEC 5: fast kernel agrees with JacobiSVD to 1e-9 on well-conditioned poses",
          "[singularity][fast]") {
  const HexapodParameters p;
  const Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  rc::prop("a map row from a random pose along a random direction", [&] {
    const Eigen::VectorXd d = *asmc_test::vector_in(6, -0.1, 0.1);
    const Eigen::VectorXd step = *asmc_test::vector_in(6, -0.01, 0.01);
    sg::FastWorkspace ws;
    for (int k = 0; k < 20; ++k) {
      const double ratio = check_against_svd(h, pose(d + k * step), L, ws, 1e-9);
      RC_PRE(ratio > 10 * sg::fast_gram_ratio);  // well-conditioned poses only
    }
    RC_ASSERT(ws.fallbacks == 0);  // the Gram branch answered
  });
}

TEST_CASE("SPEC 5: fast kernel near a singular pose: JacobiSVD below fast_gram_ratio",
          "[singularity][fast]") {
  HexapodParameters p;
  p.geometry = asmc::make_semi_regular_hexapod({}, "gen");
  const Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  // a row towards the Fichter singularity (yaw pi/2): sigma_min / sigma_max from ~0.1 to 1e-12
  rc::prop("a row ending at a singular pose", [&] {
    const Eigen::VectorXd d = *asmc_test::vector_in(6, -0.02, 0.02);
    const double end = *asmc_test::in_range(0, 1e-10);
    sg::FastWorkspace ws;
    double last = 1;
    long below = 0;
    for (int k = 0; k <= 12; ++k) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(6);
      e(2) = d(2);
      e(5) = pi / 2 - end - std::pow(10.0, -k) * (1 + d(5));
      // relative 1e-9 while sigma_min / sigma_max >= 1e-6 (the Gram branch down to
      // fast_gram_ratio, JacobiSVD below), then JacobiSVD's own accuracy, ~eps sigma_max
      last = check_against_svd(h, pose(e), L, ws, 1e-9, 1e-13);
      below += last < sg::fast_gram_ratio;
    }
    RC_ASSERT(last < 1e-9);
    RC_ASSERT(below >= 6);
    RC_ASSERT(ws.fallbacks >= below);  // every pose below the switch went to JacobiSVD
  });
}

TEST_CASE("SPEC 5: map points equal the cold kernel of each pose", "[singularity][fast]") {
  const HexapodParameters p;
  const Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  for (const std::array<int, 2>& axes : {std::array<int, 2>{0, 1}, std::array<int, 2>{3, 5}}) {
    sg::MapSpec s;
    s.pose = pose(Eigen::VectorXd::Zero(6));
    s.axes = axes;
    s.lower = {-0.2, -0.2};
    s.upper = {0.2, 0.2};
    s.points = {15, 11};
    const auto m = sg::compute_map(h, L, s, "map");
    for (const auto& pt : m.points) {
      VecN<double> q = s.pose;
      q(axes[0]) = pt.u;
      q(axes[1]) = pt.v;
      const auto cold = sg::analyse_fast(h, q, L);
      CHECK(rel(pt.sigma_min, cold.sigma_min) <= 1e-9);
      CHECK(rel(pt.det, cold.det) <= 1e-12);
      CHECK(pt.rate_map_det == cold.rate_map_det);
    }
  }
}

namespace {

/// lu_determinant(W) and Eigen's PartialPivLU determinant: the same bits (or both NaN).
bool same_determinant(const sg::Mat6<double>& W) {
  const double mine = sg::lu_determinant(W), eigen = W.partialPivLu().determinant();
  return (std::isnan(mine) && std::isnan(eigen)) ||
         std::bit_cast<std::uint64_t>(mine) == std::bit_cast<std::uint64_t>(eigen);
}

}  // namespace

TEST_CASE("SPEC 5: the kernel's LU determinant is Eigen's PartialPivLU determinant bit for bit",
          "[singularity][fast]") {
  rc::prop("random entries, scaled", [] {
    const Eigen::VectorXd e = *asmc_test::vector_in(36, -1, 1);
    const double scale = std::pow(10.0, *rc::gen::inRange(-6, 7));
    RC_ASSERT(same_determinant(scale * Eigen::Map<const sg::Mat6<double>>(e.data())));
  });
  rc::prop("small integers: equal pivots, zero pivots, singular matrices", [] {
    const auto e = *rc::gen::container<std::vector<int>>(36, rc::gen::inRange(-2, 3));
    sg::Mat6<double> W;
    for (int k = 0; k < 36; ++k) W(k % 6, k / 6) = e[static_cast<std::size_t>(k)];
    RC_ASSERT(same_determinant(W));
  });
  // the map's line matrices: an X-Y slice of the telescope hexapod through its home pose
  const HexapodParameters p;
  const Hexapod h(p);
  const double L = p.geometry.characteristic_length();
  long differ = 0;
  VecN<double> q = pose(Eigen::VectorXd::Zero(6));
  q(5) = 0.35;
  for (int j = 0; j < 60; ++j)
    for (int i = 0; i < 60; ++i) {
      q(0) = -0.3 + 0.6 * i / 59;
      q(1) = -0.3 + 0.6 * j / 59;
      differ +=
          !same_determinant(sg::leg_line_matrix<double>(h, q, sg::LineForm::UnitConsistent, L));
    }
  CHECK(differ == 0);
  CHECK(sg::lu_determinant(sg::Mat6<double>::Identity()) == 1);
  CHECK(sg::lu_determinant(sg::Mat6<double>::Ones()) == 0);
}
