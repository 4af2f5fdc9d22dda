// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/analysis/sweep.hpp"

#include <optional>

#include "asmc/analysis/run_metrics.hpp"

using nlohmann::json;

namespace asmc::analysis {

const std::vector<std::string>& sweep_metric_names() {
  static const std::vector<std::string> m = [] {
    auto v = metric_names();
    v.push_back("final_error");
    return v;
  }();
  return m;
}

json sweep_row(const Run& r, const std::vector<std::string>& metrics) {
  const auto m = r.result.diverged ? std::nullopt : compute_run_metrics(r.setup, r.result);
  json j;
  j["status"] = r.result.diverged ? "diverged" : "ok";
  j["metrics"] = json::array();
  for (const auto& name : metrics)
    j["metrics"].push_back(name == "final_error" ? finite_or_null(final_tracking_error(r))
                           : m                   ? finite_or_null(metric_value(*m, name))
                                                 : json());
  return j;
}

SweepPoints sweep_points(const std::string& method, const std::vector<ParameterSpec>& parameters,
                         std::size_t samples, std::uint64_t seed, std::size_t series) {
  const std::string most = "more than " + std::to_string(kMaxSweepRuns);
  SweepPoints out;
  if (method != "grid") {
    if (samples > kMaxSweepRuns / series) return {{}, "series", most + " runs (samples x series)"};
    out.points = latin_hypercube(parameters, samples, seed);
    return out;
  }
  std::vector<std::vector<json>> axes;
  std::size_t total = 1;
  for (const auto& p : parameters) {
    std::vector<json> axis = grid_axis(p);
    if (axis.empty() || total > kMaxSweepRuns / axis.size())  // checked: no wrap-around
      return {{}, "parameter", most + " grid points"};
    total *= axis.size();
    axes.push_back(axis);
  }
  if (total > kMaxSweepRuns / series) return {{}, "series", most + " runs (grid points x series)"};
  out.points = grid_points(axes);
  return out;
}

}  // namespace asmc::analysis
