// SPDX-License-Identifier: GPL-3.0-or-later
// Filippov against Utkin on one system (asmc/filippov/comparison.hpp).
#include "asmc/filippov/comparison.hpp"

#include <algorithm>
#include <cmath>

namespace asmc::filippov {

std::size_t common_samples(const EventDrivenResult& F, const EventDrivenResult& U) {
  const std::size_t ns = std::min(F.t.size(), U.t.size());
  std::size_t i = 0;
  while (i < ns && F.t[i] == U.t[i]) ++i;
  return i;
}

RunDifference max_difference(const EventDrivenResult& F, const EventDrivenResult& U, double t0) {
  RunDifference d{0.0, t0};
  const std::size_t n = common_samples(F, U);
  for (std::size_t i = 0; i < n; ++i) {
    const double norm = (F.x[i] - U.x[i]).norm();
    if (norm > d.max_norm) d = {norm, F.t[i]};
  }
  return d;
}

std::vector<RegularizationRun> regularization_study(const DiscontinuousSystem& sys, const Vec& x0,
                                                    const std::vector<double>& widths, double t0,
                                                    double t_end, const Vec& filippov_final,
                                                    const Vec& utkin_final) {
  std::vector<RegularizationRun> runs;
  for (const double w : widths) {
    RegularizationRun r;
    r.width = w;
    r.hysteresis = integrate_hysteresis(sys, x0, w, t0, t_end);
    r.boundary_layer = integrate_boundary_layer(sys, x0, w, t0, t_end);
    r.hysteresis_to_filippov = (r.hysteresis.x_final - filippov_final).norm();
    r.hysteresis_to_utkin = (r.hysteresis.x_final - utkin_final).norm();
    r.boundary_layer_to_filippov = (r.boundary_layer.x_final - filippov_final).norm();
    r.boundary_layer_to_utkin = (r.boundary_layer.x_final - utkin_final).norm();
    runs.push_back(std::move(r));
  }
  return runs;
}

IntersectionEntries intersection_entries(const EventDrivenResult& r) {
  IntersectionEntries n;
  for (const auto& e : r.events)
    if (e.filippov_set) {
      ++n.entries;
      if (e.filippov_set->dimension > 0) ++n.not_a_point;
    }
  return n;
}

double max_abs_surface_second_half(const DiscreteRelayResult& r) {
  double tail = 0;
  for (std::size_t k = 0; k < r.t.size(); ++k)
    if (2 * k >= r.t.size()) tail = std::max(tail, std::abs(r.surface[k]));
  return tail;
}

}  // namespace asmc::filippov
