// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/analysis/measures.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "asmc/analysis/run_metrics.hpp"
#include "asmc/common/errors.hpp"

namespace asmc::analysis {
namespace {

using Measure = std::function<MeasureValue(const Parameters&, const NamedRuns&)>;

const Run& run_of(const Parameters& c, const NamedRuns& runs, const std::string& key = "run") {
  const std::string name = c.string(key);
  const auto it = runs.find(name);
  if (it == runs.end()) c.fail(key, "no run named '" + name + "' in this study");
  return *it->second;
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

/// Rows with t in [t0, t1].
std::pair<std::size_t, std::size_t> window(const Recording& rec, double t0, double t1) {
  const auto t = rec.column("t");
  std::size_t a = 0, b = rec.rows();
  while (a < rec.rows() && t(static_cast<Eigen::Index>(a)) < t0) ++a;
  while (b > a && t(static_cast<Eigen::Index>(b - 1)) > t1) --b;
  return {a, b};
}

std::vector<std::size_t> columns_with_prefix(const Recording& rec, const std::string& prefix) {
  std::vector<std::size_t> out;
  for (std::size_t j = 0; j < rec.columns().size(); ++j)
    if (rec.columns()[j].rfind(prefix, 0) == 0) out.push_back(j);
  return out;
}

/// First time after which `ok(row)` holds for every later row (inf if never).
double first_time_forever(const Recording& rec, const std::function<bool(std::size_t)>& ok) {
  double t_settle = std::numeric_limits<double>::infinity();
  for (std::size_t i = rec.rows(); i-- > 0;) {
    if (!ok(i)) break;
    t_settle = rec.at(i, 0);
  }
  return t_settle;
}

/// control/metrics.hpp on a run: steady window from `t_from` (default: reaching time +
/// 0.1 s), settling band `tolerance` (default 0.02) of the initial error norm.
RunMetrics metrics_of(const Run& r, const Parameters& c) {
  const double t0 = c.has("t_from") ? c.nonnegative("t_from", 0.0) : -1.0;
  const auto m = compute_run_metrics(r.setup, r.result, t0, c.positive("tolerance", 0.02));
  if (!m) c.fail("run", "the run recorded fewer than 3 rows: no metrics");
  return *m;
}

std::string window_text(const RunMetrics& m) {
  return "window [" + fmt(m.metrics.window_start) + ", " + fmt(m.metrics.window_end) + "] s";
}

double metric_of(const Run& r, const Parameters& c, const std::string& name) {
  return metric_value(metrics_of(r, c), name);
}

std::string metric_key(const Parameters& c) {
  const std::string name = c.string("metric");
  const auto& names = metric_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    c.fail("metric", "unknown metric '" + name + "' (one of: " + list + ")");
  }
  return name;
}

MeasureValue metric(const Parameters& c, const NamedRuns& runs) {
  const std::string name = metric_key(c);
  const RunMetrics m = metrics_of(run_of(c, runs), c);
  return {metric_value(m, name), name + " of control/metrics.hpp, " + window_text(m)};
}

MeasureValue ratio_metric(const Parameters& c, const NamedRuns& runs) {
  const std::string name = metric_key(c);
  const double a = metric_of(run_of(c, runs, "other"), c, name),
               b = metric_of(run_of(c, runs), c, name);
  return {a / b, name + " of " + c.string("other") + " " + fmt(a) + " / of " + c.string("run") +
                     " " + fmt(b)};
}

MeasureValue settling_time(const Parameters& c, const NamedRuns& runs) {
  const double tol = c.positive("tolerance", 0.02);
  return {metric_of(run_of(c, runs), c, "settling_time"),
          "first t after which ||x1 - x1*|| <= " + fmt(tol) + " x ||x1(0) - x1*||"};
}

MeasureValue ratio_settling_time(const Parameters& c, const NamedRuns& runs) {
  const double tol = c.positive("tolerance", 0.02);
  const double a = metric_of(run_of(c, runs, "other"), c, "settling_time"),
               b = metric_of(run_of(c, runs), c, "settling_time");
  return {a / b, "settling time (" + fmt(tol) + " of initial error norm) of " + c.string("other") +
                     " " + fmt(a) + " s / of " + c.string("run") + " " + fmt(b) + " s"};
}

double final_error_of(const Run& r) {
  const int n = r.setup.dof;
  return (r.result.x_final.head(n) - r.setup.x1_target).norm();
}

MeasureValue ratio_final_error(const Parameters& c, const NamedRuns& runs) {
  const double a = final_error_of(run_of(c, runs, "other")), b = final_error_of(run_of(c, runs));
  return {a / b, "||x1 - x1*|| at the end: " + c.string("other") + " " + fmt(a) + " / " +
                     c.string("run") + " " + fmt(b)};
}

MeasureValue sliding_time(const Parameters& c, const NamedRuns& runs) {
  const Run& r = run_of(c, runs);
  const double tol = c.positive("tolerance", 1e-2);
  const Recording& rec = r.result.recording;
  const auto cols = columns_with_prefix(rec, "sigma");
  if (cols.empty()) c.fail("run", "the run records no sigma columns");
  const double t = first_time_forever(rec, [&](std::size_t i) {
    for (auto j : cols)
      if (std::abs(rec.at(i, j)) > tol) return false;
    return true;
  });
  return {t, "first t after which every |sigma_i| <= " + fmt(tol)};
}

MeasureValue final_error(const Parameters& c, const NamedRuns& runs) {
  return {final_error_of(run_of(c, runs)), "||x1(t_end) - x1*||"};
}

double peak_u(const Run& r, double t0, double t1) {
  const Recording& rec = r.result.recording;
  const auto [a, b] = window(rec, t0, t1);
  double m = 0;
  for (auto j : columns_with_prefix(rec, "u"))
    for (std::size_t i = a; i < b; ++i) m = std::max(m, std::abs(rec.at(i, j)));
  return m;
}

MeasureValue max_abs_u(const Parameters& c, const NamedRuns& runs) {
  const double t0 = c.nonnegative("t_from", 0.0), t1 = c.number("t_to", 1e300);
  return {peak_u(run_of(c, runs), t0, t1), "max |u_i| over t in [" + fmt(t0) + ", end]"};
}

MeasureValue ratio_max_abs_u(const Parameters& c, const NamedRuns& runs) {
  const double t0 = c.nonnegative("t_from", 0.0), t1 = c.number("t_to", 1e300);
  const double a = peak_u(run_of(c, runs, "other"), t0, t1), b = peak_u(run_of(c, runs), t0, t1);
  return {a / b, "max |u| of " + c.string("other") + " / max |u| of " + c.string("run") + " = " +
                     fmt(a) + " / " + fmt(b)};
}

MeasureValue chattering_ratio(const Parameters& c, const NamedRuns& runs) {
  const RunMetrics a = metrics_of(run_of(c, runs, "other"), c), b = metrics_of(run_of(c, runs), c);
  const double ta = a.metrics.total_variation_per_second, tb = b.metrics.total_variation_per_second;
  return {ta / tb, "total variation of u per second (control/metrics.hpp): " + c.string("other") +
                       " " + fmt(ta) + " (" + window_text(a) + ") / " + c.string("run") + " " +
                       fmt(tb) + " (" + window_text(b) + ")"};
}

MeasureValue column_at(const Run& r, const Parameters& c, double t) {
  const Recording& rec = r.result.recording;
  const std::string col = c.string("column");
  if (!rec.has(col)) c.fail("column", "the run records no column '" + col + "'");
  auto [a, b] = window(rec, t, 1e300);
  if (a >= rec.rows()) a = rec.rows() - 1;
  return {rec.at(a, rec.index(col)), col + "(" + fmt(rec.at(a, 0)) + ")"};
}

MeasureValue column_change(const Parameters& c, const NamedRuns& runs) {
  const Run& r = run_of(c, runs);
  const double t0 = c.nonnegative("t_from", 0.0), t1 = c.number("t_to", r.result.t_final);
  const auto v0 = column_at(r, c, t0), v1 = column_at(r, c, t1);
  return {v1.value - v0.value, v1.detail + " - " + v0.detail};
}

/// Mean of a column (or of its absolute value) over [t_from, t_to].
MeasureValue column_average(const Parameters& c, const NamedRuns& runs, bool absolute) {
  const Run& r = run_of(c, runs);
  const Recording& rec = r.result.recording;
  const std::string col = c.string("column");
  if (!rec.has(col)) c.fail("column", "the run records no column '" + col + "'");
  const double t0 = c.nonnegative("t_from", 0.0), t1 = c.number("t_to", 1e300);
  const auto [a, b] = window(rec, t0, t1);
  double s = 0;
  for (std::size_t i = a; i < b; ++i) {
    const double v = rec.at(i, rec.index(col));
    s += absolute ? std::abs(v) : v;
  }
  return {
      b > a ? s / static_cast<double>(b - a) : 0.0,
      (absolute ? "mean |" + col + "|" : "mean of " + col) + " over t in [" + fmt(t0) + ", end]"};
}

MeasureValue column_mean(const Parameters& c, const NamedRuns& runs) {
  return column_average(c, runs, false);
}

MeasureValue column_abs_mean(const Parameters& c, const NamedRuns& runs) {
  return column_average(c, runs, true);
}

/// Largest (or smallest) value of a column of run `key` over [t_from, t_to].
MeasureValue column_extreme(const Parameters& c, const NamedRuns& runs, bool largest,
                            const std::string& key = "run") {
  const Run& r = run_of(c, runs, key);
  const Recording& rec = r.result.recording;
  const std::string col = c.string("column");
  if (!rec.has(col)) c.fail("column", "the run records no column '" + col + "'");
  const double t0 = c.nonnegative("t_from", 0.0), t1 = c.number("t_to", 1e300);
  const auto [a, b] = window(rec, t0, t1);
  double v =
      largest ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  for (std::size_t i = a; i < b; ++i)
    v = largest ? std::max(v, rec.at(i, rec.index(col))) : std::min(v, rec.at(i, rec.index(col)));
  return {v,
          std::string(largest ? "max " : "min ") + col + " of " + c.string(key) + " = " + fmt(v)};
}

MeasureValue column_max(const Parameters& c, const NamedRuns& runs) {
  return column_extreme(c, runs, true);
}

MeasureValue column_min(const Parameters& c, const NamedRuns& runs) {
  return column_extreme(c, runs, false);
}

MeasureValue ratio_column_max(const Parameters& c, const NamedRuns& runs) {
  const auto a = column_extreme(c, runs, true, "other"), b = column_extreme(c, runs, true);
  return {a.value / b.value, a.detail + " / " + b.detail};
}

/// The column's rows in [t_from, t_to] (default: the whole run).
struct ColumnWindow {
  const Recording* rec;
  std::size_t col, a, b;
  double t0, t1;
};

ColumnWindow column_window(const Parameters& c, const NamedRuns& runs) {
  const Run& r = run_of(c, runs);
  const Recording& rec = r.result.recording;
  const std::string col = c.string("column");
  if (!rec.has(col)) c.fail("column", "the run records no column '" + col + "'");
  const double t0 = c.nonnegative("t_from", 0.0), t1 = c.number("t_to", r.result.t_final);
  const auto [a, b] = window(rec, t0, t1);
  return {&rec, rec.index(col), a, b, t0, t1};
}

std::string interval_text(const ColumnWindow& w) {
  return "t in [" + fmt(w.t0) + ", " + fmt(w.t1) + "]";
}

/// "Keeps decreasing": the largest rise max_{i < j} (v_j - v_i) of a column over the window
/// (0 for a non-increasing column; compare it with the stated tolerance in `expect`).
MeasureValue largest_rise(const Parameters& c, const NamedRuns& runs) {
  const ColumnWindow w = column_window(c, runs);
  double low = std::numeric_limits<double>::infinity(), rise = 0;
  for (std::size_t i = w.a; i < w.b; ++i) {
    const double v = w.rec->at(i, w.col);
    rise = std::max(rise, v - low);
    low = std::min(low, v);
  }
  return {rise, "largest rise max(v(t2) - v(t1), t1 < t2) of " + c.string("column") + " on " +
                    interval_text(w) + " (0: monotone non-increasing)"};
}

/// |mean| / mean |.| of a column over the window: 1 for a signal of one sign (a constant),
/// near 0 for a chattering about zero.
MeasureValue mean_ratio(const Parameters& c, const NamedRuns& runs) {
  const ColumnWindow w = column_window(c, runs);
  double s = 0, sa = 0;
  for (std::size_t i = w.a; i < w.b; ++i) {
    s += w.rec->at(i, w.col);
    sa += std::abs(w.rec->at(i, w.col));
  }
  return {sa > 0 ? std::abs(s) / sa : 0.0,
          "|mean| / mean |.| of " + c.string("column") + " on " + interval_text(w)};
}

/// (max - min) / max |.| of a column over the window: 0 for a constant ("does it adapt?").
MeasureValue relative_range(const Parameters& c, const NamedRuns& runs) {
  const ColumnWindow w = column_window(c, runs);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, peak = 0;
  for (std::size_t i = w.a; i < w.b; ++i) {
    const double v = w.rec->at(i, w.col);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    peak = std::max(peak, std::abs(v));
  }
  return {peak > 0 ? (hi - lo) / peak : 0.0, "(max - min) / max |.| of " + c.string("column") +
                                                 " on " + interval_text(w) + ": min " + fmt(lo) +
                                                 ", max " + fmt(hi)};
}

/// Largest ||x_hat - x|| of the observer's estimates (columns x1_hat*, or x2_hat* with
/// `which = "x2"`) against the plant state over the window.
MeasureValue estimate_error(const Parameters& c, const NamedRuns& runs) {
  const Run& r = run_of(c, runs);
  const Recording& rec = r.result.recording;
  const std::string which = c.string("which", "x1");
  if (which != "x1" && which != "x2") c.fail("which", "must be \"x1\" or \"x2\"");
  const auto hats = columns_with_prefix(rec, which + "_hat");   // the first n (states, then
  const std::size_t n = static_cast<std::size_t>(r.setup.dof);  // signals again)
  if (hats.size() < n) c.fail("run", "the run records no " + which + "_hat estimates");
  const std::size_t first = which == "x1" ? 1 : 1 + n;  // t, x1 (n), x2 (n), ...
  const double t0 = c.nonnegative("t_from", 0.0), t1 = c.number("t_to", 1e300);
  const auto [a, b] = window(rec, t0, t1);
  double worst = 0;
  for (std::size_t i = a; i < b; ++i) {
    double e2 = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double d = rec.at(i, hats[j]) - rec.at(i, first + j);
      e2 += d * d;
    }
    worst = std::max(worst, std::sqrt(e2));
  }
  return {worst, "max ||" + which + "_hat - " + which + "|| over t in [" + fmt(t0) + ", end]"};
}

const std::map<std::string, Measure>& measures() {
  static const std::map<std::string, Measure> m{
      {"settling_time", settling_time},
      {"sliding_time", sliding_time},
      {"final_error", final_error},
      {"max_abs_u", max_abs_u},
      {"ratio_max_abs_u", ratio_max_abs_u},
      {"chattering_ratio", chattering_ratio},
      {"column_change", column_change},
      {"column_mean", column_mean},
      {"column_abs_mean", column_abs_mean},
      {"column_max", column_max},
      {"column_min", column_min},
      {"ratio_column_max", ratio_column_max},
      {"ratio_settling_time", ratio_settling_time},
      {"ratio_final_error", ratio_final_error},
      {"metric", metric},
      {"ratio_metric", ratio_metric},
      {"largest_rise", largest_rise},
      {"mean_ratio", mean_ratio},
      {"relative_range", relative_range},
      {"estimate_error", estimate_error},
  };
  return m;
}

}  // namespace

double peak_abs_u(const Run& run, double t0, double t1) {
  return peak_u(run, t0, t1);
}
double final_tracking_error(const Run& run) {
  return final_error_of(run);
}
std::vector<std::size_t> recorded_columns(const Recording& rec, const std::string& prefix) {
  return columns_with_prefix(rec, prefix);
}

double default_track_tolerance(const Run& run) {
  const int n = run.setup.dof;
  const double e0 = (run.setup.x0.head(n) - run.setup.x1_target).norm();
  return std::min(0.05, 0.1 * e0);
}

RunCheck check_run_tracks(const std::string& name, const Run& run, double tolerance) {
  if (run.result.diverged) return {false, name + " diverged: " + run.result.message};
  const double e = final_error_of(run);
  if (!(e <= tolerance))
    return {false, name + " does not track its target: ||x1(t_end) - x1*|| = " + fmt(e) + " > " +
                       fmt(tolerance)};
  return {};
}

RunCheck check_claim_precondition(const Parameters& claim, const NamedRuns& runs) {
  const std::string pre = claim.string("precondition", "tracks");
  if (pre != "tracks" && pre != "run_tracks" && pre != "finishes" && pre != "none")
    claim.fail("precondition", "must be tracks, run_tracks, finishes or none, not '" + pre + "'");
  const bool tol_given = claim.has("track_tolerance");
  const double tol = tol_given ? claim.positive("track_tolerance", 0.05) : 0.0;
  if (pre == "none" || runs.empty()) return {};
  std::vector<std::string> names{claim.string("run")};
  if (claim.has("other")) names.push_back(claim.string("other"));
  for (std::size_t i = 0; i < names.size(); ++i) {
    const Run& r = run_of(claim, runs, i == 0 ? "run" : "other");
    if (pre == "finishes" || (pre == "run_tracks" && i > 0)) {
      if (r.result.diverged) return {false, names[i] + " diverged: " + r.result.message};
      continue;
    }
    const RunCheck ck = check_run_tracks(names[i], r, tol_given ? tol : default_track_tolerance(r));
    if (!ck.ok) return ck;
  }
  return {};
}

std::vector<std::string> measure_names() {
  std::vector<std::string> out;
  for (const auto& [k, v] : measures()) out.push_back(k);
  return out;
}

MeasureValue evaluate_measure(const std::string& name, const Parameters& claim,
                              const NamedRuns& runs) {
  const auto it = measures().find(name);
  if (it == measures().end()) {
    std::string list;
    for (const auto& n : measure_names()) list += (list.empty() ? "" : ", ") + n;
    claim.fail("measure", "unknown measure '" + name + "' (one of: " + list + ")");
  }
  return it->second(claim, runs);
}

}  // namespace asmc::analysis
