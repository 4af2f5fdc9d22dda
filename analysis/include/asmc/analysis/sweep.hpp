// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The computation of `asmc sweep` (docs/sweep.md): the points of a grid or a Latin
/// hypercube over the parameters, every point run once per series, and a row of metrics per
/// run (run_metrics.hpp's metrics and the final tracking error).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "asmc/analysis/run.hpp"
#include "asmc/analysis/sampling.hpp"

namespace asmc::analysis {

/// Most runs of one sweep (grid points or samples, times series): documented in docs/sweep.md.
constexpr std::size_t kMaxSweepRuns = 1000000;

/// The metrics of a sweep: run_metrics.hpp's, plus "final_error".
const std::vector<std::string>& sweep_metric_names();

/// One run's row: {"status": "ok" | "diverged", "metrics": [one value per name of
/// `metrics`, null where undefined]}; a diverged run has only its final error.
nlohmann::json sweep_row(const Run& run, const std::vector<std::string>& metrics);

/// The points of a sweep, the same for each of `series` series: the grid of the
/// parameters' axes (method "grid", first parameter slowest) or `samples` points of a
/// seeded Latin hypercube ("lhs"). More than kMaxSweepRuns points, or runs, leave `points`
/// empty and name the key to blame ("parameter" or "series") and why.
struct SweepPoints {
  std::vector<CaseValues> points;
  std::string error_key, error;
};
SweepPoints sweep_points(const std::string& method, const std::vector<ParameterSpec>& parameters,
                         std::size_t samples, std::uint64_t seed, std::size_t series);

}  // namespace asmc::analysis
