// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <fstream>
#include <iostream>
#include <numeric>
#include <optional>
#include <sstream>

#include "asmc/analysis/run_units.hpp"
#include "asmc/analysis/sweep.hpp"
#include "asmc/app/check.hpp"
#include "asmc/app/command.hpp"
#include "asmc/app/progress.hpp"
#include "asmc/app/quote.hpp"
#include "asmc/app/run_metrics.hpp"
#include "asmc/app/suite.hpp"
#include "asmc/common/errors.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace asmc::app {
namespace {

using analysis::kMaxSweepRuns;
using analysis::sweep_metric_names;

struct Series {
  std::string label;
  std::vector<std::string> set;
};

struct Sweep {
  std::string name, text, method;
  fs::path scenario;
  std::vector<ParameterSpec> parameters;
  std::vector<Series> series;
  std::vector<std::string> metrics, set;
  std::size_t samples = 0;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string figure_metric;
  bool log_y = false;
  std::vector<CaseValues> points;  // parameter values of each point (same for every series)
};

Sweep read_sweep(const SuiteRunOptions& o) {
  const TomlDocument doc = TomlDocument::load(o.suite, o.overrides);
  const TomlSection root = doc.root();
  Sweep s;
  s.name = root.string("name", o.suite.stem().string());
  s.scenario = resolve_scenario(root, "scenario", o.suite);
  s.method = root.choice("method", {"grid", "lhs"}, "grid");
  s.seed = static_cast<std::uint64_t>(root.integer("seed", 1));
  s.threads = checked_threads(root.integer("threads", -1), root.where("threads"));
  if (root.has("set")) s.set = root.strings("set");
  s.parameters = read_parameters(root, true);
  if (s.parameters.empty()) root.fail("parameter", "missing (at least one [[parameter]] table)");
  for (const auto& p : s.parameters)
    if (p.vector) throw InputError(p.where + ".low", "a sweep parameter must be a number key");
  if (s.method == "lhs") {
    s.samples = static_cast<std::size_t>(root.integer_in("samples", 16, 1, kMaxSweepRuns));
    for (const auto& p : s.parameters)
      if (!p.values.empty())
        throw InputError(p.where + ".values", "a Latin hypercube needs low/high, not values");
  } else if (root.has("samples")) {
    root.fail("samples", "only for method = \"lhs\" (a grid has steps per parameter)");
  }
  s.metrics = root.has("metrics") ? root.strings("metrics") : sweep_metric_names();
  if (s.metrics.empty()) root.fail("metrics", "empty (name at least one metric, or leave it out)");
  for (const auto& m : s.metrics)
    if (std::find(sweep_metric_names().begin(), sweep_metric_names().end(), m) ==
        sweep_metric_names().end())
      root.fail("metrics", "unknown metric '" + m + "'");
  for (const TomlSection& t : root.sections("series")) {
    Series x{t.string("label"), t.has("set") ? t.strings("set") : std::vector<std::string>{}};
    for (const auto& y : s.series)
      if (y.label == x.label) t.fail("label", "two series labelled '" + x.label + "'");
    s.series.push_back(x);
  }
  if (s.series.empty()) s.series.push_back({"run", {}});
  s.figure_metric = s.metrics.front();
  if (auto f = root.optional_section("figure")) {
    s.figure_metric = f->choice("metric", s.metrics, s.metrics.front());
    s.log_y = f->boolean("log_y", false);
  }
  doc.finish();

  // the points: a grid (cartesian product, first parameter slowest) or a Latin hypercube
  analysis::SweepPoints points =
      analysis::sweep_points(s.method, s.parameters, s.samples, s.seed, s.series.size());
  if (!points.error.empty()) root.fail(points.error_key, points.error);
  s.points = std::move(points.points);
  std::ostringstream text;
  text << std::ifstream(o.suite).rdbuf();
  s.text = text.str();
  return s;
}

std::vector<std::string> run_overrides(const Sweep& s, std::size_t run) {
  const std::size_t point = run % s.points.size(), series = run / s.points.size();
  std::vector<std::string> extra = s.set;
  extra.insert(extra.end(), s.series[series].set.begin(), s.series[series].set.end());
  return case_overrides(s.parameters, s.points[point], extra);
}

json measure(const Sweep& s, std::size_t run) {
  return analysis::sweep_row(run_case(s.scenario, run_overrides(s, run)), s.metrics);
}

/// gnuplot test that a metrics.csv row belongs to series i: by its run number (column 2),
/// never by comparing its label, whatever characters the label holds.
std::string in_series(const Sweep& s, std::size_t i) {
  const std::size_t n = s.points.size();
  return "$2 >= " + std::to_string(i * n) + " && $2 < " + std::to_string((i + 1) * n);
}

void write_figure(const Sweep& s, OutputDir& out) {
  const std::size_t k = static_cast<std::size_t>(
      std::find(s.metrics.begin(), s.metrics.end(), s.figure_metric) - s.metrics.begin());
  const std::size_t np = s.parameters.size(), metric_col = 4 + np + k;  // 1-based CSV column
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900," << (np == 1 ? 560 : 420 * s.series.size() + 80)
     << " font 'sans,10'\nset termoption noenhanced\nset output 'sweep.png'\n"
     << "set datafile separator ','\nset datafile missing ''\nset grid\n";
  if (s.parameters[0].distribution == "log_uniform") gp << "set logscale x\n";
  gp << "set autoscale xfix\nset xlabel " << gnuplot_quoted(s.parameters[0].key) << "\n";
  if (np == 1) {
    if (s.log_y) gp << "set logscale y\n";
    gp << "set ylabel " << gnuplot_quoted(s.figure_metric) << "\nset key top left\n"
       << "set title " << gnuplot_quoted(s.name + ": " + s.figure_metric) << "\nplot ";
    for (std::size_t i = 0; i < s.series.size(); ++i)
      gp << (i ? ", " : "") << "'metrics.csv' every ::1 using 3:(" << in_series(s, i) << " ? $"
         << metric_col << " : NaN) with linespoints lw 1.5 pt 7 title "
         << gnuplot_quoted(s.series[i].label);
    gp << "\n";
  } else {
    if (s.parameters[1].distribution == "log_uniform") gp << "set logscale y\n";
    if (s.log_y) gp << "set logscale cb\n";
    gp << "set ylabel " << gnuplot_quoted(s.parameters[1].key) << "\nset cblabel "
       << gnuplot_quoted(s.figure_metric) << "\nset multiplot layout " << s.series.size()
       << ",1 title " << gnuplot_quoted(s.name + ": " + s.figure_metric) << "\n";
    for (std::size_t i = 0; i < s.series.size(); ++i)
      gp << "set title " << gnuplot_quoted(s.series[i].label)
         << "\nplot 'metrics.csv' every ::1 using 3:4:(" << in_series(s, i) << " ? $" << metric_col
         << " : NaN) with points pt 5 ps 2.5 palette notitle\n";
    gp << "unset multiplot\n";
  }
  out.file("sweep.png");
  run_gnuplot(gp.str(), out.staging());
}

}  // namespace

namespace {

/// Bad keys or values of the first run of each series: exit 2 before any output.
void preflight_series(const Sweep& s, const SuiteRunOptions& o) {
  try {
    for (std::size_t i = 0; i < s.series.size(); ++i) {
      auto ov = run_overrides(s, i * s.points.size());
      (void)load_scenario(s.scenario, ov);
    }
  } catch (const InputError& e) {
    throw InputError(o.suite.string() + ": parameter/series",
                     std::string("the first run does not load: ") + e.what());
  }
}

/// metrics.csv; returns the number of completed runs.
std::size_t write_metrics_csv(const fs::path& file, const Sweep& s,
                              const std::vector<json>& results) {
  std::size_t done = 0;
  std::ofstream f(file);
  f << "series,run";
  for (const auto& p : s.parameters)
    for (const auto& c : value_columns(p)) f << "," << c;
  f << ",status";
  for (const auto& m : s.metrics) f << "," << m;
  f << "\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].is_null()) continue;
    ++done;
    f << csv_field(s.series[i / s.points.size()].label) << "," << i;
    const auto& point = s.points[i % s.points.size()];
    for (std::size_t k = 0; k < s.parameters.size(); ++k)
      f << value_cells(s.parameters[k], point[k]);
    f << "," << results[i]["status"].get<std::string>();
    for (const auto& v : results[i]["metrics"]) f << "," << value_text(v);
    f << "\n";
  }
  return done;
}

void write_report_md(const fs::path& file, const Sweep& s, const json& report, bool complete,
                     std::size_t done) {
  std::ofstream md(file);
  md << "# asmc sweep: " << s.name << "\n\nScenario `" << s.scenario.filename().string() << "`, "
     << s.method << " of " << s.points.size() << " points x " << s.series.size()
     << " series = " << report["runs"] << " runs";
  if (!complete) md << "; PARTIAL: " << done << " done, continue with --resume";
  md << ". Table: metrics.csv.";
  if (report["figure"].is_string()) md << "\n\n![" << s.figure_metric << "](sweep.png)";
  md << "\n";
}

}  // namespace

int run_sweep(const SuiteRunOptions& o) {
  const Sweep s = read_sweep(o);
  const std::size_t runs = s.points.size() * s.series.size();
  preflight_series(s, o);
  const int threads = worker_threads(o.threads != 0 ? o.threads : s.threads);
  std::ostringstream over;
  for (const auto& x : o.overrides) over << x << "\n";
  std::ostringstream scen;
  scen << std::ifstream(s.scenario).rdbuf();
  const std::string fp = fingerprint({s.text, over.str(), scen.str()});
  std::vector<json> results(runs);
  if (o.resume) results = load_checkpoint(o.out, fp, runs);
  const Ranks ranks = mpi_ranks();
  std::optional<OutputDir> staged;
  if (ranks.root()) staged.emplace(o.out);  // only rank 0 writes
  install_interrupt_handlers();
  Progress progress("asmc sweep: runs", runs, ranks.root());
  const bool complete = analysis::run_units(
      runs, [&s](std::size_t i) { return measure(s, i); }, threads, results, progress.callback(),
      o.suite.string() + ": parameter", "run");
  if (!ranks.root()) return 0;  // rank 0 gathered the results and writes the outputs
  OutputDir& out = *staged;
  const std::size_t done = write_metrics_csv(out.file("metrics.csv"), s, results);
  json report{{"sweep", s.name},        {"scenario", s.scenario.filename().string()},
              {"method", s.method},     {"runs", runs},
              {"completed_runs", done}, {"partial", !complete},
              {"metrics", s.metrics},   {"figure", nullptr}};
  report["series"] = json::array();
  for (const auto& x : s.series) report["series"].push_back({{"label", x.label}, {"set", x.set}});
  report["parameters"] = json::array();
  for (const auto& p : s.parameters) report["parameters"].push_back(p.key);
  if (complete && s.parameters.size() <= 2) {
    write_figure(s, out);
    report["figure"] = "sweep.png";
  }
  std::ofstream(out.file("report.json")) << report.dump(2) << "\n";
  write_report_md(out.file("report.md"), s, report, complete, done);
  const int rc = commit_resumable(out, complete, fp, results, "sweep");
  std::cout << "asmc sweep: " << s.name << ": " << done << "/" << runs << " runs -> "
            << o.out.string() << "\n";
  return rc;
}

}  // namespace asmc::app
