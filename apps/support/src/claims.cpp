// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/claims.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "asmc/common/errors.hpp"

namespace asmc::app {
namespace {

using Measure =
    std::function<MeasureValue(const TomlSection&, const std::map<std::string, RunData>&)>;

const RunData& run_of(const TomlSection& c, const std::map<std::string, RunData>& runs,
                      const std::string& key = "run") {
  const std::string name = c.string(key);
  const auto it = runs.find(name);
  if (it == runs.end()) c.fail(key, "no run named '" + name + "' in this study");
  return it->second;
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

double settling_of(const RunData& r, double tol) {
  const int n = r.scenario.plant->dof();
  const Recording& rec = r.result.recording;
  const double e0 =
      std::max(1e-12, (r.scenario.x0.head(n) - r.scenario.x1_target).cwiseAbs().maxCoeff());
  return first_time_forever(rec, [&](std::size_t i) {
    for (int k = 0; k < n; ++k)
      if (std::abs(rec.at(i, 1 + k) - r.scenario.x1_target(k)) > tol * e0) return false;
    return true;
  });
}

MeasureValue settling_time(const TomlSection& c, const std::map<std::string, RunData>& runs) {
  const double tol = c.positive("tolerance", 0.02);
  return {settling_of(run_of(c, runs), tol),
          "first t after which every |x1_i - x1*_i| <= " + fmt(tol) + " x initial error"};
}

MeasureValue ratio_settling_time(const TomlSection& c, const std::map<std::string, RunData>& runs) {
  const double tol = c.positive("tolerance", 0.02);
  const double a = settling_of(run_of(c, runs, "other"), tol),
               b = settling_of(run_of(c, runs), tol);
  return {a / b, "settling time (" + fmt(tol) + " of initial error) of " + c.string("other") + " " +
                     fmt(a) + " s / of " + c.string("run") + " " + fmt(b) + " s"};
}

double final_error_of(const RunData& r) {
  const int n = r.scenario.plant->dof();
  return (r.result.x_final.head(n) - r.scenario.x1_target).norm();
}

MeasureValue ratio_final_error(const TomlSection& c, const std::map<std::string, RunData>& runs) {
  const double a = final_error_of(run_of(c, runs, "other")), b = final_error_of(run_of(c, runs));
  return {a / b, "||x1 - x1*|| at the end: " + c.string("other") + " " + fmt(a) + " / " +
                     c.string("run") + " " + fmt(b)};
}

MeasureValue sliding_time(const TomlSection& c, const std::map<std::string, RunData>& runs) {
  const RunData& r = run_of(c, runs);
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

MeasureValue final_error(const TomlSection& c, const std::map<std::string, RunData>& runs) {
  return {final_error_of(run_of(c, runs)), "||x1(t_end) - x1*||"};
}

double peak_u(const RunData& r, double t0, double t1) {
  const Recording& rec = r.result.recording;
  const auto [a, b] = window(rec, t0, t1);
  double m = 0;
  for (auto j : columns_with_prefix(rec, "u"))
    for (std::size_t i = a; i < b; ++i) m = std::max(m, std::abs(rec.at(i, j)));
  return m;
}

/// Total variation of u per second over [t0, t1], summed over components.
double variation_rate(const RunData& r, double t0, double t1) {
  const Recording& rec = r.result.recording;
  const auto [a, b] = window(rec, t0, t1);
  if (b < a + 2) return 0;
  double tv = 0;
  for (auto j : columns_with_prefix(rec, "u"))
    for (std::size_t i = a + 1; i < b; ++i) tv += std::abs(rec.at(i, j) - rec.at(i - 1, j));
  return tv / (rec.at(b - 1, 0) - rec.at(a, 0));
}

MeasureValue max_abs_u(const TomlSection& c, const std::map<std::string, RunData>& runs) {
  const double t0 = c.nonnegative("t_from", 0.0), t1 = c.number("t_to", 1e300);
  return {peak_u(run_of(c, runs), t0, t1), "max |u_i| over t in [" + fmt(t0) + ", end]"};
}

MeasureValue ratio_max_abs_u(const TomlSection& c, const std::map<std::string, RunData>& runs) {
  const double t0 = c.nonnegative("t_from", 0.0), t1 = c.number("t_to", 1e300);
  const double a = peak_u(run_of(c, runs, "other"), t0, t1), b = peak_u(run_of(c, runs), t0, t1);
  return {a / b, "max |u| of " + c.string("other") + " / max |u| of " + c.string("run") + " = " +
                     fmt(a) + " / " + fmt(b)};
}

MeasureValue chattering_ratio(const TomlSection& c, const std::map<std::string, RunData>& runs) {
  const double t0 = c.nonnegative("t_from", 0.0), t1 = c.number("t_to", 1e300);
  const double a = variation_rate(run_of(c, runs, "other"), t0, t1);
  const double b = variation_rate(run_of(c, runs), t0, t1);
  return {a / b, "total variation of u per second after t = " + fmt(t0) + ": " + c.string("other") +
                     " " + fmt(a) + " / " + c.string("run") + " " + fmt(b)};
}

MeasureValue column_at(const RunData& r, const TomlSection& c, double t) {
  const Recording& rec = r.result.recording;
  const std::string col = c.string("column");
  if (!rec.has(col)) c.fail("column", "the run records no column '" + col + "'");
  auto [a, b] = window(rec, t, 1e300);
  if (a >= rec.rows()) a = rec.rows() - 1;
  return {rec.at(a, rec.index(col)), col + "(" + fmt(rec.at(a, 0)) + ")"};
}

MeasureValue column_change(const TomlSection& c, const std::map<std::string, RunData>& runs) {
  const RunData& r = run_of(c, runs);
  const double t0 = c.nonnegative("t_from", 0.0), t1 = c.number("t_to", r.result.t_final);
  const auto v0 = column_at(r, c, t0), v1 = column_at(r, c, t1);
  return {v1.value - v0.value, v1.detail + " - " + v0.detail};
}

/// Mean of a column (or of its absolute value) over [t_from, t_to].
MeasureValue column_average(const TomlSection& c, const std::map<std::string, RunData>& runs,
                            bool absolute) {
  const RunData& r = run_of(c, runs);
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

MeasureValue column_mean(const TomlSection& c, const std::map<std::string, RunData>& runs) {
  return column_average(c, runs, false);
}

MeasureValue column_abs_mean(const TomlSection& c, const std::map<std::string, RunData>& runs) {
  return column_average(c, runs, true);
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
      {"ratio_settling_time", ratio_settling_time},
      {"ratio_final_error", ratio_final_error},
  };
  return m;
}

}  // namespace

std::vector<std::string> measure_names() {
  std::vector<std::string> out;
  for (const auto& [k, v] : measures()) out.push_back(k);
  return out;
}

MeasureValue evaluate_measure(const std::string& name, const TomlSection& claim,
                              const std::map<std::string, RunData>& runs) {
  const auto it = measures().find(name);
  if (it == measures().end()) {
    std::string list;
    for (const auto& n : measure_names()) list += (list.empty() ? "" : ", ") + n;
    claim.fail("measure", "unknown measure '" + name + "' (one of: " + list + ")");
  }
  return it->second(claim, runs);
}

}  // namespace asmc::app
