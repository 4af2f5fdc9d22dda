// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/analysis/check_suite.hpp"

#include "asmc/analysis/run_metrics.hpp"
#include "asmc/analysis/run_units.hpp"

using nlohmann::json;

namespace asmc::analysis {

std::vector<ParameterSpec> initial_state_box(const Eigen::VectorXd& x0, double radius,
                                             const std::string& where) {
  const Eigen::Index n = x0.size() / 2;
  std::vector<ParameterSpec> out;
  for (const char* key : {"initial.x1", "initial.x2"}) {
    ParameterSpec p;
    p.key = key;
    p.distribution = "uniform";
    p.vector = true;
    const Eigen::VectorXd x = std::string(key) == "initial.x1" ? x0.head(n) : x0.tail(n);
    p.low = x.array() - radius;
    p.high = x.array() + radius;
    p.where = where;
    out.push_back(p);
  }
  return out;
}

std::vector<Property> default_smc_properties(bool bound_gain, double zone, double t_end,
                                             const std::string& where_reach,
                                             const std::string& where_zone) {
  std::vector<Property> out;
  if (bound_gain) {
    Property reach;
    reach.name = reach.type = "reaching_time";
    reach.where = where_reach;
    reach.bound_2_5 = true;
    out.push_back(reach);
  }
  Property z;
  z.name = z.type = "sigma_zone";
  z.where = where_zone;
  z.max = zone;
  z.by = 0.75 * t_end;
  out.push_back(z);
  return out;
}

json evaluate_case(const std::vector<Property>& properties, const CaseValues& values,
                   const Run& run, double rho) {
  json j;
  j["values"] = values;
  j["status"] = run.result.diverged ? "diverged" : "ok";
  j["properties"] = json::array();
  for (const auto& p : properties) {
    Verdict v;
    if (run.result.diverged) {
      v.holds = false;
      v.detail = "run diverged: " + run.result.message;
    } else {
      v = evaluate(p, run, rho);
    }
    j["properties"].push_back(verdict_json(v));
  }
  return j;
}

int first_failure(const json& result) {
  for (std::size_t k = 0; k < result["properties"].size(); ++k)
    if (!result["properties"][k]["holds"].get<bool>()) return static_cast<int>(k);
  return -1;
}

bool run_cases(const CheckPlan& plan, const CaseEvaluator& evaluate, int threads,
               std::vector<json>& results, const std::function<void(std::size_t)>& done,
               const std::string& where) {
  return run_units(
      plan.cases,
      [&](std::size_t i) { return evaluate(sample_case(plan.parameters, plan.seed, i), 0); },
      threads, results, done, where, "case");
}

Failure shrink_first_failure(const CheckPlan& plan, const std::vector<json>& results, int threads,
                             const CaseEvaluator& evaluate, bool& complete) {
  Failure f;
  for (std::size_t i = 0; complete && i < results.size() && f.case_index < 0; ++i)
    if (const int k = first_failure(results[i]); k >= 0) {
      f.case_index = static_cast<int>(i);
      f.property = k;
    }
  if (!f.found()) return f;
  const json& r = results[static_cast<std::size_t>(f.case_index)];
  const ShrinkSettings settings{
      plan.shrink_budget, plan.t_end, plan.h,
      plan.properties[static_cast<std::size_t>(f.property)].horizon_shrinkable(), threads};
  f.shrunk =
      shrink(plan.parameters, r["values"].get<CaseValues>(), r, f.property, settings, evaluate);
  complete = !f.shrunk.interrupted;
  return f;
}

PropertySummary summarize_property(std::size_t k, const std::vector<json>& results) {
  PropertySummary s;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].is_null()) continue;
    const json& v = results[i]["properties"][k];
    if (!v["holds"].get<bool>()) ++s.failures;
    const double m = number_or_nan(v["margin"]);
    if (std::isfinite(m) && m < s.worst_margin) {
      s.worst_margin = m;
      s.worst_case = i;
      s.worst_value = v["value"];
    }
  }
  return s;
}

std::string property_verdict(std::size_t failures, const std::string& interval_verdict) {
  if (failures > 0) return "falsified";
  if (interval_verdict == "certified") return "certified";
  if (interval_verdict == "refuted") return "refuted by intervals, not seen in simulation";
  return "only tested";
}

}  // namespace asmc::analysis
