// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/singularity/map.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "asmc/common/errors.hpp"

namespace asmc::singularity {

MapResult compute_map(const Hexapod& h, double geometry_length, const MapSpec& s,
                      const std::string& where, const std::function<void(double)>& progress) {
  if (s.pose.size() != 6 || !s.pose.allFinite())
    throw InputError(where + ".pose", "six finite numbers expected");
  for (int k = 0; k < 2; ++k) {
    if (s.axes[static_cast<std::size_t>(k)] < 0 || s.axes[static_cast<std::size_t>(k)] > 5)
      throw InputError(where + ".axes", "coordinates are X, Y, Z, phi1, phi2, phi3");
    const double lo = s.lower[static_cast<std::size_t>(k)],
                 hi = s.upper[static_cast<std::size_t>(k)];
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi))
      throw InputError(where + (k == 0 ? ".range_u" : ".range_v"), "needs lower < upper, finite");
    if (s.points[static_cast<std::size_t>(k)] < 2 || s.points[static_cast<std::size_t>(k)] > 20000)
      throw InputError(where + ".points", "2 to 20000 grid points per axis");
  }
  if (s.axes[0] == s.axes[1]) throw InputError(where + ".axes", "two different coordinates");
  if (s.threads < 1 || s.threads > 256) throw InputError(where + ".threads", "1 to 256");
  if (!(s.rank_tolerance > 0 && s.rank_tolerance < 1))
    throw InputError(where + ".rank_tolerance", "must lie in (0, 1)");

  MapResult r;
  r.length = s.length > 0 ? s.length : geometry_length;
  const int nu = s.points[0], nv = s.points[1];
  r.points.resize(static_cast<std::size_t>(nu) * static_cast<std::size_t>(nv));
  std::atomic<int> next_row{0}, rows_done{0};
  // constant-orientation slices: R b_i once for the whole map
  const bool fixed_orientation = s.axes[0] < 3 && s.axes[1] < 3;
  const Eigen::Matrix<double, 3, 6> RB = h.rotation(s.pose) * h.platform_joints();
  const double fixed_rate_map_det =
      hexapod_rate_map_determinant<double>(h.orientation(), s.pose.tail<3>());
  auto analyse = [&](const VecN<double>& q, FastWorkspace& ws) {
    if (!fixed_orientation) return analyse_fast(h, q, r.length, ws);
    Eigen::Matrix<double, 3, 6> B = RB;
    B.colwise() += q.head<3>();
    FastAnalysis a = analyse_fast_lines(
        line_matrix_of_joints<double>(h.base_joints(), B, LineForm::UnitConsistent, r.length), ws);
    a.rate_map_det = fixed_rate_map_det;
    return a;
  };
  auto worker = [&] {
    VecN<double> q = s.pose;
    for (int j; (j = next_row.fetch_add(1)) < nv;) {
      const double v = s.lower[1] + (s.upper[1] - s.lower[1]) * j / (nv - 1);
      FastWorkspace ws;  // warm starts along the row only: the same result for any threads
      for (int i = 0; i < nu; ++i) {
        const double u = s.lower[0] + (s.upper[0] - s.lower[0]) * i / (nu - 1);
        q(s.axes[0]) = u;
        q(s.axes[1]) = v;
        const FastAnalysis a = analyse(q, ws);
        MapPoint& p = r.points[static_cast<std::size_t>(j) * nu + i];
        p.u = u;
        p.v = v;
        p.det = a.det;
        p.sigma_min = a.sigma_min;
        p.condition =
            a.sigma_min > 0 ? a.sigma_max / a.sigma_min : std::numeric_limits<double>::infinity();
        p.rate_map_det = a.rate_map_det;
        p.rank = a.sigma_min > s.rank_tolerance * a.sigma_max ? 6 : 5;
      }
      rows_done.fetch_add(1);
    }
  };
  std::vector<std::thread> pool;
  // with a progress callback the calling thread only reports; otherwise it works too
  const int spawned = progress ? s.threads : s.threads - 1;
  for (int t = 0; t < spawned; ++t) pool.emplace_back(worker);
  if (progress) {
    while (rows_done.load() < nv) {
      progress(static_cast<double>(rows_done.load()) / nv);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  } else {
    worker();
  }
  for (auto& t : pool) t.join();
  if (progress) progress(1.0);

  for (int j = 0; j + 1 < nv; ++j)
    for (int i = 0; i + 1 < nu; ++i) {
      const auto& a = r.points[static_cast<std::size_t>(j) * nu + i];
      const auto& b = r.points[static_cast<std::size_t>(j) * nu + i + 1];
      const auto& c = r.points[static_cast<std::size_t>(j + 1) * nu + i];
      const auto& d = r.points[static_cast<std::size_t>(j + 1) * nu + i + 1];
      const bool sa = a.det < 0;
      if (sa != (b.det < 0) || sa != (c.det < 0) || sa != (d.det < 0) || a.det == 0)
        r.locus.push_back({0.5 * (a.u + b.u), 0.5 * (a.v + c.v)});
    }
  return r;
}

}  // namespace asmc::singularity
