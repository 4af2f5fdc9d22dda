// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// A triangle mesh of the singular locus at constant orientation (SPEC 5, issue 5): the
/// surface det W_raw(p, R) = 0 in a box of platform positions p, with W_raw the
/// non-normalized Plücker matrix [B_i - A_i, A_i x B_i] (a polynomial of degree 3 in p at
/// fixed R, so the locus is a cubic surface).
///
/// Meshed by CGAL's Mesh_3 (only inside src/locus_mesh_cgal.cpp) on a labeled domain:
/// label 1 where det < 0, label 2 where det > 0, inside the box; the locus is the interface
/// of the two labels (box faces are not part of it). Surface points are located by
/// bisection of the label function to `error_bound` x the box diagonal.
#include <Eigen/Dense>
#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "asmc/model/hexapod.hpp"

namespace asmc::singularity {

struct MeshSpec {
  Eigen::Vector3d lower{-0.1, -0.1, 0.3}, upper{0.1, 0.1, 0.5};  ///< position box [m]
  Eigen::Vector3d orientation = Eigen::Vector3d::Zero();         ///< phi1..phi3 [rad]
  double facet_size = 0.03;      ///< largest facet radius / box diagonal
  double facet_distance = 3e-3;  ///< largest facet-to-surface distance / box diagonal
  double error_bound = 1e-8;     ///< bisection accuracy / box diagonal
};

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  double area() const;
};

/// The interface {f < 0} | {f > 0} inside [lower, upper], meshed with Mesh_3 (any f; the
/// hexapod's is below). InputError(where + ".key") on a bad spec.
TriangleMesh mesh_sign_interface(const std::function<double(const Eigen::Vector3d&)>& f,
                                 const MeshSpec& spec, const std::string& where);

/// det W_raw of hexapod h at position p and orientation spec.orientation [m^9].
double raw_line_determinant(const Hexapod& h, const Eigen::Vector3d& p,
                            const Eigen::Vector3d& orientation);

/// The largest |det W_raw| / prod_i |row_i of W_raw| on a 9 x 9 x 9 grid of the box
/// (Hadamard's inequality: 1 for orthogonal rows, 0 for a singular matrix; scale-free).
double max_relative_raw_determinant(const Hexapod& h, const MeshSpec& spec);

/// Below this max_relative_raw_determinant, det W_raw is taken as 0 on the whole box (an
/// architecture-singular design, or an orientation at which every position is singular):
/// there is no sign interface to mesh (rounding noise alone would decide the labels, and
/// Mesh_3 would refine that noise without end).
inline constexpr double identically_singular_tolerance = 1e-10;

/// The singular locus at constant orientation inside the box; empty when det W_raw is
/// identically 0 on the box (max_relative_raw_determinant < identically_singular_tolerance:
/// callers report that case, `asmc singularity mesh` as "identically_singular").
TriangleMesh mesh_singular_locus(const Hexapod& h, const MeshSpec& spec, const std::string& where);

/// How well a meshed locus fits det W_raw = 0: whether det W_raw vanishes on the whole box
/// (max_relative_raw_determinant below identically_singular_tolerance), the det scale of the
/// box (the largest |det W_raw| on a 9^3 grid of its positions), the largest |det W_raw| at
/// the mesh's vertices and its ratio to the scale (0 for a zero scale).
struct LocusCheck {
  double max_relative_det = 0;
  bool identically_singular = false;
  double det_scale = 0, max_abs_det_at_vertices = 0, relative_residual = 0;
};
LocusCheck check_singular_locus(const Hexapod& h, const MeshSpec& spec, const TriangleMesh& mesh);

/// Writes the mesh as OFF (Object File Format: vertices then triangles).
void write_off(const TriangleMesh& m, const std::filesystem::path& file);

}  // namespace asmc::singularity
