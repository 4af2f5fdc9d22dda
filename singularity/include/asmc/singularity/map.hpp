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
#include <functional>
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

/// Validates spec (InputError(where + ".key")) and computes the map. `progress` (may be
/// empty) is called from the calling thread with the fraction done.
MapResult compute_map(const Hexapod& h, double geometry_length, const MapSpec& spec,
                      const std::string& where, const std::function<void(double)>& progress = {});

}  // namespace asmc::singularity
