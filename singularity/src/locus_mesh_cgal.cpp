// SPDX-License-Identifier: GPL-3.0-or-later
// The singular locus at constant orientation, meshed by CGAL Mesh_3 (locus_mesh.hpp).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>

#include "asmc/common/errors.hpp"
#include "asmc/common/shortest.hpp"
#include "asmc/singularity/locus_mesh.hpp"
#include "asmc/singularity/plucker.hpp"

namespace asmc::singularity {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

void validate(const MeshSpec& s, const std::string& where) {
  if (!(s.lower.allFinite() && s.upper.allFinite() && (s.lower.array() < s.upper.array()).all()))
    throw InputError(where + ".lower", "needs lower < upper in X, Y and Z, finite");
  if (!s.orientation.allFinite()) throw InputError(where + ".orientation", "three finite angles");
  if (!(s.facet_size > 0 && s.facet_size <= 1))
    throw InputError(where + ".facet_size", "must lie in (0, 1] (fraction of the box diagonal)");
  if (!(s.facet_distance > 0 && s.facet_distance <= 1))
    throw InputError(where + ".facet_distance", "must lie in (0, 1]");
  if (!(s.error_bound > 0 && s.error_bound < 1e-2))
    throw InputError(where + ".error_bound", "must lie in (0, 1e-2)");
}

/// Mesh_3 places the vertices of the locus' facets on it, except where a facet also
/// touches a box face: such a vertex lies on the face, a little off the locus. Move every
/// vertex onto f = 0 along the gradient of f (projected onto the box faces it lies on), by
/// TOMS 748 on a bracket grown from 1e-6 of the diagonal. A vertex whose root is not inside
/// the box (at box edges and corners) is dropped with its triangles.
void project_onto_interface(const std::function<double(const Eigen::Vector3d&)>& f,
                            const MeshSpec& s, double diag, TriangleMesh& m) {
  const double h = 1e-7 * diag;
  std::vector<char> keep(m.vertices.size(), 0);
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    Eigen::Vector3d& v = m.vertices[i];
    const double f0 = f(v);
    if (f0 == 0) {
      keep[i] = 1;
      continue;
    }
    Eigen::Vector3d g;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(k);
      g(k) = (f(v + e) - f(v - e)) / (2 * h);
      if (std::abs(v(k) - s.lower(k)) <= 1e-7 * diag || std::abs(v(k) - s.upper(k)) <= 1e-7 * diag)
        g(k) = 0;  // stay on the box face
    }
    if (!(g.norm() > 0)) continue;
    const Eigen::Vector3d d = -std::copysign(1.0, f0) * g.normalized();  // towards f = 0
    auto along = [&](double t) { return f(v + t * d); };
    for (double t1 = 1e-6 * diag; t1 <= 0.1 * diag; t1 *= 2) {
      const double f1 = along(t1);
      if ((f1 < 0) == (f0 < 0)) continue;
      boost::uintmax_t iters = 100;
      const auto r = boost::math::tools::toms748_solve(
          along, 0.0, t1, f0, f1, boost::math::tools::eps_tolerance<double>(50), iters);
      const Eigen::Vector3d p = v + 0.5 * (r.first + r.second) * d;
      const double slack = 1e-7 * diag;
      if ((p.array() >= s.lower.array() - slack).all() &&
          (p.array() <= s.upper.array() + slack).all()) {
        v = p.cwiseMax(s.lower).cwiseMin(s.upper);
        keep[i] = 1;
      }
      break;
    }
  }
  std::vector<int> renumber(m.vertices.size(), -1);
  TriangleMesh out;
  for (const auto& t : m.triangles) {
    if (!keep[static_cast<std::size_t>(t[0])] || !keep[static_cast<std::size_t>(t[1])] ||
        !keep[static_cast<std::size_t>(t[2])])
      continue;
    std::array<int, 3> u{};
    for (int k = 0; k < 3; ++k) {
      int& r = renumber[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])];
      if (r < 0) {
        r = static_cast<int>(out.vertices.size());
        out.vertices.push_back(
            m.vertices[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])]);
      }
      u[static_cast<std::size_t>(k)] = r;
    }
    out.triangles.push_back(u);
  }
  m = std::move(out);
}

}  // namespace

double TriangleMesh::area() const {
  double a = 0;
  for (const auto& t : triangles)
    a += 0.5 * (vertices[static_cast<std::size_t>(t[1])] - vertices[static_cast<std::size_t>(t[0])])
                   .cross(vertices[static_cast<std::size_t>(t[2])] -
                          vertices[static_cast<std::size_t>(t[0])])
                   .norm();
  return a;
}

TriangleMesh mesh_sign_interface(const std::function<double(const Eigen::Vector3d&)>& f,
                                 const MeshSpec& s, const std::string& where) {
  validate(s, where);
  const double diag = (s.upper - s.lower).norm();
  // labels inside the box: 1 where f < 0, 2 where f >= 0 (0, outside, is the null label)
  auto label = [&f, &s](const K::Point_3& p) -> int {
    const Eigen::Vector3d x(p.x(), p.y(), p.z());
    if ((x.array() < s.lower.array()).any() || (x.array() > s.upper.array()).any()) return 0;
    return f(x) < 0 ? 1 : 2;
  };
  const K::Iso_cuboid_3 box(K::Point_3(s.lower.x(), s.lower.y(), s.lower.z()),
                            K::Point_3(s.upper.x(), s.upper.y(), s.upper.z()));
  CGAL::Random rng(7);  // deterministic
  const Domain domain(std::function<int(const K::Point_3&)>(label), box, s.error_bound,
                      std::function<bool(int)>(CGAL::Null_subdomain_index()), &rng);
  namespace p = CGAL::parameters;
  const Criteria criteria(p::facet_angle = 25, p::facet_size = s.facet_size * diag,
                          p::facet_distance = s.facet_distance * diag,
                          p::cell_radius_edge_ratio = 3, p::cell_size = 0.25 * diag);
  const C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, p::no_perturb(), p::no_exude());

  TriangleMesh m;
  std::map<Tr::Vertex_handle, int> index;
  for (auto it = c3t3.facets_in_complex_begin(); it != c3t3.facets_in_complex_end(); ++it) {
    const auto patch = c3t3.surface_patch_index(*it);
    if (std::min(patch.first, patch.second) != 1 || std::max(patch.first, patch.second) != 2)
      continue;  // a box face (label 0 on one side), not the locus
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const auto v = it->first->vertex((it->second + k + 1) & 3);
      const auto [pos, added] = index.emplace(v, static_cast<int>(m.vertices.size()));
      if (added) {
        const auto& q = v->point().point();
        m.vertices.emplace_back(CGAL::to_double(q.x()), CGAL::to_double(q.y()),
                                CGAL::to_double(q.z()));
      }
      tri[static_cast<std::size_t>(k)] = pos->second;
    }
    m.triangles.push_back(tri);
  }
  project_onto_interface(f, s, diag, m);
  return m;
}

double raw_line_determinant(const Hexapod& h, const Eigen::Vector3d& p,
                            const Eigen::Vector3d& orientation) {
  VecN<double> q(6);
  q << p, orientation;
  return leg_line_matrix<double>(h, q, LineForm::Raw, 1.0).partialPivLu().determinant();
}

namespace {

/// visit(p) at the positions of a 9 x 9 x 9 grid of the box.
template <class Visit>
void for_each_grid_position(const MeshSpec& s, Visit&& visit) {
  for (int a = 0; a < 9; ++a)
    for (int b = 0; b < 9; ++b)
      for (int c = 0; c < 9; ++c) {
        const Eigen::Vector3d t(a / 8.0, b / 8.0, c / 8.0);
        visit(Eigen::Vector3d(s.lower + t.cwiseProduct(s.upper - s.lower)));
      }
}

}  // namespace

double max_relative_raw_determinant(const Hexapod& h, const MeshSpec& s) {
  double r = 0;
  for_each_grid_position(s, [&](const Eigen::Vector3d& p) {
    VecN<double> q(6);
    q << p, s.orientation;
    const Mat6<double> W = leg_line_matrix<double>(h, q, LineForm::Raw, 1.0);
    const double hadamard = W.rowwise().norm().prod();
    if (hadamard > 0) r = std::max(r, std::abs(W.partialPivLu().determinant()) / hadamard);
  });
  return r;
}

TriangleMesh mesh_singular_locus(const Hexapod& h, const MeshSpec& s, const std::string& where) {
  validate(s, where);
  if (max_relative_raw_determinant(h, s) < identically_singular_tolerance) return {};
  return mesh_sign_interface(
      [&](const Eigen::Vector3d& p) { return raw_line_determinant(h, p, s.orientation); }, s,
      where);
}

LocusCheck check_singular_locus(const Hexapod& h, const MeshSpec& s, const TriangleMesh& mesh) {
  LocusCheck c;
  c.max_relative_det = max_relative_raw_determinant(h, s);
  c.identically_singular = c.max_relative_det < identically_singular_tolerance;
  for_each_grid_position(s, [&](const Eigen::Vector3d& p) {
    c.det_scale = std::max(c.det_scale, std::abs(raw_line_determinant(h, p, s.orientation)));
  });
  for (const auto& v : mesh.vertices)
    c.max_abs_det_at_vertices =
        std::max(c.max_abs_det_at_vertices, std::abs(raw_line_determinant(h, v, s.orientation)));
  c.relative_residual = c.det_scale > 0 ? c.max_abs_det_at_vertices / c.det_scale : 0.0;
  return c;
}

void write_off(const TriangleMesh& m, const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << "OFF\n" << m.vertices.size() << " " << m.triangles.size() << " 0\n";
  for (const auto& v : m.vertices)
    out << shortest(v.x()) << " " << shortest(v.y()) << " " << shortest(v.z()) << "\n";
  for (const auto& t : m.triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
}

}  // namespace asmc::singularity
