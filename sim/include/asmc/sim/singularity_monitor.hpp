// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The singularity monitor of a hexapod run (SPEC 2, 5; issue 5): the distance to a
/// mechanism singularity along the recorded path, and the instants where it crosses chosen
/// thresholds (near-singularity events).
///
/// The monitor reads the recorded pose columns X, Y, Z, phi1, phi2, phi3 of a run and adds,
/// for every recorded row, the analyser's
///   W_sigma_min    smallest singular value of the unit-consistent line matrix W,
///   W_condition    s_max / s_min of W (docs/singularity.md: what it means in these units),
///   W_det          det W,
///   E_det          det E(phi) of the orientation coordinates (0: coordinate singularity),
///   near_singular  how many thresholds sigma_min is below (0 = none),
///   path_deviation (when `path_target` is set) the distance of the pose from the straight
///                  segment from the first recorded pose to path_target, in the metric
///                  ||(dp, L dphi)|| [m] (a rotation counted as the displacement of a point
///                  at distance L): how far the platform leaves the path it should follow.
/// An event is a crossing of one threshold by sigma_min between two recorded rows: its time
/// is the linear interpolation of sigma_min between them (so events are resolved to the
/// record interval h * record_every), `entering` says whether sigma_min fell below it.
/// A run starting below a threshold has an entering event at its first row.
#include <string>
#include <vector>

#include "asmc/model/hexapod.hpp"
#include "asmc/sim/recorder.hpp"
#include "asmc/sim/simulate.hpp"

namespace asmc {

struct SingularityMonitorSpec {
  Hexapod hexapod;
  double length = 0;               ///< characteristic length L [m] of W (> 0)
  std::vector<double> thresholds;  ///< sigma_min levels, each in (0, inf)
  Eigen::VectorXd path_target;     ///< end of the path (x1*); empty: no path_deviation
};

struct SingularityEvent {
  double t = 0;          ///< time of the crossing [s]
  double sigma_min = 0;  ///< sigma_min at t (= the threshold, except at the first row)
  double threshold = 0;  ///< the threshold crossed
  bool entering = true;  ///< sigma_min fell below the threshold (false: rose above it)
};

/// What the monitor found along the run.
struct SingularityTrace {
  std::vector<SingularityEvent> events;  ///< in time order
  double sigma_min = 0;                  ///< smallest sigma_min over the recorded rows
  double t_sigma_min = 0;                ///< when
  double condition_max = 0;              ///< largest condition number
};

/// The column names the monitor adds (path_deviation only with a path target).
std::vector<std::string> singularity_columns(const SingularityMonitorSpec& spec);

/// Distance of q from the segment [a, b] in the metric ||(dp, L dphi)|| [m].
double path_deviation(const VecN<double>& q, const VecN<double>& a, const VecN<double>& b,
                      double length);

/// Adds the monitor's columns to `rec` (which must record X, Y, Z, phi1, phi2, phi3 and t).
/// Throws std::invalid_argument when a pose column is missing or a column already exists.
void annotate_singularity(const SingularityMonitorSpec& spec, Recording& rec);

/// Events and extremes from a recording annotated by annotate_singularity.
SingularityTrace trace_singularity(const Recording& rec, const std::vector<double>& thresholds);

/// simulate() followed by annotate_singularity on its recording.
SimResult simulate_monitored(const SimProblem& problem, const SimSettings& settings,
                             const SingularityMonitorSpec& spec);

}  // namespace asmc
