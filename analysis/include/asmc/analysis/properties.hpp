// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The trajectory properties of `asmc check` (docs/check.md, "Properties"): each kind is a
/// predicate on a recorded run with a margin (how far the run is from violating it) and a
/// witness (the first time it fails), evaluated on the run's columns.
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "asmc/analysis/run.hpp"
#include "asmc/analysis/sampling.hpp"

namespace asmc::analysis {

/// The kinds: reaching_time, sigma_zone, max_abs_u, max_du_dt, gain_range, observer_error,
/// final_error, chattering.
const std::vector<std::string>& property_types();
/// The metrics a `chattering` property may bound (run_metrics.hpp's names).
const std::vector<std::string>& chattering_metrics();

/// One property of a suite. Which fields a kind reads (docs/check.md):
/// reaching_time: max or bound_2_5 (factor ||sigma(0)|| / rho, (2.5)), tolerance;
/// sigma_zone: max (the zone), by; observer_error: max, by (default t_end);
/// gain_range: column, lower, upper; chattering: metric, max, t_from (< 0: default window);
/// max_abs_u, max_du_dt: max, t_from; final_error: max.
struct Property {
  std::string name, type;
  std::string where;  // "suite.toml: property[i]", for messages
  double max = std::nan("");
  double lower = std::nan(""), upper = std::nan("");
  double factor = 1, tolerance = 1e-2, by = std::nan(""), t_from = 0;
  bool bound_2_5 = false;
  std::string column, metric;
  /// Whether a shorter horizon keeps the property's meaning (not for t_end-bound ones).
  bool horizon_shrinkable() const {
    if (type == "final_error" || type == "chattering") return false;
    if (type == "observer_error") return std::isfinite(by);
    return true;
  }
};

/// A property on one run: the measured value, its limit, the margin (>= 0 when it holds),
/// the first time it fails (NaN if it holds) and how the value was computed. An undefined
/// value (NaN) holds: untested.
struct Verdict {
  double value = std::nan(""), limit = std::nan(""), margin = std::nan(""), witness = std::nan("");
  bool holds = true;
  std::string detail;
};

/// Whether the run records what property `p` needs (sigma, the gain column, the observer)
/// and, for (2.5), rho > 0; InputError naming the property's key otherwise.
void validate(const Property& p, const Recording& rec, int dof, double rho);

/// Property `p` on `run`; `rho` is the controller's rho ((2.5) bound; NaN without one).
Verdict evaluate(const Property& p, const Run& run, double rho);

/// {"value", "limit", "margin", "holds", "witness", "detail"}, non-finite numbers as null.
nlohmann::json verdict_json(const Verdict& v);

}  // namespace asmc::analysis
