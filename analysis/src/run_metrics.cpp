// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/analysis/run_metrics.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "asmc/common/names.hpp"

namespace asmc::analysis {
namespace {

Eigen::MatrixXd columns(const Recording& rec, const std::vector<std::string>& names) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rec.rows()), static_cast<Eigen::Index>(names.size()));
  for (std::size_t j = 0; j < names.size(); ++j)
    m.col(static_cast<Eigen::Index>(j)) = rec.column(names[j]);
  return m;
}

bool has_all(const Recording& rec, const std::vector<std::string>& names) {
  for (const auto& n : names)
    if (!rec.has(n)) return false;
  return true;
}

using Field = double PerformanceMetrics::*;
const std::map<std::string, Field>& fields() {
  static const std::map<std::string, Field> f{
      {"reaching_time", &PerformanceMetrics::reaching_time},
      {"settling_time", &PerformanceMetrics::settling_time},
      {"total_variation_per_second", &PerformanceMetrics::total_variation_per_second},
      {"high_frequency_rms", &PerformanceMetrics::high_frequency_rms},
      {"switches_per_second", &PerformanceMetrics::switches_per_second},
      {"sigma_rms", &PerformanceMetrics::sigma_rms},
      {"peak_u", &PerformanceMetrics::peak_u},
      {"energy", &PerformanceMetrics::energy},
  };
  return f;
}

}  // namespace

std::optional<RunMetrics> compute_run_metrics(const RunSetup& setup, const SimResult& r,
                                              double window_start, double settling_band) {
  const Recording& rec = r.recording;
  const int n = setup.dof;
  if (rec.rows() < 3) return std::nullopt;
  Eigen::MatrixXd error = columns(rec, setup.coordinates);
  error.rowwise() -= setup.x1_target.transpose();
  const auto sigma_names = numbered_names("sigma", n);
  RunMetrics out;
  out.has_sigma = has_all(rec, sigma_names);
  const Eigen::VectorXd t = rec.column("t");
  MetricsOptions opt;
  opt.sampling_period = setup.h;
  opt.settling_band = settling_band;
  opt.window_start = window_start;
  if (!out.has_sigma && window_start < 0) opt.window_start = 0.5 * (t(0) + t(t.size() - 1));
  out.metrics = compute_metrics(t, columns(rec, numbered_names("u", n)),
                                out.has_sigma ? columns(rec, sigma_names) : error, opt, error);
  if (!out.has_sigma) {
    out.metrics.reached = false;
    out.metrics.reaching_time = out.metrics.sigma_rms = std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& [k, f] : fields()) v.push_back(k);
    return v;
  }();
  return names;
}

double metric_value(const RunMetrics& m, const std::string& name) {
  return m.metrics.*fields().at(name);
}

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}
double number_or_nan(const nlohmann::json& v) {
  return v.is_number() ? v.get<double>() : std::nan("");
}

nlohmann::json to_json(const RunMetrics& m) {
  nlohmann::json j;
  j["sampling_period"] = m.metrics.sampling_period;
  j["cutoff_frequency"] = m.metrics.cutoff_frequency;
  j["window"] = {m.metrics.window_start, m.metrics.window_end};
  j["sliding_variable"] = m.has_sigma ? "sigma" : "tracking error (no sigma recorded)";
  for (const auto& name : metric_names()) {
    j[name] = finite_or_null(metric_value(m, name));
  }
  return j;
}

}  // namespace asmc::analysis
