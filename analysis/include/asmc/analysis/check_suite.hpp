// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The property suite of `asmc check` (docs/check.md): N seeded cases of a scenario run on
/// the executor (threads and MPI ranks, interruptible), every property evaluated on every
/// run, the first failing case shrunk, each property's failures and worst margin. The caller
/// simulates a case (a CaseEvaluator: apps/ loads the scenario file with the case's values)
/// and writes the outputs.
#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "asmc/analysis/properties.hpp"
#include "asmc/analysis/sampling.hpp"
#include "asmc/analysis/shrink.hpp"

namespace asmc::analysis {

struct CheckPlan {
  std::vector<ParameterSpec> parameters;  // what a case draws
  std::vector<Property> properties;       // what every run must have
  std::size_t cases = 0;
  std::uint64_t seed = 1;
  int shrink_budget = 64;   // simulations the shrinker may spend
  double t_end = 0, h = 0;  // the scenario's horizon and sampling period (for the shrinker)
};

/// The default cases of a scenario checked as it is (docs/check.md, "A simulate scenario"):
/// x1(0) and x2(0) (keys initial.x1, initial.x2) uniform in the box x(0) +- radius.
std::vector<ParameterSpec> initial_state_box(const Eigen::VectorXd& x0, double radius,
                                             const std::string& where);
/// Its default properties for a sliding-mode controller: the (2.5) reaching time when the
/// gain is the bound of (2.5) (`bound_gain`), and |sigma_i| <= zone from 3/4 of the horizon.
std::vector<Property> default_smc_properties(bool bound_gain, double zone, double t_end,
                                             const std::string& where_reach,
                                             const std::string& where_zone);

/// A case's result: {"values", "status": "ok" | "diverged", "properties": [verdict_json of
/// each property]}; a diverged run fails every property. `rho` as in evaluate().
nlohmann::json evaluate_case(const std::vector<Property>& properties, const CaseValues& values,
                             const Run& run, double rho);

/// Index of the first property that fails in a case result (-1: all hold).
int first_failure(const nlohmann::json& result);

/// Case i = evaluate(sample_case(parameters, seed, i), 0) for every case, on `threads`
/// threads and every MPI rank (exec::run_distributed: results[i], null if not done; `done`
/// reports progress). An InputError of case i is rethrown as "<where>: case i: ...".
/// Returns false when interrupted.
bool run_cases(const CheckPlan& plan, const CaseEvaluator& evaluate, int threads,
               std::vector<nlohmann::json>& results, const std::function<void(std::size_t)>& done,
               const std::string& where);

/// The first failing case (lowest index) and its shrunk form.
struct Failure {
  int case_index = -1, property = -1;
  Shrunk shrunk;
  bool found() const { return case_index >= 0; }
};
/// Finds the first failure of a complete run and shrinks it (analysis::shrink); `complete`
/// becomes false if an interrupt stopped the shrinker.
Failure shrink_first_failure(const CheckPlan& plan, const std::vector<nlohmann::json>& results,
                             int threads, const CaseEvaluator& evaluate, bool& complete);

/// Property k over the cases done: how many failed, the worst finite margin (inf if none),
/// the case it came from and the property's value there (null if none).
struct PropertySummary {
  std::size_t failures = 0;
  double worst_margin = std::numeric_limits<double>::infinity();
  nlohmann::json worst_case, worst_value;
};
PropertySummary summarize_property(std::size_t k, const std::vector<nlohmann::json>& results);

/// The suite's verdict on a property: "falsified" (a case failed), "only tested", or with an
/// interval verdict ("certified", "refuted", "" for none) and no failure, "certified" or
/// "refuted by intervals, not seen in simulation".
std::string property_verdict(std::size_t failures, const std::string& interval_verdict);

}  // namespace asmc::analysis
