// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The metrics of analysis/run_metrics.hpp on a scenario's run (docs/simulate.md, "metrics"),
/// and what the analysis reads of a scenario (analysis/run.hpp's RunSetup).
#include <optional>

#include "asmc/analysis/run_metrics.hpp"
#include "asmc/app/scenario.hpp"

namespace asmc::app {

using analysis::metric_names;
using analysis::metric_value;
using analysis::RunMetrics;
using analysis::to_json;

/// The scenario's dof, coordinate names, x(0), x1* and h.
analysis::RunSetup run_setup(const Scenario& scenario);

/// analysis::compute_run_metrics on the run of `scenario`.
std::optional<RunMetrics> compute_run_metrics(const Scenario& scenario, const SimResult& result,
                                              double window_start = -1,
                                              double settling_band = 0.02);

}  // namespace asmc::app
