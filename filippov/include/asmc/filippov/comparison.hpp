// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Filippov's construction against Utkin's on one system (docs/filippov.md, `asmc compare`):
/// the two event-driven runs compared on their common sample grid, the regularizations of
/// each width against their final states, the sliding entries into intersections, and the
/// residual chattering of a discrete relay. The command writes these as CSV and JSON.
#include <cstddef>
#include <vector>

#include "asmc/filippov/discrete_relay.hpp"
#include "asmc/filippov/event_driven.hpp"
#include "asmc/filippov/regularization.hpp"

namespace asmc::filippov {

/// The samples both runs share: the leading i < min(sizes) with F.t[i] == U.t[i] (both
/// sample the same times; after a run stops early, e.g. at a Zeno point, the grids diverge).
std::size_t common_samples(const EventDrivenResult& F, const EventDrivenResult& U);

/// The largest ||x_F - x_U|| over the common samples and its time (t0 and 0 when none).
struct RunDifference {
  double max_norm = 0, at = 0;
};
RunDifference max_difference(const EventDrivenResult& F, const EventDrivenResult& U, double t0);

/// Hysteresis and boundary-layer runs of one width and their final states' distances to the
/// Filippov and Utkin ones.
struct RegularizationRun {
  double width = 0;
  RegularizedResult hysteresis, boundary_layer;
  double hysteresis_to_filippov = 0, hysteresis_to_utkin = 0;
  double boundary_layer_to_filippov = 0, boundary_layer_to_utkin = 0;
};
std::vector<RegularizationRun> regularization_study(const DiscontinuousSystem& sys, const Vec& x0,
                                                    const std::vector<double>& widths, double t0,
                                                    double t_end, const Vec& filippov_final,
                                                    const Vec& utkin_final);

/// Sliding entries into an intersection of surfaces, and those where Filippov's set is more
/// than a point (dimension > 0).
struct IntersectionEntries {
  long entries = 0, not_a_point = 0;
};
IntersectionEntries intersection_entries(const EventDrivenResult& r);

/// The largest |h| of a discrete relay over the second half of its steps (k >= size / 2):
/// the chattering amplitude once the transient is over.
double max_abs_surface_second_half(const DiscreteRelayResult& r);

}  // namespace asmc::filippov
