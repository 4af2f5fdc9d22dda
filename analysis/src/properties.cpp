// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/analysis/properties.hpp"

#include <cmath>
#include <functional>
#include <limits>

#include "asmc/analysis/run_metrics.hpp"
#include "asmc/common/errors.hpp"

using nlohmann::json;

namespace asmc::analysis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::nan("");

/// Columns named `stem` or stem + digits (k, k1, k2; x1_hat1, ...).
std::vector<std::size_t> numbered_columns(const Recording& rec, const std::string& stem) {
  std::vector<std::size_t> out;
  for (std::size_t j : recorded_columns(rec, stem)) {
    const std::string rest = rec.columns()[j].substr(stem.size());
    if (rest.find_first_not_of("0123456789") == std::string::npos) out.push_back(j);
  }
  return out;
}

Eigen::MatrixXd columns_matrix(const Recording& rec, const std::vector<std::size_t>& cols) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rec.rows()), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t i = 0; i < rec.rows(); ++i)
    for (std::size_t k = 0; k < cols.size(); ++k)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = rec.at(i, cols[k]);
  return m;
}

/// The observer's x1_hat1..x1_hat<dof> columns (first of each name); empty if absent.
std::vector<std::size_t> observer_columns(const Recording& rec, int dof) {
  std::vector<std::size_t> out;
  for (int k = 1; k <= dof; ++k) {
    const std::string name = "x1_hat" + std::to_string(k);
    if (!rec.has(name)) return {};
    out.push_back(rec.index(name));
  }
  return out;
}

/// Max of f(row) over rows with t >= t0, and the first such t with f > limit (NaN if none).
std::pair<double, double> max_after(const Recording& rec, double t0, double limit,
                                    const std::function<double(std::size_t)>& f) {
  double m = -kInf, first = kNaN;
  for (std::size_t i = 0; i < rec.rows(); ++i) {
    if (rec.at(i, 0) < t0) continue;
    const double v = f(i);
    m = std::max(m, v);
    if (v > limit && std::isnan(first)) first = rec.at(i, 0);
  }
  return {m, first};
}

Verdict upper_limit(double value, double limit, double witness, const std::string& detail) {
  Verdict v;
  v.value = value;
  v.limit = limit;
  v.margin = limit - value;
  v.holds = std::isnan(value) || value <= limit;  // an undefined measure is untested
  v.witness = v.holds ? kNaN : witness;
  v.detail = std::isnan(value) ? detail + " (undefined for this run: untested)" : detail;
  return v;
}

/// What evaluate's kinds share: the run's recording and its sigma and u columns.
struct RunColumns {
  const Run& run;
  const Recording& rec;
  std::vector<std::size_t> sigma, u;
  explicit RunColumns(const Run& r)
      : run(r),
        rec(r.result.recording),
        sigma(recorded_columns(rec, "sigma")),
        u(recorded_columns(rec, "u")) {}

  /// The run's metrics; with sigma_tolerance > 0, at the property's own reaching tolerance.
  std::optional<RunMetrics> metrics(double sigma_tolerance, double window_start) const {
    if (sigma_tolerance <= 0) return compute_run_metrics(run.setup, run.result, window_start);
    MetricsOptions o;  // control/metrics.hpp with the property's reaching tolerance
    o.sampling_period = run.setup.h;
    o.sigma_tolerance = sigma_tolerance;
    RunMetrics out;
    out.has_sigma = true;
    out.metrics =
        compute_metrics(rec.column("t"), columns_matrix(rec, u), columns_matrix(rec, sigma), o);
    return out;
  }
};

Verdict reaching_time_verdict(const Property& p, const RunColumns& c, double rho) {
  double s0 = 0;
  for (auto j : c.sigma) s0 += c.rec.at(0, j) * c.rec.at(0, j);
  s0 = std::sqrt(s0);
  const double limit = p.bound_2_5 ? p.factor * s0 / rho : p.max;
  const PerformanceMetrics m = c.metrics(std::max(1e-12, p.tolerance * s0), -1)->metrics;
  if (m.reached)
    return upper_limit(m.reaching_time, limit, limit * 1.02,
                       "first t with ||sigma|| <= " + number_text(p.tolerance) + " ||sigma(0)||");
  const double t_final = c.run.result.t_final;
  Verdict v;
  v.limit = limit;
  v.value = t_final;
  v.margin = limit - t_final;
  v.holds = t_final <= limit;  // not reached within a horizon shorter than the bound: untested
  v.witness = v.holds ? kNaN : limit * 1.02;
  v.detail = v.holds ? "not reached by t_end < bound (untested)" : "not reached by t_end";
  return v;
}

/// sigma_zone, observer_error, max_du_dt: the largest of a per-row quantity after t0.
Verdict window_max_verdict(const Property& p, const RunColumns& c) {
  const Recording& rec = c.rec;
  const int n = c.run.setup.dof;
  const double t_final = c.run.result.t_final;
  std::function<double(std::size_t)> f;
  double t0 = p.t_from;
  std::string detail;
  std::vector<std::size_t> hat;
  if (p.type == "sigma_zone") {
    t0 = p.by;
    f = [&](std::size_t i) {
      double m = 0;
      for (auto j : c.sigma) m = std::max(m, std::abs(rec.at(i, j)));
      return m;
    };
    detail = "max |sigma_i| for t >= " + number_text(p.by);
  } else if (p.type == "observer_error") {
    hat = observer_columns(rec, n);
    t0 = std::isfinite(p.by) ? p.by : t_final;
    f = [&](std::size_t i) {
      double m = 0;
      for (int k = 0; k < n; ++k)
        m = std::max(m, std::abs(rec.at(i, hat[static_cast<std::size_t>(k)]) - rec.at(i, 1 + k)));
      return m;
    };
    detail = "max |x1_hat_i - x1_i| for t >= " + number_text(t0);
  } else {
    f = [&](std::size_t i) {
      if (i == 0) return 0.0;
      const double dt = rec.at(i, 0) - rec.at(i - 1, 0);
      double m = 0;
      for (auto j : c.u) m = std::max(m, std::abs(rec.at(i, j) - rec.at(i - 1, j)) / dt);
      return m;
    };
    detail = "max |u_i(t_j) - u_i(t_j-1)| / (t_j - t_j-1) for t >= " + number_text(t0);
  }
  if (t_final < t0) {
    Verdict v;
    v.limit = p.max;
    v.detail = "horizon ends before t = " + number_text(t0) + " (untested)";
    return v;
  }
  const auto [m, first] = max_after(rec, t0, p.max, f);
  return upper_limit(m, p.max, first, detail);
}

Verdict max_abs_u_verdict(const Property& p, const RunColumns& c) {
  const double peak = peak_abs_u(c.run, p.t_from, kInf);
  const auto [m, first] = max_after(c.rec, p.t_from, p.max, [&](std::size_t i) {
    double a = 0;
    for (auto j : c.u) a = std::max(a, std::abs(c.rec.at(i, j)));
    return a;
  });
  (void)m;
  return upper_limit(peak, p.max, first, "max |u_i| for t >= " + number_text(p.t_from));
}

Verdict gain_range_verdict(const Property& p, const RunColumns& c) {
  const auto cols = numbered_columns(c.rec, p.column);
  double lo = kInf, hi = -kInf, first = kNaN;
  for (std::size_t i = 0; i < c.rec.rows(); ++i)
    for (auto j : cols) {
      const double k = c.rec.at(i, j);
      lo = std::min(lo, k);
      hi = std::max(hi, k);
      if ((k < p.lower || k > p.upper) && std::isnan(first)) first = c.rec.at(i, 0);
    }
  Verdict v;
  v.limit = p.upper;
  v.margin = std::min(lo - p.lower, p.upper - hi);
  v.value = lo - p.lower < p.upper - hi ? lo : hi;
  v.holds = v.margin >= 0;
  v.witness = first;
  v.detail = p.column + " in [" + number_text(lo) + ", " + number_text(hi) + "], required [" +
             number_text(p.lower) + ", " + number_text(p.upper) + "]";
  return v;
}

}  // namespace

/// Which recorded columns a property needs; InputError naming the property otherwise.
void validate(const Property& p, const Recording& rec, int dof, double rho) {
  auto need = [&](const std::vector<std::size_t>& cols, const std::string& what) {
    if (cols.empty())
      throw InputError(p.where + ".type", "the scenario's run records no " + what + " columns");
  };
  if (p.type == "reaching_time" || p.type == "sigma_zone" || p.type == "chattering")
    need(recorded_columns(rec, "sigma"), "sigma");
  if (p.type == "gain_range") need(numbered_columns(rec, p.column), "'" + p.column + "'");
  if (p.type == "observer_error") {
    if (observer_columns(rec, dof).empty())
      throw InputError(p.where + ".type", "the scenario's controller records no observer (x1_hat)");
  }
  if (p.bound_2_5 && !(rho > 0))
    throw InputError(p.where + ".bound", "(2.5) needs the scenario's controller.rho > 0");
}

const std::vector<std::string>& property_types() {
  static const std::vector<std::string> t{"reaching_time", "sigma_zone", "max_abs_u",
                                          "max_du_dt",     "gain_range", "observer_error",
                                          "final_error",   "chattering"};
  return t;
}

const std::vector<std::string>& chattering_metrics() {
  static const std::vector<std::string> m{"total_variation_per_second", "high_frequency_rms",
                                          "switches_per_second", "sigma_rms"};
  return m;
}

Verdict evaluate(const Property& p, const Run& run, double rho) {
  const RunColumns c(run);
  if (p.type == "reaching_time") return reaching_time_verdict(p, c, rho);
  if (p.type == "sigma_zone" || p.type == "max_du_dt" || p.type == "observer_error")
    return window_max_verdict(p, c);
  if (p.type == "max_abs_u") return max_abs_u_verdict(p, c);
  if (p.type == "gain_range") return gain_range_verdict(p, c);
  if (p.type == "final_error")
    return upper_limit(final_tracking_error(run), p.max, kNaN, "||x1(t_end) - x1*||");
  const auto m = c.metrics(-1, p.t_from);  // chattering
  if (!m) return upper_limit(kNaN, p.max, kNaN, "fewer than 3 recorded rows");
  return upper_limit(metric_value(*m, p.metric), p.max, kNaN,
                     p.metric + " over [" + number_text(m->metrics.window_start) + ", t_end]");
}

json verdict_json(const Verdict& v) {
  return {{"value", finite_or_null(v.value)},     {"limit", finite_or_null(v.limit)},
          {"margin", finite_or_null(v.margin)},   {"holds", v.holds},
          {"witness", finite_or_null(v.witness)}, {"detail", v.detail}};
}

}  // namespace asmc::analysis
