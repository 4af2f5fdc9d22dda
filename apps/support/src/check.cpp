// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "asmc/analysis/check_suite.hpp"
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

using analysis::chattering_metrics;
using analysis::Property;
using analysis::property_types;

const double kNaN = std::nan("");

/// A property's interval form: an `asmc verify` problem and its --set overrides.
struct IntervalForm {
  fs::path problem;
  std::vector<std::string> set;
};

/// The suite file read: the analysis' plan and what apps/ needs to run and report it.
struct Suite : analysis::CheckPlan {
  fs::path file, scenario;
  std::string name, text;
  std::map<std::string, IntervalForm> interval;  // by property name
  std::vector<std::string> set;                  // fixed overrides of every case
  int threads = 0;
};

Property read_property(const TomlSection& t, const fs::path& suite_file,
                       std::map<std::string, IntervalForm>& interval) {
  Property p;
  p.where = t.where("");
  p.type = t.choice("type", property_types(), "");
  p.name = t.string("name", p.type);
  if (t.has("verify")) {
    if (p.name.empty() || p.name == "." || p.name == ".." ||
        p.name.find_first_of("/\\") != std::string::npos)
      t.fail("name", "names the folder verify/<name>/: no '/', '\\', '.' or '..'");
    IntervalForm& f = interval[p.name];
    f.problem = resolve_scenario(t, "verify", suite_file);
    if (t.has("verify_set")) f.set = t.strings("verify_set");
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

double controller_rho(const fs::path& scenario, const std::vector<std::string>& overrides) {
  const TomlDocument doc = TomlDocument::load(scenario, overrides);
  const auto c = doc.root().optional_section("controller");
  return c && c->has("rho") ? c->number("rho") : kNaN;
}

/// Simulates one case (values + optional horizon) and checks every property.
json evaluate_case(const Suite& s, const CaseValues& values, double t_end) {
  std::vector<std::string> extra = s.set;
  if (t_end > 0) extra.push_back("sim.t_end=" + number_text(t_end));
  const auto overrides = case_overrides(s.parameters, values, extra);
  const RunData run = run_case(s.scenario, overrides);
  return analysis::evaluate_case(s.properties, values, run, controller_rho(s.scenario, overrides));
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
    s.properties.push_back(read_property(p, file, s.interval));
}

/// A scenario checked as it is (docs/check.md, "A simulate scenario"): by default its
/// initial state varies by +- [check] radius, and the SMC's (2.5) reaching time and sigma
/// zone are checked (a diverged run fails every property).
void scenario_defaults(const TomlSection& root, const std::optional<TomlSection>& t,
                       const SuiteRunOptions& o, Suite& s) {
  const Scenario sc = load_scenario(o.suite, o.overrides);
  const double radius = t ? t->positive("radius", 0.1) : 0.1;
  const std::string where = o.suite.string() + ": check.radius";
  if (s.parameters.empty()) s.parameters = analysis::initial_state_box(sc.x0, radius, where);
  if (!s.properties.empty()) return;
  const auto ctl = root.section("controller");
  const bool smc = sc.controller_type == "smc" || sc.controller_type == "smc_equivalent_adaptive";
  if (!smc)
    root.fail("check", "no default property for controller type \"" + sc.controller_type +
                           "\": add [[check.property]] tables (docs/check.md)");
  const bool bound = sc.controller_type == "smc" && ctl.string("gain", "bound") == "bound";
  const double zone = t ? t->positive("zone", 0.05) : 0.05;
  s.properties = analysis::default_smc_properties(bound, zone, sc.settings.t_end, where,
                                                  o.suite.string() + ": check.zone");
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
      analysis::validate(p, run.result.recording, run.setup.dof, rho);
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

/// Runs the property's interval form with the code of `asmc verify` (in this process, as
/// `asmc reproduce` does): its outputs are staged under verify/<name>/ of `out`; returns the
/// verdict (certified / refuted / undecided).
std::string interval_verdict(const Property& p, const IntervalForm& f, OutputDir& out,
                             const fs::path& out_dir) {
  VerifyOptions o;
  o.problem = f.problem;
  o.overrides = f.set;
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

using analysis::Failure;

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
json property_summary(const Suite& s, std::size_t k, const std::vector<json>& results,
                      bool complete, OutputDir& out, const fs::path& out_dir) {
  const Property& p = s.properties[k];
  const analysis::PropertySummary sum = analysis::summarize_property(k, results);
  json interval;
  std::string v;
  if (const auto it = s.interval.find(p.name); it != s.interval.end() && complete) {
    v = interval_verdict(p, it->second, out, out_dir);
    interval = {{"problem", it->second.problem.filename().string()},
                {"verdict", v},
                {"report", "verify/" + p.name + "/report.json"}};
  }
  return {{"name", p.name},
          {"type", p.type},
          {"failures", sum.failures},
          {"worst_margin", finite_or_null(sum.worst_margin)},
          {"worst_case", sum.worst_case},
          {"worst_value", sum.worst_value},
          {"interval", interval},
          {"verdict", analysis::property_verdict(sum.failures, v)}};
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
  const analysis::CaseEvaluator evaluate = [&s](const CaseValues& v, double t_end) {
    return evaluate_case(s, v, t_end);
  };
  bool complete = analysis::run_cases(s, evaluate, threads, results, progress.callback(),
                                      o.suite.string() + ": parameter");
  if (!ranks.root()) return 0;  // rank 0 gathered the results and writes the outputs
  OutputDir& out = *staged;
  const Failure failure = analysis::shrink_first_failure(s, results, threads, evaluate, complete);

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
    report["properties"].push_back(property_summary(s, k, results, complete, out, o.out));
  const bool found = failure.found() && complete;
  report["status"] = !complete ? "partial" : (found ? "failed" : "passed");
  report["counterexample"] = nullptr;
  if (found) report["counterexample"] = write_counterexample(s, failure, results, out);
  std::ofstream(out.file("report.json")) << report.dump(2) << "\n";
  write_cases_csv(out.file("cases.csv"), s, results);
  write_report_md(out.file("report.md"), s, report, failure, complete, done);
  for (const auto& form : s.interval)  // a folder replaces a folder: drop the older one first
    if (complete) fs::remove_all(o.out / "verify" / form.first);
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
