// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include "asmc/analysis/shrink.hpp"
#include "asmc/app/check.hpp"
#include "asmc/app/command.hpp"
#include "asmc/app/progress.hpp"
#include "asmc/app/quote.hpp"
#include "asmc/app/run_metrics.hpp"
#include "asmc/app/suite.hpp"
#include "asmc/app/verify.hpp"
#include "asmc/common/errors.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace asmc::app {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::nan("");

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

struct Property {
  std::string name, type, where;
  double max = kNaN;  // upper limit (reaching_time, max_abs_u, ...) or zone
  double lower = kNaN, upper = kNaN;
  double factor = 1, tolerance = 1e-2, by = kNaN, t_from = 0;
  bool bound_2_5 = false;  // reaching time bound ||sigma(0)|| / rho of (2.5)
  std::string column, metric;
  fs::path verify;                      // an `asmc verify` problem with the interval form
  std::vector<std::string> verify_set;  // its --set overrides
  /// Whether a shorter horizon keeps the property's meaning (not for t_end-bound ones).
  bool horizon_shrinkable() const {
    if (type == "final_error" || type == "chattering") return false;
    if (type == "observer_error") return std::isfinite(by);
    return true;
  }
};

struct Verdict {
  double value = kNaN, limit = kNaN, margin = kNaN, witness = kNaN;
  bool holds = true;
  std::string detail;
};

struct Suite {
  fs::path file, scenario;
  std::string name, text;
  std::vector<ParameterSpec> parameters;
  std::vector<Property> properties;
  std::vector<std::string> set;  // fixed overrides of every case
  std::size_t cases = 0;
  std::uint64_t seed = 1;
  int threads = 0;
  int shrink_budget = 64;
  double t_end = 0, h = 0;
};

Property read_property(const TomlSection& t, const fs::path& suite_file) {
  Property p;
  p.where = t.where("");
  p.type = t.choice("type", property_types(), "");
  p.name = t.string("name", p.type);
  if (t.has("verify")) {
    if (p.name.empty() || p.name == "." || p.name == ".." ||
        p.name.find_first_of("/\\") != std::string::npos)
      t.fail("name", "names the folder verify/<name>/: no '/', '\\', '.' or '..'");
    p.verify = resolve_scenario(t, "verify", suite_file);
    if (t.has("verify_set")) p.verify_set = t.strings("verify_set");
  }
  if (p.type == "reaching_time") {
    if (t.has("bound")) {
      t.choice("bound", {"2.5"}, "2.5");
      p.bound_2_5 = true;
      p.factor = t.positive("factor", 1.0);
      if (t.has("max")) t.fail("max", "give either max or bound = \"2.5\", not both");
    } else {
      p.max = t.positive("max");
    }
    p.tolerance = t.positive("tolerance", 1e-2);
  } else if (p.type == "sigma_zone" || p.type == "observer_error") {
    p.max = t.positive("zone");
    if (t.has("by")) p.by = t.nonnegative("by", 0.0);
    if (p.type == "sigma_zone" && !t.has("by"))
      t.fail("by", "missing (the time from which |sigma_i| <= zone)");
  } else if (p.type == "gain_range") {
    p.column = t.string("column", "k");
    p.lower = t.number("lower");
    p.upper = t.number("upper");
    if (!(p.lower <= p.upper)) t.fail("upper", "must be >= lower");
  } else if (p.type == "chattering") {
    p.metric = t.choice("metric", chattering_metrics(), "total_variation_per_second");
    p.max = t.positive("max");
    p.t_from = t.nonnegative("t_from", -1.0);
  } else {
    p.max = t.positive("max");
    if (p.type != "final_error") p.t_from = t.nonnegative("t_from", 0.0);
  }
  return p;
}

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
  const RunData& run;
  const Recording& rec;
  std::vector<std::size_t> sigma, u;
  explicit RunColumns(const RunData& r)
      : run(r),
        rec(r.result.recording),
        sigma(recorded_columns(rec, "sigma")),
        u(recorded_columns(rec, "u")) {}

  /// The run's metrics; with sigma_tolerance > 0, at the property's own reaching tolerance.
  std::optional<RunMetrics> metrics(double sigma_tolerance, double window_start) const {
    if (sigma_tolerance <= 0) return compute_run_metrics(run.scenario, run.result, window_start);
    MetricsOptions o;  // control/metrics.hpp with the property's reaching tolerance
    o.sampling_period = run.scenario.settings.h;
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
  const int n = c.run.scenario.plant->dof();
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

Verdict evaluate(const Property& p, const RunData& run, double rho) {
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

double controller_rho(const fs::path& scenario, const std::vector<std::string>& overrides) {
  const TomlDocument doc = TomlDocument::load(scenario, overrides);
  const auto c = doc.root().optional_section("controller");
  return c && c->has("rho") ? c->number("rho") : kNaN;
}

json verdict_json(const Verdict& v) {
  return {{"value", finite_or_null(v.value)},     {"limit", finite_or_null(v.limit)},
          {"margin", finite_or_null(v.margin)},   {"holds", v.holds},
          {"witness", finite_or_null(v.witness)}, {"detail", v.detail}};
}

/// Simulates one case (values + optional horizon) and checks every property.
json evaluate_case(const Suite& s, const CaseValues& values, double t_end) {
  std::vector<std::string> extra = s.set;
  if (t_end > 0) extra.push_back("sim.t_end=" + number_text(t_end));
  const auto overrides = case_overrides(s.parameters, values, extra);
  const RunData run = run_case(s.scenario, overrides);
  const double rho = controller_rho(s.scenario, overrides);
  json j;
  j["values"] = values;
  j["status"] = run.result.diverged ? "diverged" : "ok";
  j["properties"] = json::array();
  for (const auto& p : s.properties) {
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

/// Index of the first property that fails in a case result (-1: all hold).
int first_failure(const json& result) {
  for (std::size_t k = 0; k < result["properties"].size(); ++k)
    if (!result["properties"][k]["holds"].get<bool>()) return static_cast<int>(k);
  return -1;
}

/// The keys shared by a suite file's top level and a scenario's [check] table.
void read_suite_keys(const TomlSection& t, const fs::path& file, std::size_t default_cases,
                     Suite& s) {
  s.cases =
      static_cast<std::size_t>(t.positive_integer("cases", static_cast<long long>(default_cases)));
  if (s.cases > 1000000) t.fail("cases", "at most 1e6 cases");
  s.seed = static_cast<std::uint64_t>(t.integer("seed", 1));
  s.threads = checked_threads(t.integer("threads", -1), t.where("threads"));
  s.shrink_budget = static_cast<int>(t.integer_in("shrink_budget", 64, 0, 1000000));
  if (t.has("set")) {
    const auto set = t.strings("set");
    s.set.insert(s.set.end(), set.begin(), set.end());
  }
  s.parameters = read_parameters(t, false);
  for (const TomlSection& p : t.sections("property"))
    s.properties.push_back(read_property(p, file));
}

/// A scenario checked as it is (docs/check.md, "A simulate scenario"): by default its
/// initial state varies by +- [check] radius, and the SMC's (2.5) reaching time and sigma
/// zone are checked (a diverged run fails every property).
void scenario_defaults(const TomlSection& root, const std::optional<TomlSection>& t,
                       const SuiteRunOptions& o, Suite& s) {
  const Scenario sc = load_scenario(o.suite, o.overrides);
  const double radius = t ? t->positive("radius", 0.1) : 0.1;
  const int n = sc.plant->dof();
  const std::string where = o.suite.string() + ": check.radius";
  if (s.parameters.empty())
    for (const char* key : {"initial.x1", "initial.x2"}) {
      ParameterSpec p;
      p.key = key;
      p.distribution = "uniform";
      p.vector = true;
      const Eigen::VectorXd x = std::string(key) == "initial.x1" ? sc.x0.head(n) : sc.x0.tail(n);
      p.low = x.array() - radius;
      p.high = x.array() + radius;
      p.where = where;
      s.parameters.push_back(p);
    }
  if (!s.properties.empty()) return;
  const auto ctl = root.section("controller");
  const bool smc = sc.controller_type == "smc" || sc.controller_type == "smc_equivalent_adaptive";
  if (!smc)
    root.fail("check", "no default property for controller type \"" + sc.controller_type +
                           "\": add [[check.property]] tables (docs/check.md)");
  if (sc.controller_type == "smc" && ctl.string("gain", "bound") == "bound") {
    Property reach;
    reach.name = reach.type = "reaching_time";
    reach.where = where;
    reach.bound_2_5 = true;
    s.properties.push_back(reach);
  }
  Property zone;
  zone.name = zone.type = "sigma_zone";
  zone.where = o.suite.string() + ": check.zone";
  zone.max = t ? t->positive("zone", 0.05) : 0.05;
  zone.by = 0.75 * sc.settings.t_end;
  s.properties.push_back(zone);
}

Suite read_suite(const SuiteRunOptions& o) {
  const TomlDocument doc = TomlDocument::load(o.suite, o.overrides);
  const TomlSection root = doc.root();
  Suite s;
  s.file = o.suite;
  const bool scenario_mode = !root.has("scenario") && root.has("controller");
  if (scenario_mode) {  // the file is the scenario; --set reaches every case's run
    const auto t = root.optional_section("check");
    s.name = root.string("name", o.suite.stem().string());
    s.scenario = fs::path(o.suite).lexically_normal();
    s.set = o.overrides;
    if (t) read_suite_keys(*t, o.suite, 16, s);
    scenario_defaults(root, t, o, s);
  } else {
    s.name = root.string("name", o.suite.stem().string());
    s.scenario = resolve_scenario(root, "scenario", o.suite);
    read_suite_keys(root, o.suite, 32, s);
    if (s.properties.empty()) root.fail("property", "missing (at least one [[property]] table)");
  }
  for (std::size_t i = 0; i < s.properties.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (s.properties[i].name == s.properties[k].name)
        throw InputError(s.properties[i].where + ".name",
                         "two properties named '" + s.properties[i].name + "'");
  if (scenario_mode)
    doc.finish_only("check");  // the rest is the scenario's, checked by load_scenario
  else
    doc.finish();
  std::ostringstream text;
  text << std::ifstream(o.suite).rdbuf();
  s.text = text.str();
  return s;
}

/// A quick look at case 0 before any output exists: bad keys, values or properties are
/// reported (exit 2) without writing anything.
void preflight(Suite& s, const SuiteRunOptions& o) {
  const CaseValues v0 = sample_case(s.parameters, s.seed, 0);
  auto overrides = case_overrides(s.parameters, v0, s.set);
  try {
    const Scenario base = load_scenario(s.scenario, overrides);
    s.t_end = base.settings.t_end;
    s.h = base.settings.h;
    overrides.push_back("sim.t_end=" + number_text(std::min(s.t_end, 20 * s.h)));
    const RunData run = run_case(s.scenario, overrides);
    const double rho = controller_rho(s.scenario, overrides);
    for (const auto& p : s.properties)
      validate(p, run.result.recording, run.scenario.plant->dof(), rho);
  } catch (const InputError& e) {
    if (std::string(e.what()).rfind(o.suite.string(), 0) == 0) throw;
    throw InputError(o.suite.string() + ": scenario/parameter",
                     std::string("case 0 does not load: ") + e.what());
  }
}

json named_values(const Suite& s, const CaseValues& v) {
  json j = json::object();
  for (std::size_t i = 0; i < s.parameters.size(); ++i)
    if (!v[i].is_null()) j[s.parameters[i].key] = v[i];
  return j;
}

void write_cases_csv(const fs::path& file, const Suite& s, const std::vector<json>& results) {
  std::ofstream f(file);
  f << "case";
  for (const auto& p : s.parameters)
    for (const auto& c : value_columns(p)) f << "," << c;
  f << ",status";
  for (const auto& p : s.properties)
    f << "," << csv_field(p.name) << "," << csv_field(p.name + "_margin") << ","
      << csv_field(p.name + "_holds");
  f << "\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const json& r = results[i];
    if (r.is_null()) continue;
    f << i;
    for (std::size_t k = 0; k < s.parameters.size(); ++k)
      f << value_cells(s.parameters[k], r["values"][k]);
    f << "," << r["status"].get<std::string>();
    for (const auto& v : r["properties"])
      f << "," << value_text(v["value"]) << "," << value_text(v["margin"]) << ","
        << (v["holds"].get<bool>() ? 1 : 0);
    f << "\n";
  }
}

std::string cell(const json& v) {
  const std::string t = value_text(v);
  return t.empty() ? "-" : t;
}

}  // namespace

/// Runs the property's interval form with the code of `asmc verify` (in this process, as
/// `asmc reproduce` does): its outputs are staged under verify/<name>/ of `out`; returns the
/// verdict (certified / refuted / undecided).
std::string interval_verdict(const Property& p, OutputDir& out, const fs::path& out_dir) {
  VerifyOptions o;
  o.problem = p.verify;
  o.overrides = p.verify_set;
  o.no_figure = true;
  o.local = true;   // rank 0 alone: the other ranks have returned
  o.out = out_dir;  // run_verify adds verify/<name>/
  try {
    const auto problem = load_verify_problem(o);
    return run_verify(*problem, out, "verify/" + p.name + "/").value("verdict", "undecided");
  } catch (const InputError& e) {
    throw InputError(p.where + ".verify", std::string("asmc verify refused: ") + e.what());
  }
}

std::string read_text(const fs::path& file) {
  std::ostringstream text;
  text << std::ifstream(file).rdbuf();
  return text.str();
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

namespace {

/// The first failing case (lowest index) and its shrunk form.
struct Failure {
  int case_index = -1, property = -1;
  analysis::Shrunk shrunk;
  bool found() const { return case_index >= 0; }
};

Failure shrink_first_failure(const Suite& s, const std::vector<json>& results, int threads,
                             bool& complete) {
  Failure f;
  for (std::size_t i = 0; complete && i < results.size() && f.case_index < 0; ++i)
    if (const int k = first_failure(results[i]); k >= 0) {
      f.case_index = static_cast<int>(i);
      f.property = k;
    }
  if (!f.found()) return f;
  const json& r = results[static_cast<std::size_t>(f.case_index)];
  const analysis::ShrinkSettings settings{
      s.shrink_budget, s.t_end, s.h,
      s.properties[static_cast<std::size_t>(f.property)].horizon_shrinkable(), threads};
  f.shrunk = analysis::shrink(
      s.parameters, r["values"].get<CaseValues>(), r, f.property, settings,
      [&s](const CaseValues& v, double t_end) { return evaluate_case(s, v, t_end); });
  complete = !f.shrunk.interrupted;
  return f;
}

json parameters_json(const Suite& s) {
  json all = json::array();
  for (const auto& p : s.parameters) {
    json j{{"key", p.key}, {"distribution", p.distribution}};
    if (p.values.empty()) {
      j["low"] = std::vector<double>(p.low.data(), p.low.data() + p.low.size());
      j["high"] = std::vector<double>(p.high.data(), p.high.data() + p.high.size());
    } else {
      j["values"] = p.values;
    }
    all.push_back(j);
  }
  return all;
}

/// One property's summary over the cases, with its interval verdict (asmc verify) when the
/// suite names a problem and the run is complete.
json property_summary(const Property& p, std::size_t k, const std::vector<json>& results,
                      bool complete, OutputDir& out, const fs::path& out_dir) {
  std::size_t failures = 0;
  double worst = kInf;
  json worst_case, worst_value;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].is_null()) continue;
    const json& v = results[i]["properties"][k];
    if (!v["holds"].get<bool>()) ++failures;
    const double m = number_or_nan(v["margin"]);
    if (std::isfinite(m) && m < worst) {
      worst = m;
      worst_case = i;
      worst_value = v["value"];
    }
  }
  json interval;
  std::string verdict = failures > 0 ? "falsified" : "only tested";
  if (!p.verify.empty() && complete) {
    const std::string v = interval_verdict(p, out, out_dir);
    interval = {{"problem", p.verify.filename().string()},
                {"verdict", v},
                {"report", "verify/" + p.name + "/report.json"}};
    if (failures == 0 && v == "certified") verdict = "certified";
    if (failures == 0 && v == "refuted") verdict = "refuted by intervals, not seen in simulation";
  }
  return {{"name", p.name},           {"type", p.type},
          {"failures", failures},     {"worst_margin", finite_or_null(worst)},
          {"worst_case", worst_case}, {"worst_value", worst_value},
          {"interval", interval},     {"verdict", verdict}};
}

/// counterexample.toml (the scenario with the shrunk values) and its report entry.
json write_counterexample(const Suite& s, const Failure& f, const std::vector<json>& results,
                          OutputDir& out) {
  const Property& p = s.properties[static_cast<std::size_t>(f.property)];
  const json& v = f.shrunk.result["properties"][static_cast<std::size_t>(f.property)];
  std::vector<std::string> extra = s.set;
  if (f.shrunk.t_end != s.t_end) extra.push_back("sim.t_end=" + number_text(f.shrunk.t_end));
  const auto overrides = case_overrides(s.parameters, f.shrunk.values, extra);
  std::ofstream(out.file("counterexample.toml"))
      << "# asmc check " << toml_quoted(s.name) << ": the shrunk counterexample of property "
      << toml_quoted(p.name) << " (case " << f.case_index << ")\n"
      << TomlDocument::load(s.scenario, overrides).text();
  const auto& original = results[static_cast<std::size_t>(f.case_index)]["values"];
  return {{"case", f.case_index},
          {"property", p.name},
          {"original", named_values(s, original.get<CaseValues>())},
          {"shrunk", named_values(s, f.shrunk.values)},
          {"t_end", f.shrunk.t_end},
          {"value", v["value"]},
          {"limit", v["limit"]},
          {"margin", v["margin"]},
          {"detail", v["detail"]},
          {"overrides", overrides},
          {"shrink_evaluations", f.shrunk.evaluations},
          {"shrink_steps", f.shrunk.accepted},
          {"file", "counterexample.toml"},
          {"replay", "asmc simulate counterexample.toml --out replay"}};
}

void write_report_md(const fs::path& file, const Suite& s, const json& report, const Failure& f,
                     bool complete, std::size_t done) {
  std::ofstream md(file);
  md << "# asmc check: " << s.name << "\n\n"
     << "Scenario `" << s.scenario.filename().string() << "`, " << s.cases << " cases, seed "
     << s.seed << ". Status: **" << report["status"].get<std::string>() << "**";
  if (!complete)
    md << " (" << done << " of " << s.cases
       << " cases done; `asmc check ... --resume` continues from checkpoint.json)";
  md << ".\n\n| property | type | failures | worst margin | worst case | value there | "
        "interval (asmc verify) | verdict |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : report["properties"])
    md << "| " << p["name"].get<std::string>() << " | " << p["type"].get<std::string>() << " | "
       << p["failures"] << " | " << cell(p["worst_margin"]) << " | " << cell(p["worst_case"])
       << " | " << cell(p["worst_value"]) << " | "
       << (p["interval"].is_null() ? "-"
                                   : p["interval"]["verdict"].get<std::string>() + " (" +
                                         p["interval"]["problem"].get<std::string>() + ")")
       << " | **" << p["verdict"].get<std::string>() << "** |\n";
  if (f.found() && complete) {
    const json& c = report["counterexample"];
    md << "\n## Counterexample\n\nProperty `" << c["property"].get<std::string>()
       << "` fails in case " << f.case_index << "; shrunk in " << f.shrunk.accepted << " steps ("
       << f.shrunk.evaluations << " simulations) to " << c["shrunk"].dump()
       << ", t_end = " << number_text(f.shrunk.t_end) << " s: value " << cell(c["value"])
       << " against limit " << cell(c["limit"]) << " (" << c["detail"].get<std::string>()
       << ").\n\n"
       << "Replay (in the --out folder): `asmc simulate counterexample.toml --out replay`\n";
  }
}

}  // namespace

int run_check(const SuiteRunOptions& o) {
  Suite s = read_suite(o);
  preflight(s, o);
  const int threads = worker_threads(o.threads != 0 ? o.threads : s.threads);
  const std::string fp = fingerprint({s.text, joined(o.overrides), read_text(s.scenario)});
  std::vector<json> results(s.cases);
  if (o.resume) results = load_checkpoint(o.out, fp, s.cases);
  const Ranks ranks = mpi_ranks();
  std::optional<OutputDir> staged;
  if (ranks.root()) staged.emplace(o.out);  // only rank 0 writes
  install_interrupt_handlers();
  Progress progress("asmc check: cases", s.cases, ranks.root());
  bool complete = run_distributed(
      s.cases,
      [&](std::size_t i) {
        try {
          return evaluate_case(s, sample_case(s.parameters, s.seed, i), 0);
        } catch (const InputError& e) {
          throw InputError(o.suite.string() + ": parameter",
                           "case " + std::to_string(i) + ": " + e.what());
        }
      },
      threads, results, progress.callback());
  if (!ranks.root()) return 0;  // rank 0 gathered the results and writes the outputs
  OutputDir& out = *staged;
  const Failure failure = shrink_first_failure(s, results, threads, complete);

  json report;
  report["suite"] = s.name;
  report["scenario"] = s.scenario.filename().string();
  report["cases"] = s.cases;
  report["seed"] = s.seed;
  std::size_t done = 0;
  for (const auto& r : results) done += r.is_null() ? 0 : 1;
  report["completed_cases"] = done;
  report["partial"] = !complete;
  report["parameters"] = parameters_json(s);
  report["properties"] = json::array();
  for (std::size_t k = 0; k < s.properties.size(); ++k)
    report["properties"].push_back(
        property_summary(s.properties[k], k, results, complete, out, o.out));
  const bool found = failure.found() && complete;
  report["status"] = !complete ? "partial" : (found ? "failed" : "passed");
  report["counterexample"] = nullptr;
  if (found) report["counterexample"] = write_counterexample(s, failure, results, out);
  std::ofstream(out.file("report.json")) << report.dump(2) << "\n";
  write_cases_csv(out.file("cases.csv"), s, results);
  write_report_md(out.file("report.md"), s, report, failure, complete, done);
  for (const auto& p : s.properties)  // a folder replaces a folder: drop the older one first
    if (!p.verify.empty() && complete) fs::remove_all(o.out / "verify" / p.name);
  const int rc = commit_resumable(out, complete, fp, results, "check");
  std::cout << "asmc check: " << s.name << ": " << done << "/" << s.cases << " cases, "
            << report["status"].get<std::string>() << " -> " << o.out.string() << "\n";
  if (rc != 0) return rc;
  if (found) {
    std::cout << "counterexample of '"
              << s.properties[static_cast<std::size_t>(failure.property)].name
              << "' (shrunk from case " << failure.case_index << "); replay with:\n  asmc simulate "
              << (o.out / "counterexample.toml").string() << " --out "
              << (o.out / "replay").string() << "\n";
    return 1;
  }
  for (const auto& p : report["properties"])
    std::cout << "  " << p["name"].get<std::string>() << ": worst margin "
              << cell(p["worst_margin"]) << "\n";
  return 0;
}

std::string check_suite_rows(const fs::path& suite, const fs::path& out, const std::string& link) {
  SuiteRunOptions o;
  o.suite = suite;
  o.out = out;
  const int rc = run_check(o);
  if (rc == 130) throw NumericalFailure("interrupted during suite " + suite.string());
  const json j = json::parse(read_text(out / "report.json"));
  std::ostringstream md;
  for (const auto& p : j["properties"]) {
    const bool held = p["failures"].get<std::size_t>() == 0;
    md << "| [" << j["suite"].get<std::string>() << "](" << link << "/report.md) | "
       << p["name"].get<std::string>() << " | " << p["type"].get<std::string>() << " | "
       << p["failures"] << "/" << j["cases"] << " | " << cell(p["worst_margin"]) << " | **"
       << (held ? "held" : "falsified") << "** |\n";
  }
  return md.str();
}

}  // namespace asmc::app
