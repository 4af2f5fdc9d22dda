// SPDX-License-Identifier: GPL-3.0-or-later
// The CGAL mesh of the singular locus at constant orientation (issue 5): on a locus known
// in closed form (det W_raw = c Z^3 at R = I for planar base and platform) the mesh is the
// plane Z = 0 clipped by the box; at a tilted orientation every vertex has |det| tiny
// against the box's det scale; bad specs name their key.
#include <catch2/catch.hpp>

#include <cmath>

#include "asmc/common/errors.hpp"
#include "asmc/singularity/locus_mesh.hpp"

namespace sg = asmc::singularity;

TEST_CASE("locus mesh: det W_raw = c Z^3 at R = I, the locus is the plane Z = 0",
          "[singularity][mesh]") {
  const asmc::Hexapod h(asmc::HexapodParameters{});
  // the closed form: all six legs in the plane z = 0 at Z = 0 (rank 3), and det W_raw is a
  // cubic in the position at fixed orientation, so det W_raw = c Z^3
  const double c = sg::raw_line_determinant(h, {0.1, -0.05, 0.2}, Eigen::Vector3d::Zero()) / 0.008;
  CHECK(sg::raw_line_determinant(h, {-0.2, 0.15, -0.1}, Eigen::Vector3d::Zero()) ==
        Approx(c * -1e-3).epsilon(1e-9));
  sg::MeshSpec s;
  s.lower = {-0.3, -0.2, -0.1};
  s.upper = {0.3, 0.2, 0.15};
  s.facet_size = 0.05;
  const auto m = sg::mesh_singular_locus(h, s, "test");
  REQUIRE(m.triangles.size() > 20);
  const double diag = (s.upper - s.lower).norm();
  for (const auto& v : m.vertices) {
    CHECK(std::abs(v.z()) <= 1e-6 * diag);
    CHECK(v.x() >= s.lower.x() - 1e-9);
    CHECK(v.x() <= s.upper.x() + 1e-9);
  }
  // the plane's cross-section of the box: 0.6 m x 0.4 m (boundary facets cut corners)
  CHECK(m.area() == Approx(0.24).epsilon(0.05));
}

TEST_CASE("locus mesh: a sphere, a sign interface known in closed form", "[singularity][mesh]") {
  sg::MeshSpec s;
  s.lower = {-1, -1, -1};
  s.upper = {1, 1, 1};
  s.facet_size = 0.04;
  s.facet_distance = 1e-3;
  const auto m =
      sg::mesh_sign_interface([](const Eigen::Vector3d& p) { return p.norm() - 0.7; }, s, "test");
  for (const auto& v : m.vertices) CHECK(v.norm() == Approx(0.7).margin(1e-6));
  CHECK(m.area() == Approx(4 * M_PI * 0.49).epsilon(0.02));
}

TEST_CASE("locus mesh: vertices of a tilted locus are singular poses", "[singularity][mesh]") {
  const asmc::Hexapod h(asmc::HexapodParameters{});
  sg::MeshSpec s;
  s.lower = {-0.2, -0.2, 0.25};
  s.upper = {0.2, 0.2, 0.55};
  s.orientation = {0.6573, 0.0, 0.0};
  const auto m = sg::mesh_singular_locus(h, s, "test");
  REQUIRE(m.triangles.size() > 50);
  double scale = 0;
  for (double x : {-0.2, 0.2})
    for (double y : {-0.2, 0.0, 0.2})
      for (double z : {0.25, 0.4, 0.55})
        scale = std::max(scale, std::abs(sg::raw_line_determinant(h, {x, y, z}, s.orientation)));
  for (const auto& v : m.vertices) {
    CHECK(std::abs(sg::raw_line_determinant(h, v, s.orientation)) <= 1e-6 * scale);
    // and det changes sign across the surface: a small step each way along the gradient
    auto f = [&](const Eigen::Vector3d& p) {
      return sg::raw_line_determinant(h, p, s.orientation);
    };
    Eigen::Vector3d g;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = 1e-6 * Eigen::Vector3d::Unit(k);
      g(k) = (f(v + e) - f(v - e)) / 2e-6;
    }
    const Eigen::Vector3d step = 1e-5 * g.normalized();
    const double a = f(v - step), b = f(v + step);
    CHECK(a * b <= 0);
  }
}

TEST_CASE("locus mesh: bad specs name their key", "[singularity][mesh]") {
  const asmc::Hexapod h(asmc::HexapodParameters{});
  sg::MeshSpec s;
  s.upper.x() = s.lower.x();
  CHECK_THROWS_WITH(sg::mesh_singular_locus(h, s, "f.toml: singularity.mesh"),
                    Catch::Contains("singularity.mesh.lower"));
  s = {};
  s.facet_size = 2;
  CHECK_THROWS_WITH(sg::mesh_singular_locus(h, s, "w"), Catch::Contains("w.facet_size"));
}

TEST_CASE("locus check: det W_raw = c Z^3, the det scale is |c| max|Z|^3 over the grid",
          "[singularity][mesh]") {
  const asmc::Hexapod h(asmc::HexapodParameters{});
  const double c = sg::raw_line_determinant(h, {0.1, -0.05, 0.2}, Eigen::Vector3d::Zero()) / 0.008;
  sg::MeshSpec s;
  s.lower = {-0.3, -0.2, -0.1};
  s.upper = {0.3, 0.2, 0.15};
  s.facet_size = 0.05;
  const auto m = sg::mesh_singular_locus(h, s, "test");
  const sg::LocusCheck k = sg::check_singular_locus(h, s, m);
  CHECK_FALSE(k.identically_singular);
  CHECK(k.max_relative_det >= sg::identically_singular_tolerance);
  CHECK(k.det_scale == Approx(std::abs(c) * 0.15 * 0.15 * 0.15).epsilon(1e-9));  // Z = 0.15
  // vertices within 1e-6 diag of Z = 0: |det| <= |c| (1e-6 diag)^3
  const double diag = (s.upper - s.lower).norm();
  CHECK(k.max_abs_det_at_vertices <= std::abs(c) * std::pow(1e-6 * diag, 3));
  CHECK(k.relative_residual == Approx(k.max_abs_det_at_vertices / k.det_scale));
  const sg::LocusCheck empty = sg::check_singular_locus(h, s, sg::TriangleMesh{});
  CHECK(empty.max_abs_det_at_vertices == 0.0);
  CHECK(empty.relative_residual == 0.0);
}
