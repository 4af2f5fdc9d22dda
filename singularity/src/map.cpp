// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/singularity/map.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "asmc/common/errors.hpp"
#include "asmc/exec/worker_pool.hpp"

namespace asmc::singularity {

const std::vector<std::string>& hexapod_coordinates() {
  static const std::vector<std::string> names{"X", "Y", "Z", "phi1", "phi2", "phi3"};
  return names;
}

int map_block_rows(const MapSpec& s) {
  const int by_count = (s.points[1] + 63) / 64;
  return std::max(1, std::min(by_count, 4096 / s.points[0]));
}

std::size_t map_blocks(const MapSpec& s) {
  const int rows = map_block_rows(s);
  return static_cast<std::size_t>((s.points[1] + rows - 1) / rows);
}

std::pair<int, int> map_block_range(const MapSpec& s, std::size_t b) {
  const int rows = map_block_rows(s);
  const int begin = static_cast<int>(b) * rows;
  return {begin, std::min(begin + rows, s.points[1])};
}

namespace {
/// Most poses of one map (docs/singularity.md): their results are held in memory.
constexpr double kMaxMapPoints = 1.6e7;
}  // namespace

void validate_map(const MapSpec& s, const std::string& where) {
  if (s.pose.size() != 6 || !s.pose.allFinite())
    throw InputError(where + ".pose", "six finite numbers expected");
  for (std::size_t k = 0; k < 2; ++k) {
    if (s.axes[k] < 0 || s.axes[k] > 5)
      throw InputError(where + ".axes", "coordinates are X, Y, Z, phi1, phi2, phi3");
    if (!(std::isfinite(s.lower[k]) && std::isfinite(s.upper[k]) && s.lower[k] < s.upper[k]))
      throw InputError(where + (k == 0 ? ".u_range" : ".v_range"), "needs lower < upper, finite");
    if (s.points[k] < 2 || s.points[k] > 20000)
      throw InputError(where + ".points", "2 to 20000 grid points per axis");
  }
  if (static_cast<double>(s.points[0]) * s.points[1] > kMaxMapPoints)
    throw InputError(where + ".points",
                     "more than 1.6e7 poses in one map (memory: about 170 bytes a pose)");
  if (s.axes[0] == s.axes[1]) throw InputError(where + ".axes", "two different coordinates");
  if (s.threads < 1 || s.threads > 256) throw InputError(where + ".threads", "1 to 256");
  if (!(s.rank_tolerance > 0 && s.rank_tolerance < 1))
    throw InputError(where + ".rank_tolerance", "must lie in (0, 1)");
}

double map_coordinate(const MapSpec& s, int axis, int index) {
  const auto a = static_cast<std::size_t>(axis);
  return s.lower[a] + (s.upper[a] - s.lower[a]) * index / (s.points[a] - 1);
}

std::vector<MapPoint> compute_map_rows(const Hexapod& h, double length, const MapSpec& s,
                                       int row_begin, int row_end, FastWorkspace* kernel) {
  const int nu = s.points[0];
  std::vector<MapPoint> out;
  out.reserve(static_cast<std::size_t>(nu) * static_cast<std::size_t>(row_end - row_begin));
  // constant-orientation slices: R once for the whole block
  const bool fixed_orientation = s.axes[0] < 3 && s.axes[1] < 3;
  const Eigen::Matrix3d R = h.rotation(s.pose);
  // hexapod_joint_positions' R P once: B = R P + p at each pose, the same doubles
  const Eigen::Matrix<double, 3, 6> rotated = R * h.platform_joints();
  const double fixed_rate_map_det =
      hexapod_rate_map_determinant<double>(h.orientation(), s.pose.tail<3>());
  auto analyse = [&](const VecN<double>& q, FastWorkspace& ws) {
    if (!fixed_orientation) return analyse_fast(h, q, length, ws);
    Eigen::Matrix<double, 3, 6> B = rotated;
    B.colwise() += Eigen::Vector3d(q.head<3>());
    FastAnalysis a = analyse_fast_lines(
        line_matrix_of_joints<double>(h.base_joints(), B, LineForm::UnitConsistent, length), ws);
    a.rate_map_det = fixed_rate_map_det;
    return a;
  };
  VecN<double> q = s.pose;
  FastWorkspace ws;
  for (int j = row_begin; j < row_end; ++j) {
    const double v = map_coordinate(s, 1, j);
    for (int i = 0; i < nu; ++i) {
      const double u = map_coordinate(s, 0, i);
      q(s.axes[0]) = u;
      q(s.axes[1]) = v;
      const FastAnalysis a = analyse(q, ws);
      MapPoint p;
      p.u = u;
      p.v = v;
      p.det = a.det;
      p.sigma_min = a.sigma_min;
      p.condition =
          a.sigma_min > 0 ? a.sigma_max / a.sigma_min : std::numeric_limits<double>::infinity();
      p.rate_map_det = a.rate_map_det;
      p.rank = a.sigma_min > s.rank_tolerance * a.sigma_max ? 6 : 5;
      out.push_back(p);
    }
  }
  if (kernel) {
    kernel->fallbacks += ws.fallbacks;
    kernel->qr_solves += ws.qr_solves;
  }
  return out;
}

std::vector<std::array<double, 2>> sign_change_cells(const std::vector<MapPoint>& points, int nu,
                                                     int nv, double MapPoint::*field) {
  std::vector<std::array<double, 2>> cells;
  auto value = [&](std::size_t k) { return points[k].*field; };
  for_each_sign_change_cell(
      nu, nv, [&](std::size_t k) { return value(k) < 0; },
      [&](std::size_t k) { return value(k) == 0; },
      [&](int i, int j) {
        const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(nu) +
                              static_cast<std::size_t>(i);
        cells.push_back({0.5 * (points[k].u + points[k + 1].u),
                         0.5 * (points[k].v + points[k + static_cast<std::size_t>(nu)].v)});
      });
  return cells;
}

MapResult compute_map(const Hexapod& h, double geometry_length, const MapSpec& s,
                      const std::string& where, const std::function<void(double)>& progress) {
  validate_map(s, where);
  MapResult r;
  r.length = s.length > 0 ? s.length : geometry_length;
  const int nu = s.points[0], nv = s.points[1];
  r.points.resize(static_cast<std::size_t>(nu) * static_cast<std::size_t>(nv));
  // rows from exec's pool; with a progress callback the calling thread only reports,
  // otherwise it works too
  exec::WorkerPool pool(progress ? s.threads : s.threads - 1);
  const auto row = [&](std::size_t j) {
    const int jj = static_cast<int>(j);
    const auto points = compute_map_rows(h, r.length, s, jj, jj + 1);
    std::copy(points.begin(), points.end(),
              r.points.begin() + static_cast<std::ptrdiff_t>(jj) * nu);
  };
  if (progress)
    pool.run(
        static_cast<std::size_t>(nv), row,
        [&](std::size_t done) { progress(static_cast<double>(done) / nv); },
        std::chrono::milliseconds(100));
  else
    pool.run(static_cast<std::size_t>(nv), row);
  r.locus = sign_change_cells(r.points, nu, nv, &MapPoint::det);
  return r;
}

}  // namespace asmc::singularity
