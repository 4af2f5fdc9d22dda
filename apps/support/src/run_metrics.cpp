// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/run_metrics.hpp"

namespace asmc::app {

analysis::RunSetup run_setup(const Scenario& sc) {
  return {sc.plant->dof(), sc.plant->coordinate_names(), sc.x0, sc.x1_target, sc.settings.h};
}

std::optional<RunMetrics> compute_run_metrics(const Scenario& sc, const SimResult& r,
                                              double window_start, double settling_band) {
  return analysis::compute_run_metrics(run_setup(sc), r, window_start, settling_band);
}

}  // namespace asmc::app
