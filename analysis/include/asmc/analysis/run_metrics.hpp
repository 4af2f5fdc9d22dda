// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The chattering and performance metrics of control/metrics.hpp on a recorded run
/// (docs/simulate.md, "metrics"): u = the u1..un columns, sigma = the sigma1..sigman columns
/// the controller records, error = x1 - x1*, sampling period = the setup's h. Controllers
/// without a sliding variable (PID) get the tracking error in place of sigma and a steady
/// window of the second half of the run; their reaching time and sigma RMS are not reported.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "asmc/analysis/run.hpp"
#include "asmc/control/metrics.hpp"

namespace asmc::analysis {

struct RunMetrics {
  PerformanceMetrics metrics;
  bool has_sigma = false;
};

/// Empty when the run recorded fewer than 3 rows. `window_start` < 0: the default window.
std::optional<RunMetrics> compute_run_metrics(const RunSetup& setup, const SimResult& result,
                                              double window_start = -1,
                                              double settling_band = 0.02);

/// The metric names (keys of the JSON object and of the `metric` claim measure).
const std::vector<std::string>& metric_names();
/// A metric by name; NaN when not defined for the run. Throws std::out_of_range.
double metric_value(const RunMetrics& m, const std::string& name);

/// Finite doubles as JSON numbers, NaN and infinities as null (and back).
nlohmann::json finite_or_null(double v);
double number_or_nan(const nlohmann::json& v);

/// JSON object: every metric (null when undefined) plus sampling period and window.
nlohmann::json to_json(const RunMetrics& m);

}  // namespace asmc::analysis
