// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The chattering and performance metrics of control/metrics.hpp on a recorded run
/// (docs/simulate.md, "metrics"): u = the u1..un columns, sigma = the sigma1..sigman columns
/// the controller records, error = x1 - x1*, sampling period = the scenario's h. Controllers
/// without a sliding variable (PID) get the tracking error in place of sigma and a steady
/// window of the second half of the run; their reaching time and sigma RMS are not reported.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "asmc/app/scenario.hpp"
#include "asmc/control/metrics.hpp"

namespace asmc::app {

struct RunMetrics {
  PerformanceMetrics metrics;
  bool has_sigma = false;
};

/// Empty when the run recorded fewer than 3 rows. `window_start` < 0: the default window.
std::optional<RunMetrics> compute_run_metrics(const Scenario& scenario, const SimResult& result,
                                              double window_start = -1,
                                              double settling_band = 0.02);

/// The metric names (keys of the JSON object and of the `metric` claim measure).
const std::vector<std::string>& metric_names();
/// A metric by name; NaN when not defined for the run. Throws std::out_of_range.
double metric_value(const RunMetrics& m, const std::string& name);

/// JSON object: every metric (null when undefined) plus sampling period and window.
nlohmann::json to_json(const RunMetrics& m);

}  // namespace asmc::app
