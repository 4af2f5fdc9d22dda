// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Singularity maps over 2-D slices of the pose space (SPEC 5): two coordinates of
/// q = (X, Y, Z, phi1, phi2, phi3) vary on a grid, the other four stay at `pose`.
/// Constant-orientation slices (X-Y at a given Z, or any pair of X, Y, Z) and orientation
/// slices at a fixed position (any pair of phi1..phi3) are the same call.
///
/// Threaded over grid rows; every point is written to its own slot, so the result is the
/// same whatever the thread count.
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "asmc/singularity/analyser.hpp"

namespace asmc::singularity {

struct MapSpec {
  VecN<double> pose = VecN<double>::Zero(6);  ///< the fixed coordinates
  std::array<int, 2> axes{0, 1};              ///< indices (0..5) of the varying coordinates
  std::array<double, 2> lower{-0.1, -0.1}, upper{0.1, 0.1};
  std::array<int, 2> points{101, 101};  ///< grid points per axis (>= 2)
  double length = 0;                    ///< L [m] (<= 0: the geometry's)
  double rank_tolerance = 1e-9;
  int threads = 1;
};

struct MapPoint {
  double u = 0, v = 0;  ///< the two varying coordinates
  double det = 0, sigma_min = 0, condition = 0, rate_map_det = 0;
  int rank = 6;
};

struct MapResult {
  std::vector<MapPoint> points;  ///< row-major: index = j * points[0] + i (u fastest)
  /// Grid cells whose corners change the sign of det W: the singular locus (cell centres).
  std::vector<std::array<double, 2>> locus;
  double length = 0;
};

/// Throws InputError(where + ".key") when `spec` is not a valid map.
void validate_map(const MapSpec& spec, const std::string& where);

/// Grid coordinate `index` (0 .. points[axis] - 1) of varying coordinate `axis` (0: u, 1: v).
double map_coordinate(const MapSpec& spec, int axis, int index);

/// Grid rows [row_begin, row_end) of the map (one thread; spec validated), row-major: the
/// work unit a driver hands to threads or processes (apps/ splits rows over MPI ranks).
/// `kernel` (optional) accumulates the kernel's fallback counters over the rows.
std::vector<MapPoint> compute_map_rows(const Hexapod& h, double length, const MapSpec& spec,
                                       int row_begin, int row_end, FastWorkspace* kernel = nullptr);

/// The names of the hexapod coordinates q = (X, Y, Z, phi1, phi2, phi3), MapSpec::axes'
/// indices.
const std::vector<std::string>& hexapod_coordinates();

/// The map cut into blocks of whole grid rows, a layout that depends on the grid only (so a
/// result gathered block by block is the same for any thread or process count): about 64
/// blocks of map_block_rows rows, at most ~4096 poses each; block b holds the rows
/// [first, second) of map_block_range.
int map_block_rows(const MapSpec& spec);
std::size_t map_blocks(const MapSpec& spec);
std::pair<int, int> map_block_range(const MapSpec& spec, std::size_t block);

/// The locus rule on a row-major nu x nv grid: visit(i, j) for every cell (i, j) whose four
/// corners do not all share `negative(k)` (k = j nu + i, the grid index), or whose lower-left
/// corner has `zero(k)`. Shared by sign_change_cells and drivers holding only the signs.
template <class Negative, class Zero, class Visit>
void for_each_sign_change_cell(int nu, int nv, Negative&& negative, Zero&& zero, Visit&& visit) {
  const auto row = static_cast<std::size_t>(nu);
  for (int j = 0; j + 1 < nv; ++j)
    for (int i = 0; i + 1 < nu; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * row + static_cast<std::size_t>(i);
      const bool sa = negative(k);
      if (sa != negative(k + 1) || sa != negative(k + row) || sa != negative(k + row + 1) ||
          zero(k))
        visit(i, j);
    }
}

/// Grid cells (of a row-major nu x nv grid) whose four corners do not share the sign of
/// `field` (or where it is 0 at the lower-left corner), as cell centres: det for the
/// mechanism locus, rate_map_det for the orientation-coordinate locus.
std::vector<std::array<double, 2>> sign_change_cells(const std::vector<MapPoint>& points, int nu,
                                                     int nv, double MapPoint::*field);

/// Validates spec (InputError(where + ".key")) and computes the map. `progress` (may be
/// empty) is called from the calling thread with the fraction done.
MapResult compute_map(const Hexapod& h, double geometry_length, const MapSpec& spec,
                      const std::string& where, const std::function<void(double)>& progress = {});

}  // namespace asmc::singularity
