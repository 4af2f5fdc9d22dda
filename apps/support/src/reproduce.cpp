// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/reproduce.hpp"

#include "asmc/app/check.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include "asmc/app/claims.hpp"
#include "asmc/app/command.hpp"
#include "asmc/app/quote.hpp"
#include "asmc/app/reproduce_verify.hpp"
#include "asmc/app/run_report.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/control/pareto.hpp"
#include "asmc/exec/executor.hpp"
#include "asmc/exec/worker_pool.hpp"

namespace fs = std::filesystem;

namespace asmc::app {
namespace {

struct RunSpec {
  std::string name;
  fs::path scenario;
  std::vector<std::string> overrides;
};

struct Series {
  std::string run, column;
  double offset = 0, scale = 1;  // plotted: (value - offset) * scale (panel keys offset, scale)
};

struct FigureSpec {
  std::string file, caption;
  std::vector<std::vector<Series>> panels;
  std::vector<std::string> ylabels;
  double t_min = 0, t_max = 0;  // x range; t_max 0: to the end of the run
};

struct ClaimSpec {
  TomlSection table;
  std::string text, seed, measure, unit, note;
  double lo, hi, partly_lo, partly_hi;
};

struct StudySpec {
  std::string id, title, summary;
  std::vector<RunSpec> runs;
  std::vector<FigureSpec> figures;
  std::vector<ClaimSpec> claims;
};

std::vector<Series> parse_series(const TomlSection& fig, const std::string& key,
                                 const std::vector<std::string>& cols,
                                 const std::string& default_run) {
  std::vector<Series> out;
  for (const auto& c : cols) {
    const auto slash = c.find('/');
    out.push_back(slash == std::string::npos ? Series{default_run, c}
                                             : Series{c.substr(0, slash), c.substr(slash + 1)});
    if (out.back().run.empty()) fig.fail(key, "series '" + c + "' names no run");
  }
  return out;
}

std::pair<double, double> range(const TomlSection& t, const std::string& key,
                                std::pair<double, double> fallback) {
  if (!t.has(key)) return fallback;
  const Eigen::VectorXd v = t.vector(key, 2);
  if (v(0) > v(1)) t.fail(key, "lower end above upper end");
  return {v(0), v(1)};
}

StudySpec parse_study(const TomlSection& s, const fs::path& base, bool quick) {
  StudySpec st;
  st.id = s.string("id");
  st.title = s.string("title");
  st.summary = s.string("summary", "");
  for (const auto& r : s.sections("run")) {
    RunSpec run;
    run.name = r.string("name");
    run.scenario = base / r.string("scenario");
    if (!fs::is_regular_file(run.scenario))
      r.fail("scenario", "no such file " + run.scenario.string());
    if (r.has("set")) run.overrides = r.strings("set");
    if (quick) run.overrides.push_back("sim.t_end=2.0");
    st.runs.push_back(run);
  }
  if (st.runs.empty()) s.fail("run", "a study needs at least one [[study.run]]");
  auto known_run = [&](const std::string& name) {
    return std::any_of(st.runs.begin(), st.runs.end(),
                       [&](const auto& r) { return r.name == name; });
  };
  for (const auto& f : s.sections("figure")) {
    FigureSpec fig;
    fig.file = f.string("file");
    fig.caption = f.string("caption", "");
    const std::string run = f.string("run", st.runs.front().name);
    fig.t_min = f.nonnegative("t_min", 0.0);
    fig.t_max = f.nonnegative("t_max", 0.0);
    if (fig.t_min > 0 && !(fig.t_max > fig.t_min))
      f.fail("t_min", "needs t_max above it (a zoom window [t_min, t_max])");
    const auto panels = f.sections("panel");
    if (panels.empty()) f.fail("panel", "a figure needs at least one [[study.figure.panel]]");
    for (const auto& p : panels) {
      fig.panels.push_back(parse_series(p, "series", p.strings("series"), run));
      const double scale = p.number("scale", 1.0);
      const auto n = static_cast<int>(fig.panels.back().size());
      const Eigen::VectorXd offset =
          p.has("offset") ? p.vector("offset", n) : Eigen::VectorXd(Eigen::VectorXd::Zero(n));
      for (int k = 0; k < n; ++k) {
        fig.panels.back()[static_cast<std::size_t>(k)].offset = offset(k);
        fig.panels.back()[static_cast<std::size_t>(k)].scale = scale;
      }
      fig.ylabels.push_back(p.string("ylabel", ""));
      for (const auto& se : fig.panels.back())
        if (!known_run(se.run)) p.fail("series", "unknown run '" + se.run + "'");
    }
    st.figures.push_back(fig);
  }
  for (const auto& c : s.sections("claim")) {
    ClaimSpec cl{c,
                 c.string("text"),
                 c.string("seed"),
                 c.string("measure"),
                 c.string("unit", ""),
                 c.string("note", ""),
                 0,
                 0,
                 0,
                 0};
    const auto names = measure_names();
    if (std::find(names.begin(), names.end(), cl.measure) == names.end())
      (void)evaluate_measure(cl.measure, c, {});  // throws the list of measures
    // Read (and type-check) every measure parameter now, so finish() knows them.
    for (const char* key : {"run", "other", "column"})
      if (c.has(key) && !known_run(c.string(key)) && std::string(key) != "column")
        c.fail(key, "unknown run '" + c.string(key) + "'");
    if (c.has("column")) (void)c.string("column");
    if (c.has("which")) (void)c.string("which");
    (void)check_claim_precondition(c, {});  // reads precondition, track_tolerance
    if (c.has("metric")) (void)c.string("metric");
    for (const char* key : {"tolerance", "t_from", "t_to"})
      if (c.has(key)) (void)c.number(key);
    std::tie(cl.lo, cl.hi) = range(c, "expect", {0, 0});
    if (!c.has("expect")) c.fail("expect", "missing (the [lo, hi] that reproduces the claim)");
    std::tie(cl.partly_lo, cl.partly_hi) = range(c, "partly", {cl.lo, cl.hi});
    st.claims.push_back(cl);
  }
  return st;
}

/// v in [lo, hi], an end beyond 1e300 in magnitude standing for infinity (TOML numbers of
/// a manifest are finite; a measure can be inf, e.g. "never slides").
bool in_range(double v, double lo, double hi) {
  return (v >= lo || lo <= -1e300) && (v <= hi || hi >= 1e300) && v == v;
}

std::string verdict(const ClaimSpec& c, double v) {
  if (in_range(v, c.lo, c.hi)) return "reproduced";
  if (in_range(v, c.partly_lo, c.partly_hi)) return "partly";
  return "not reproduced";
}

std::string fmt(double v);

/// Why a claim is not (fully) reproduced, for its row: the failed precondition, or where the
/// measured value lies against the range that reproduces it.
std::string verdict_reason(const ClaimSpec& c, const RunCheck& pre, double v) {
  if (!pre.ok) return "run failed: " + pre.reason;
  const std::string range = "[" + fmt(c.lo) + ", " + fmt(c.hi) + "]";
  if (in_range(v, c.lo, c.hi)) return "";
  if (!(v == v)) return "the measure is undefined (NaN)";
  return "measured " + fmt(v) + (v < c.lo ? " is below " : " is above ") + "the reproduced range " +
         range;
}

/// A markdown table cell: '|' would end the cell.
std::string cell(const std::string& text) {
  std::string out;
  for (char ch : text) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

std::string fmt(double v) {
  std::ostringstream os;
  os << std::setprecision(4) << v;
  return os.str();
}

/// The plant-state column an observer estimate (x1_hat<i>, x2_hat<i>) estimates; "" for any
/// other column. Recordings hold t, then x1 (n), then x2 (n).
std::string estimated_state(const RunData& r, const std::string& col) {
  const int n = r.scenario.plant->dof();
  for (int k = 1; k <= 2; ++k) {
    const std::string prefix = "x" + std::to_string(k) + "_hat";
    if (col.rfind(prefix, 0) != 0 || col.size() == prefix.size()) continue;
    const int i = std::atoi(col.c_str() + prefix.size());
    if (i >= 1 && i <= n)
      return r.result.recording.columns()[static_cast<std::size_t>((k - 1) * n + i)];
  }
  return "";
}

/// One panel's plot command: every series a solid line of its own colour, an estimate
/// dashed in the colour of the state it estimates (when that state is in the panel), and the
/// target x1*_i of a plotted position x1_i dotted in that colour.
std::string panel_plot(const std::vector<Series>& panel, const std::map<std::string, RunData>& runs,
                       const std::string& study_dir, const std::string& file) {
  std::map<std::string, int> colour;  // "run/column" -> line colour index
  int next = 1;
  for (const Series& s : panel)
    if (estimated_state(runs.at(s.run), s.column).empty()) colour[s.run + "/" + s.column] = next++;
  std::ostringstream gp;
  gp << "plot ";
  for (std::size_t i = 0; i < panel.size(); ++i) {
    const Series& s = panel[i];
    const RunData& r = runs.at(s.run);
    const Recording& rec = r.result.recording;
    if (!rec.has(s.column))
      throw InputError(file, "run '" + s.run + "' has no column '" + s.column + "'");
    const std::string state = estimated_state(r, s.column);
    const auto own = colour.find(s.run + "/" + (state.empty() ? s.column : state));
    const int lc = own != colour.end() ? own->second : next++;
    gp << (i ? ", " : "") << gnuplot_quoted(study_dir + "/" + s.run + "/trajectory.csv")
       << " every ::1 using 1:(($" << rec.index(s.column) + 1 << " - (" << s.offset << ")) * "
       << s.scale << ") with lines lw 1.1 lc " << lc << (state.empty() ? "" : " dt 2") << " title "
       << gnuplot_quoted(s.run + ": " + s.column);
    const std::size_t j = rec.index(s.column);
    const auto n = static_cast<std::size_t>(r.scenario.plant->dof());
    if (j >= 1 && j <= n && r.scenario.x1_target.size() == static_cast<Eigen::Index>(n))
      gp << ", " << (r.scenario.x1_target(static_cast<Eigen::Index>(j - 1)) - s.offset) * s.scale
         << " with lines lw 1 lc " << lc << " dt 3 title " << gnuplot_quoted(s.column + "*");
  }
  return gp.str() + "\n";
}

/// A caption as a gnuplot title: the words wrapped at `width` characters (a 1000-pixel
/// canvas holds about 150 at 10 pt), each line quoted, joined by "\n".
std::string wrapped_title(const std::string& caption, std::size_t width = 140) {
  std::istringstream words(caption);
  std::string word, line, title;
  auto flush = [&] {
    if (line.empty()) return;
    title += (title.empty() ? "" : ".\"\\n\".") + gnuplot_quoted(line);
    line.clear();
  };
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) flush();
    line += (line.empty() ? "" : " ") + word;
  }
  flush();
  return title.empty() ? gnuplot_quoted("") : title;
}

void draw_figure(const FigureSpec& fig, const std::map<std::string, RunData>& runs,
                 const std::string& study_dir, OutputDir& out) {
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000," << 250 * fig.panels.size() + 70 << " font 'sans,10'\n"
     << "set termoption noenhanced\nset output " << gnuplot_quoted(fig.file)
     << "\nset datafile separator ','\nset grid\n"
     << "set key outside right\n"
     // fixed margins: the panels of one figure share their time axis whatever the key widths
     << "set lmargin at screen 0.09\nset rmargin at screen 0.76\n";
  if (fig.t_max > 0) gp << "set xrange [" << fig.t_min << ":" << fig.t_max << "]\n";
  gp << "set multiplot layout " << fig.panels.size() << ",1 title " << wrapped_title(fig.caption)
     << "\n";
  for (std::size_t p = 0; p < fig.panels.size(); ++p)
    gp << "set ylabel " << gnuplot_quoted(fig.ylabels[p]) << "\n"
       << (p + 1 == fig.panels.size() ? "set xlabel 't [s]'\n" : "unset xlabel\n")
       << panel_plot(fig.panels[p], runs, study_dir, fig.file);
  gp << "unset multiplot\n";
  out.file(fig.file);
  run_gnuplot(gp.str(), out.staging());
}

std::string metric_cell(const nlohmann::json& m, const char* key) {
  return m.contains(key) && m[key].is_number() ? fmt(m[key].get<double>()) : "-";
}

std::string metrics_row(const std::string& run, const Scenario& sc, const nlohmann::json& summary) {
  std::ostringstream row;
  row << "| " << run << " | " << fmt(sc.settings.h) << " | " << stepper_name(sc);
  const nlohmann::json m = summary.value("metrics", nlohmann::json::object());
  for (const char* key :
       {"reaching_time", "settling_time", "total_variation_per_second", "high_frequency_rms",
        "switches_per_second", "sigma_rms", "peak_u", "energy"})
    row << " | " << metric_cell(m, key);
  row << " |\n";
  return row.str();
}

/// --quick caps every horizon, so no run can be asked to track: the precondition shrinks to
/// "no run of the claim diverged" (the report says so).
RunCheck quick_precondition(const TomlSection& c, const std::map<std::string, RunData>& runs) {
  for (const char* key : {"run", "other"}) {
    if (!c.has(key)) continue;
    const auto it = runs.find(c.string(key));
    if (it != runs.end() && it->second.result.diverged)
      return {false, it->first + " diverged: " + it->second.result.message};
  }
  return {};
}

std::string settling_cell(const nlohmann::json& summary) {
  const nlohmann::json m = summary.value("metrics", nlohmann::json::object());
  return m.contains("settling_time") && m["settling_time"].is_number()
             ? fmt(m["settling_time"].get<double>())
             : "never";
}

/// The run table's leg-stroke cell of a hexapod run: "in stroke", or where it leaves it.
std::string leg_stroke_cell(const nlohmann::json& summary) {
  if (!summary.contains("leg_stroke")) return "-";
  const nlohmann::json& s = summary["leg_stroke"];
  if (!s["out_of_stroke"].get<bool>())
    return "in stroke [" + fmt(s["leg_length_min"].get<double>()) + ", " +
           fmt(s["leg_length_max"].get<double>()) + "] m";
  return "**out of stroke**: leg " + std::to_string(s["first_leg"].get<int>()) + " at " +
         fmt(s["first_time"].get<double>()) + " s, worst " +
         fmt(1e3 * s["worst_excess"].get<double>()) + " mm (leg " +
         std::to_string(s["worst_leg"].get<int>()) + "), " +
         std::to_string(s["out_of_stroke_samples"].get<long>()) + " of " +
         std::to_string(s["samples"].get<long>()) + " samples";
}

/// A [[pareto]] entry of the manifest: the inputs of 3.2.3 and the optimum the seed prints.
struct ParetoSpec {
  std::string name;
  ParetoParams params;
  double seed_p1, seed_p2;
};

std::vector<ParetoSpec> parse_pareto(const TomlSection& root) {
  std::vector<ParetoSpec> out;
  if (!root.has("pareto")) return out;
  for (const auto& t : root.sections("pareto")) {
    ParetoSpec p;
    p.name = t.string("name");
    p.params.p0 = t.positive("p0", 0.2);
    p.params.eps = t.positive("eps", 0.5);
    p.params.alpha = t.positive("alpha", 50);
    p.params.xi_plus = t.nonnegative("xi_plus", 10);
    p.params.gamma = t.positive("gamma", 70);
    p.params.L_f = t.nonnegative("L_f", 20);
    p.params.n = static_cast<int>(t.positive_integer("n", 2));
    p.seed_p1 = t.number("seed_p1", std::nan(""));
    p.seed_p2 = t.number("seed_p2", std::nan(""));
    out.push_back(p);
  }
  return out;
}

/// The Pareto optimum of 3.2.3 for each entry, in two readings of the printed r4 (E17).
std::string pareto_table(const std::vector<ParetoSpec>& specs) {
  if (specs.empty()) return "";
  std::ostringstream md;
  md << "## Pareto optimum of 3.2.3 (Tables 1-2)\n\nReading used (docs/control.md, E17): p2 = "
        "1 - p0 - p1 (3.28); F1, F2 with r1..r6 of (3.16)-(3.17), the factor E = eps^(10/27) in "
        "r2 and r5; the optimum is the point of the Pareto set of (F1, F2) over p1 in (0, 1 - p0) "
        "nearest (Euclidean, unscaled) to the utopia point; e2+ = 2 / F1(p1opt), mu = "
        "F2(p1opt). Table 1 prints p1 = p2 = 1 (p0 + p1 + p2 = 2.2, E16): its row is the optimum "
        "the method would give for Table 1's other constants.\n\n"
        "| inputs | r4 | p1opt | p2opt | seed p1opt | seed p2opt | e2+ = 2/F1 | mu = F2 |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& s : specs)
    for (const R4Form form : {R4Form::FromProof, R4Form::Printed}) {
      ParetoParams p = s.params;
      p.r4_form = form;
      const ParetoResult r = compute_pareto(p);
      md << "| " << s.name << ": p0 " << fmt(p.p0) << ", eps " << fmt(p.eps) << ", alpha "
         << fmt(p.alpha) << ", xi+ " << fmt(p.xi_plus) << ", gamma " << fmt(p.gamma) << ", L_f "
         << fmt(p.L_f) << ", n " << p.n << " | "
         << (form == R4Form::FromProof ? "(10/27) eps gamma sqrt(p1/2) (proof)"
                                       : "gamma eps sqrt(210)/27 sqrt(p1) (printed)")
         << " | " << fmt(r.optimum.p1) << " | " << fmt(r.optimum.p2) << " | "
         << (s.seed_p1 == s.seed_p1 ? fmt(s.seed_p1) : "-") << " | "
         << (s.seed_p2 == s.seed_p2 ? fmt(s.seed_p2) : "-") << " | " << fmt(2 / r.optimum.F1)
         << " | " << fmt(r.optimum.F2) << " |\n";
    }
  return md.str() + "\n";
}

/// The manifest, parsed and validated before anything runs (bad input writes nothing).
struct Manifest {
  std::string title;
  std::vector<StudySpec> studies;
  std::vector<VerificationSpec> verifications;
  std::vector<SingularityMapSpec> maps;
  std::vector<fs::path> suites;  // property suites (docs/check.md), run without --only
  std::vector<ParetoSpec> pareto;
};

Manifest load_manifest(const ReproduceOptions& opt) {
  const TomlDocument doc = TomlDocument::load(opt.manifest);
  const TomlSection root = doc.root();
  const fs::path base = opt.manifest.parent_path();
  Manifest m;
  m.title = root.string("title", "asmc reproduce");
  for (const auto& s : root.sections("study")) {
    StudySpec st = parse_study(s, base, opt.quick);
    if (opt.only.empty() || std::find(opt.only.begin(), opt.only.end(), st.id) != opt.only.end())
      m.studies.push_back(std::move(st));
  }
  m.verifications = parse_verifications(root, base, opt.out, opt.only);
  m.maps = parse_singularity_maps(root, base, opt.only, opt.quick);
  if (root.has("suites"))
    for (const auto& f : root.strings("suites")) m.suites.push_back(base / f);
  m.pareto = parse_pareto(root);
  doc.finish();
  if (m.studies.empty() && m.verifications.empty() && m.maps.empty())
    throw InputError("--only", "no study of " + opt.manifest.string() + " matches");
  for (const auto& st : m.studies)
    for (const auto& r : st.runs) (void)load_scenario(r.scenario, r.overrides);
  return m;
}

struct ClaimTally {
  int reproduced = 0, partly = 0, not_reproduced = 0;
};

/// Progress over the runs of every study, on a terminal only.
struct RunProgress {
  int total = 0, shown = -1;
  void show(int done) {
    if (!show_progress() || done == shown) return;
    shown = done;
    std::cerr << "\r[" << done << "/" << total << "] runs simulated" << std::flush;
  }
};

/// One row of a study's run table (the leg-stroke cell for hexapod runs).
std::string run_row(const RunSpec& r, const RunData& data, const nlohmann::json& summary,
                    const fs::path& base) {
  std::ostringstream row;
  row << "| " << r.name << " | `" << fs::relative(r.scenario, base).string() << "` | "
      << data.scenario.controller_type << " | " << to_string(data.scenario.settings.mode) << " | "
      << fmt(data.scenario.settings.h) << " | " << stepper_name(data.scenario) << " | "
      << data.result.counters.steps << " | " << data.result.counters.rhs_calls << " | "
      << fmt(data.result.wall_time_s) << " | " << fmt(summary["final_error"].get<double>()) << " | "
      << settling_cell(summary) << " | " << fmt(data.result.max_abs_u)
      << (data.result.diverged ? " (diverged: " + data.result.message + ")" : "") << " |";
  if (data.scenario.hexapod) row << " " << leg_stroke_cell(summary) << " |";
  row << "\n";
  return row.str();
}

std::string run_table(const std::string& rows, bool hexapod_runs) {
  std::ostringstream md;
  md << "| run | scenario | controller | mode | h [s] | stepper | steps | RHS calls | wall [s] | "
        "final error | settling [s] | max abs u |"
     << (hexapod_runs ? " leg stroke |" : "")
     << "\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
     << (hexapod_runs ? " --- |" : "") << "\n"
     << rows;
  if (hexapod_runs)
    md << "\nLeg stroke: every recorded pose's leg lengths (4.6) against the actuators' "
          "stroke [leg_length_min, leg_length_max] (docs/hexapod.md, \"Leg strokes\"); a "
          "hexapod run without a table value uses the default +-14.1 mm about the home leg "
          "lengths.\n";
  return md.str();
}

/// The claims of one study: their rows (also appended to the report's claims table).
std::string claim_rows(const StudySpec& st, const std::map<std::string, RunData>& runs, bool quick,
                       ClaimTally& tally, std::ostringstream& claims_md) {
  std::ostringstream md;
  md << "| claim | the seed says | asmc measures | verdict |\n| --- | --- | --- | --- |\n";
  for (const auto& c : st.claims) {
    const MeasureValue mv = evaluate_measure(c.measure, c.table, runs);
    const RunCheck pre =
        quick ? quick_precondition(c.table, runs) : check_claim_precondition(c.table, runs);
    const std::string v = pre.ok ? verdict(c, mv.value) : "not reproduced";
    const std::string reason = verdict_reason(c, pre, mv.value);
    (v == "reproduced" ? tally.reproduced : v == "partly" ? tally.partly : tally.not_reproduced)++;
    std::string measured = fmt(mv.value) + (c.unit.empty() ? "" : " " + c.unit) + " (" + mv.detail +
                           "; reproduced in [" + fmt(c.lo) + ", " + fmt(c.hi) + "])";
    std::string why =
        (reason.empty() ? "" : " (" + reason + ")") + (c.note.empty() ? "" : " " + c.note);
    const std::string row = cell(c.text) + " | " + cell(c.seed) + " | " + cell(measured) + " | **" +
                            v + "**" + cell(why) + " |\n";
    md << "| " << row;
    claims_md << "| " << st.id << " | " << row;
  }
  md << "\n";
  return md.str();
}

/// Every run of every study, simulated on the executor's workers: each run is its own
/// scenario and result slot, so the results are those of one run after another. Indexed
/// [study][run].
std::vector<std::vector<RunData>> simulate_studies(const Manifest& m, int threads,
                                                   RunProgress& progress) {
  std::vector<std::pair<std::size_t, std::size_t>> index;  // (study, run) of each unit
  for (std::size_t s = 0; s < m.studies.size(); ++s)
    for (std::size_t r = 0; r < m.studies[s].runs.size(); ++r) index.emplace_back(s, r);
  std::vector<std::optional<RunData>> slots(index.size());
  // the workers simulate, the calling thread shows the progress
  const int workers = std::min(exec::worker_threads(threads), static_cast<int>(index.size()));
  exec::WorkerPool pool(std::max(1, workers));
  pool.run(
      index.size(),
      [&](std::size_t k) {
        const RunSpec& r = m.studies[index[k].first].runs[index[k].second];
        RunData data{load_scenario(r.scenario, r.overrides), {}};
        data.result = simulate_scenario(data.scenario);
        slots[k] = std::move(data);
      },
      [&](std::size_t finished) { progress.show(static_cast<int>(finished)); },
      std::chrono::milliseconds(200));
  std::vector<std::vector<RunData>> out(m.studies.size());
  for (std::size_t k = 0; k < index.size(); ++k)
    out[index[k].first].push_back(std::move(*slots[k]));
  return out;
}

/// Writes one study (its runs, figures and claims) from its simulated runs; returns its
/// report section. `failures` counts diverged runs.
std::string run_study(const StudySpec& st, std::vector<RunData>& simulated,
                      const ReproduceOptions& opt, OutputDir& out, int& failures, ClaimTally& tally,
                      std::ostringstream& claims_md) {
  std::ostringstream md;
  std::map<std::string, RunData> runs;
  md << "\n## " << st.id << " " << st.title << "\n\n";
  if (!st.summary.empty()) md << st.summary << "\n\n";
  std::string rows;
  bool hexapod_runs = false;
  std::ostringstream metrics_md;
  metrics_md << "Chattering and performance metrics (control/metrics.hpp, docs/simulate.md): "
                "steady window from the reaching time + 0.1 s, high-frequency RMS above a "
                "tenth of the sampling rate 1/h, on the recorded samples.\n\n"
                "| run | h [s] | stepper | reaching [s] | settling [s] | TV(u)/s | HF RMS(u) | "
                "switches/s | RMS sigma | peak abs u | energy |\n"
                "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t k = 0; k < st.runs.size(); ++k) {
    const RunSpec& r = st.runs[k];
    RunData& data = simulated[k];
    const auto summary =
        write_run(out, "runs/" + st.id + "/" + r.name + "/", data.scenario, data.result, false);
    if (data.result.diverged) ++failures;
    rows += run_row(r, data, summary, opt.manifest.parent_path());
    if (data.scenario.hexapod) {
      hexapod_runs = true;
      if (const std::string w = leg_stroke_warning(summary); !w.empty())
        std::cerr << (show_progress() ? "\n" : "") << "asmc reproduce: warning: " << st.id << "/"
                  << r.name << ": " << w << "\n";
    }
    metrics_md << metrics_row(r.name, data.scenario, summary);
    runs.emplace(r.name, std::move(data));
  }
  md << run_table(rows, hexapod_runs) << "\n" << metrics_md.str() << "\n";
  for (const auto& fig : st.figures) {
    draw_figure(fig, runs, "runs/" + st.id, out);
    md << "![" << fig.caption << "](" << fig.file << ")\n\n*" << fig.file << ": " << fig.caption
       << "*\n\n";
  }
  if (!st.claims.empty()) md << claim_rows(st, runs, opt.quick, tally, claims_md);
  return md.str();
}

std::string suites_section(const Manifest& m, const ReproduceOptions& opt) {
  if (!opt.only.empty() || m.suites.empty()) return {};
  std::ostringstream md;
  md << "## Property suites (asmc check)\n\n| suite | property | type | failures | "
        "worst margin | verdict |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const auto& f : m.suites) {
    const std::string sub = "suites/" + f.stem().string();
    md << check_suite_rows(f, opt.out / sub, sub);
  }
  md << "\n";
  return md.str();
}

}  // namespace

int run_reproduce(const ReproduceOptions& opt) {
  const Manifest m = load_manifest(opt);
  OutputDir out(opt.out);
  std::ostringstream md, claims_md;
  int failures = 0;
  RunProgress progress;
  for (const auto& st : m.studies) progress.total += static_cast<int>(st.runs.size());
  ClaimTally tally;
  claims_md << "| study | claim | the seed says | asmc measures | verdict |\n| --- | --- | --- | "
               "--- | --- |\n";
  std::vector<std::vector<RunData>> simulated = simulate_studies(m, opt.threads, progress);
  if (show_progress()) std::cerr << "\n";
  for (std::size_t s = 0; s < m.studies.size(); ++s)
    md << run_study(m.studies[s], simulated[s], opt, out, failures, tally, claims_md);
  VerificationTally vtally;
  md << run_verifications(m.verifications, out, vtally);
  md << run_singularity_maps(m.maps, out);
  const std::string suites_md = suites_section(m, opt);
  std::ofstream report(out.file("report.md"));
  report << "# " << m.title << "\n\nGenerated by `asmc reproduce --out " << opt.out.string() << "`"
         << (opt.quick ? " --quick (every horizon capped at 2 s: a smoke run, not the study; claim "
                         "preconditions reduced to 'no divergence')"
                       : "")
         << " from `" << opt.manifest.string()
         << "`. Each run's data is under `runs/<study>/<run>/` "
         << "(trajectory.csv, summary.json).\n\n## Claims\n\n"
         << tally.reproduced << " reproduced, " << tally.partly << " partly, "
         << tally.not_reproduced << " not reproduced."
         << (m.verifications.empty() ? std::string()
                                     : " Interval verification: " + std::to_string(vtally.agree) +
                                           " of " + std::to_string(m.verifications.size()) +
                                           " verdicts as expected (section at the end).")
         << "\n\n"
         << claims_md.str() << "\n"
         << suites_md << (opt.only.empty() ? pareto_table(m.pareto) : std::string()) << md.str();
  report.close();
  out.commit();
  std::cout << "asmc reproduce: " << m.studies.size() << " studies, " << progress.total
            << " runs; claims: " << tally.reproduced << " reproduced, " << tally.partly
            << " partly, " << tally.not_reproduced << " not reproduced -> "
            << (opt.out / "report.md").string() << "\n";
  return failures ? 3 : 0;
}

}  // namespace asmc::app
