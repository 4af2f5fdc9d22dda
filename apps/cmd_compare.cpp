// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc compare SCENARIO.toml --out DIR [--set key=value]...`: the Filippov (2.30) and the
// Utkin (2.35) solution of one formula-defined discontinuous system from the same initial
// state, event-driven (filippov/). Output schema: docs/filippov.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "asmc/app/closed_loop_system.hpp"
#include "asmc/app/command.hpp"
#include "asmc/app/output_dir.hpp"
#include "asmc/app/quote.hpp"
#include "asmc/app/run_report.hpp"
#include "asmc/app/toml_reader.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/common/shortest.hpp"
#include "asmc/filippov/comparison.hpp"
#include "asmc/filippov/discrete_relay.hpp"
#include "asmc/filippov/event_driven.hpp"
#include "asmc/filippov/regularization.hpp"

namespace {

namespace fl = asmc::filippov;

/// Limits of one compare run (docs/filippov.md, "Limits"; docs/trust.md): samples over
/// [t0, t_end] held in memory (both runs), steps of max_dt, events, and the span in units of
/// a regularization width (a relay's switches grow as (t_end - t0) / width).
constexpr double kMaxSamples = 1e6, kMaxSteps = 1e8, kMaxSpanPerWidth = 1e7, kMaxRelaySteps = 1e6;
constexpr long long kMaxEvents = 1000000;
using json = nlohmann::json;

/// A number for messages: 3 significant digits.
std::string estimate(double v) {
  std::ostringstream s;
  s << std::setprecision(3) << v;
  return s.str();
}

/// Bounded work and memory, checked before anything runs: samples of both runs held in
/// memory (time, state vector and flag per sample), steps of max_dt. The message names the
/// key and gives the estimate.
void check_work(const asmc::app::TomlSection& run, const fl::EventDrivenOptions& opt,
                std::size_t states) {
  const double span = opt.t_end - opt.t0;
  const double samples = span / opt.sample_dt;
  const double bytes_per_sample = 2.0 * (48.0 + 8.0 * static_cast<double>(states));
  if (!(samples <= kMaxSamples))
    run.fail("sample_dt", "(t_end - t0) / sample_dt = " + estimate(samples) + " samples (about " +
                              estimate(samples * bytes_per_sample / 1e9) +
                              " GB held for the two runs): more than 1e6 samples over [t0, "
                              "t_end]; raise sample_dt or shorten [t0, t_end]");
  const double steps = opt.max_dt > 0 ? span / opt.max_dt : 0.0;  // no cap: no step count
  if (!(steps <= kMaxSteps))
    run.fail("max_dt", "(t_end - t0) / max_dt = " + estimate(steps) +
                           " steps: more than 1e8 steps of max_dt over [t0, t_end]; raise "
                           "max_dt");
}

struct Options {
  std::string scenario, out;
  std::vector<std::string> overrides;
  bool no_figure = false;
};

struct Loaded {
  std::string name;
  fl::FormulaSystemSpec spec;
  Eigen::VectorXd x0;
  fl::EventDrivenOptions opt;
  std::vector<double> widths;
  double relay_dt = 0;  // [discrete] dt: explicit and implicit Euler relays (0: none)
};

std::vector<fl::FormulaText> formulas(const asmc::app::TomlSection& s, const std::string& key) {
  std::vector<fl::FormulaText> r;
  const auto v = s.strings(key);
  for (std::size_t i = 0; i < v.size(); ++i)
    r.push_back({v[i], s.where(key) + "[" + std::to_string(i) + "]"});
  return r;
}

Loaded load(const Options& o) {
  // a simulate scenario: its SMC closed loop (docs/filippov.md, "A simulate scenario")
  const auto closed = asmc::app::closed_loop_compare_text(o.scenario, o.overrides);
  auto doc = closed ? asmc::app::TomlDocument::parse(*closed, o.scenario + " (closed loop)")
                    : asmc::app::TomlDocument::load(o.scenario, o.overrides);
  const auto root = doc.root();
  Loaded L;
  L.name = root.string("name", std::filesystem::path(o.scenario).stem().string());
  const auto sys = root.section("system");
  L.spec.where = o.scenario;
  L.spec.states = sys.distinct_strings("states");
  L.spec.surfaces = formulas(sys, "surfaces");
  if (sys.has("pieces"))
    sys.fail(
        "pieces",
        "compare needs the input form (system.field and [[inputs]]): Utkin's construction (2.35) "
        "is defined through f(x, u)");
  L.spec.field = formulas(sys, "field");
  if (auto p = root.optional_section("parameters"))
    for (const auto& k : p->keys()) L.spec.parameters.push_back({k, p->number(k)});
  for (const auto& in : root.sections("inputs")) {
    fl::SwitchingInput s;
    s.name = in.string("name");
    const auto last = static_cast<long long>(L.spec.surfaces.size()) - 1;
    s.surface = static_cast<int>(in.integer_in("surface", 0, 0, std::max(0LL, last)));
    s.minus = {in.string("minus"), in.where("minus")};
    s.plus = {in.string("plus"), in.where("plus")};
    L.spec.inputs.push_back(s);
  }
  const auto run = root.section("run");
  L.x0 = run.vector("x0", static_cast<int>(L.spec.states.size()));
  L.opt.t0 = run.number("t0", 0.0);
  L.opt.t_end = run.number("t_end");
  if (!(L.opt.t_end > L.opt.t0)) run.fail("t_end", "must be greater than t0");
  L.opt.sample_dt = run.positive("sample_dt", (L.opt.t_end - L.opt.t0) / 500.0);
  L.opt.abs_tol = run.positive("abs_tol", 1e-12);
  L.opt.rel_tol = run.positive("rel_tol", 1e-12);
  // default: no cap (0), error control and event location decide the steps
  L.opt.max_dt = run.has("max_dt") ? run.positive("max_dt", 0.0) : 0.0;
  L.opt.max_events = run.integer_in("max_events", 100000, 1, kMaxEvents);
  // event detection (docs/filippov.md, "Event detection keys"); defaults: EventDrivenOptions
  L.opt.zeno_window = static_cast<int>(run.integer_in("zeno_window", L.opt.zeno_window, 3, 10000));
  L.opt.zeno_ratio = run.positive("zeno_ratio", L.opt.zeno_ratio);
  if (!(L.opt.zeno_ratio < 1.0)) run.fail("zeno_ratio", "must lie in (0, 1)");
  L.opt.tangency_tol = run.positive("tangency_tol", L.opt.tangency_tol);
  L.opt.touch_tol = run.positive("touch_tol", L.opt.touch_tol);
  L.opt.zeno_continue = run.boolean("zeno_continue", L.opt.zeno_continue);
  L.opt.record_weights = true;  // the lambda and u_eq columns
  L.opt.filippov_sets = true;   // events.json: filippov_set on entries into intersections
  check_work(run, L.opt, L.spec.states.size());
  if (auto reg = root.optional_section("regularization")) {
    const Eigen::VectorXd w = reg->vector("widths");
    for (int i = 0; i < w.size(); ++i) {
      if (!(w(i) > 0)) reg->fail("widths", "must be positive");
      const double per_width = (L.opt.t_end - L.opt.t0) / w(i);
      if (!(per_width <= kMaxSpanPerWidth))
        reg->fail("widths", "(t_end - t0) / width = " + estimate(per_width) + " for width " +
                                estimate(w(i)) +
                                " is more than 1e7 (a relay switches about that often); widen "
                                "the width or shorten [t0, t_end]");
      L.widths.push_back(w(i));
    }
    if (L.spec.surfaces.size() != 1)
      reg->fail("widths", "the regularization experiment needs exactly one surface");
  }
  if (auto d = root.optional_section("discrete")) {
    L.relay_dt = d->positive("dt");
    const double steps = (L.opt.t_end - L.opt.t0) / L.relay_dt;
    if (!(steps <= kMaxRelaySteps))
      d->fail("dt", "(t_end - t0) / dt = " + estimate(steps) +
                        " steps: more than 1e6 (every "
                        "step is kept in memory); raise dt or shorten [t0, t_end]");
    if (L.spec.surfaces.size() != 1) d->fail("dt", "the discrete relays need exactly one surface");
  }
  doc.finish();
  return L;
}

json vec(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}
json num(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

/// events.json of one run: the common event fields (run_report.hpp) and, on sliding entries
/// into an intersection, `filippov_set: {dimension, min, max}` (docs/filippov.md).
json events_with_sets(const fl::EventDrivenResult& r) {
  json a = asmc::app::events_json(r.events);
  for (std::size_t i = 0; i < r.events.size(); ++i)
    if (const auto& s = r.events[i].filippov_set; s && !s->empty)
      a[i]["filippov_set"] = {
          {"dimension", s->dimension}, {"min", vec(s->min)}, {"max", vec(s->max)}};
  return a;
}

/// Sliding entries into an intersection, and those where Filippov's set is more than a point.
json intersections_json(const fl::EventDrivenResult& r) {
  const fl::IntersectionEntries n = fl::intersection_entries(r);
  return {{"entries", n.entries}, {"filippov_set_not_a_point", n.not_a_point}};
}

json run_json(const fl::EventDrivenResult& r, fl::Construction c, double wall_time_s) {
  return {{"status", fl::to_string(r.status)},
          {"selection", c == fl::Construction::Filippov ? "bilinear" : "equivalent_control"},
          {"intersections", intersections_json(r)},
          {"wall_time_s", wall_time_s},
          {"t_final", r.t_final},
          {"x_final", vec(r.x_final)},
          {"sliding_final", r.final_sliding},
          {"zeno_time", num(r.zeno_time)},
          {"zeno_continued", r.zeno_continued},
          {"max_surface_drift", r.max_drift},
          {"counters", asmc::app::counters_json(r.counters)}};
}

/// A CSV cell: the shortest round-trip decimal; empty for NaN (a weight or an equivalent
/// input where the surface is not sliding).
std::string cell(double v) {
  return std::isnan(v) ? std::string() : asmc::shortest_text(v);
}

/// filippov.csv / utkin.csv: t, the states, the sliding mask, lambda_<j> per surface (the
/// weight while j slides, blank otherwise) and u_eq_<input> per switching input (the input
/// (1 - lambda) u^- + lambda u^+ of its surface's weight while that surface slides, blank
/// otherwise).
void write_csv(const std::filesystem::path& p, const std::vector<std::string>& names,
               const fl::DiscontinuousSystem& sys, const fl::FormulaSystemSpec& spec,
               const fl::EventDrivenResult& r) {
  std::ofstream f(p);
  f << "t";
  for (const auto& n : names) f << "," << n;
  f << ",sliding";
  const int k = sys.surface_count();
  for (int j = 0; j < k; ++j) f << ",lambda_" << j;
  for (const auto& in : spec.inputs) f << ",u_eq_" << in.name;
  f << "\n";
  Eigen::VectorXd u;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    f << cell(r.t[i]);
    for (int j = 0; j < r.x[i].size(); ++j) f << "," << cell(r.x[i](j));
    f << "," << r.sliding[i];
    const Eigen::VectorXd& l = r.lambda[i];
    for (int j = 0; j < k; ++j) f << "," << cell(l(j));
    sys.blended_inputs(r.t[i], r.x[i],
                       l.unaryExpr([](double v) { return std::isnan(v) ? 0.0 : v; }), u);
    for (std::size_t a = 0; a < spec.inputs.size(); ++a)
      f << ","
        << (std::isnan(l(spec.inputs[a].surface)) ? std::string() : cell(u(static_cast<int>(a))));
    f << "\n";
  }
}

/// difference.csv on the common sample grid (fl::common_samples).
void write_difference(const std::string& path, const std::vector<std::string>& names,
                      const fl::EventDrivenResult& F, const fl::EventDrivenResult& U) {
  std::ofstream f(path);
  f << "t";
  for (const auto& n : names) f << ",d" << n;
  f << ",norm\n";
  const std::size_t ns = fl::common_samples(F, U);
  for (std::size_t i = 0; i < ns; ++i) {
    const Eigen::VectorXd d = F.x[i] - U.x[i];
    f << cell(F.t[i]);
    for (int j = 0; j < d.size(); ++j) f << "," << cell(d(j));
    f << "," << cell(d.norm()) << "\n";
  }
}

/// regularization.csv and its summary entries: hysteresis and boundary-layer runs of each
/// width against the Filippov and Utkin final states.
json write_regularization(const std::string& path, const fl::DiscontinuousSystem& sys,
                          const Loaded& L, const fl::EventDrivenResult& F,
                          const fl::EventDrivenResult& U) {
  json reg = json::array();
  std::ofstream f(path);
  f << "width,hysteresis_to_filippov,hysteresis_to_utkin,boundary_layer_to_filippov,"
    << "boundary_layer_to_utkin\n";
  for (const auto& r :
       fl::regularization_study(sys, L.x0, L.widths, L.opt.t0, L.opt.t_end, F.x_final, U.x_final)) {
    f << cell(r.width) << "," << cell(r.hysteresis_to_filippov) << ","
      << cell(r.hysteresis_to_utkin) << "," << cell(r.boundary_layer_to_filippov) << ","
      << cell(r.boundary_layer_to_utkin) << "\n";
    reg.push_back({{"width", r.width},
                   {"hysteresis_x_final", vec(r.hysteresis.x_final)},
                   {"hysteresis_switches", r.hysteresis.switches},
                   {"boundary_layer_x_final", vec(r.boundary_layer.x_final)},
                   {"hysteresis_to_filippov", r.hysteresis_to_filippov},
                   {"hysteresis_to_utkin", r.hysteresis_to_utkin},
                   {"boundary_layer_to_filippov", r.boundary_layer_to_filippov},
                   {"boundary_layer_to_utkin", r.boundary_layer_to_utkin}});
  }
  return reg;
}

/// relay_<scheme>.csv (t, states, lambda, h) and the summary entry of one discrete relay.
json write_relay(asmc::app::OutputDir& out, const fl::DiscontinuousSystem& sys, const Loaded& L,
                 fl::RelayScheme scheme) {
  const auto r = fl::integrate_discrete_relay(sys, scheme, L.x0, L.opt.t0, L.opt.t_end, L.relay_dt);
  const std::string name = fl::to_string(scheme);
  std::ofstream f(out.file("relay_" + name + ".csv"));
  f << "t";
  for (const auto& n : sys.state_names()) f << "," << n;
  f << ",lambda,h\n";
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    f << cell(r.t[k]);
    for (int j = 0; j < r.x[k].size(); ++j) f << "," << cell(r.x[k](j));
    f << "," << cell(r.lambda[k]) << "," << cell(r.surface[k]) << "\n";
  }
  return {{"x_final", vec(r.x_final)},
          {"switches", r.switches},
          {"steps", r.t.size() - 1},
          {"max_abs_h_second_half", fl::max_abs_surface_second_half(r)}};
}

void write_figure(asmc::app::OutputDir& out, const std::vector<std::string>& names,
                  const std::string& name) {
  out.file("compare.png");
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1100," << 300 * (names.size() + 1) << " font 'sans,10'\n"
     << "set output 'compare.png'\nset datafile separator ','\nset key autotitle columnhead\n"
     << "set multiplot layout " << names.size() + 1 << ",1 title "
     << asmc::app::gnuplot_quoted("Filippov vs Utkin: " + name) << "\n"
     << "set grid\n";
  for (std::size_t j = 0; j < names.size(); ++j)
    gp << "set ylabel " << asmc::app::gnuplot_quoted(names[j])
       << "\nplot 'filippov.csv' using 1:" << j + 2
       << " with lines lw 2 title 'Filippov', 'utkin.csv' using 1:" << j + 2
       << " with lines lw 2 dt 2 title 'Utkin'\n";
  gp << "set xlabel 't'\nset ylabel '|x_F - x_U|'\nplot 'difference.csv' using 1:"
     << names.size() + 2
     << " with lines lw 2 lc rgb 'black' title 'difference (norm)'\nunset multiplot\n";
  asmc::app::run_gnuplot(gp.str(), out.staging());
}

/// One event-driven run and its wall time [s].
std::pair<fl::EventDrivenResult, double> timed_run(const fl::DiscontinuousSystem& sys,
                                                   fl::Construction c, const Loaded& L) {
  const auto start = std::chrono::steady_clock::now();
  auto r = fl::integrate_event_driven(sys, c, L.x0, L.opt);
  return {std::move(r),
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
}

int run(const Options& o) {
  const Loaded L = load(o);
  const auto sys =
      fl::make_formula_system(L.spec);  // formula errors: InputError with file, key, column
  const auto aff = fl::affinity_of(L.spec);
  const auto [F, wall_F] = timed_run(*sys, fl::Construction::Filippov, L);
  const auto [U, wall_U] = timed_run(*sys, fl::Construction::Utkin, L);
  const auto names = sys->state_names();

  asmc::app::OutputDir out(o.out);
  write_csv(out.file("filippov.csv"), names, *sys, L.spec, F);
  write_csv(out.file("utkin.csv"), names, *sys, L.spec, U);
  write_difference(out.file("difference.csv"), names, F, U);
  const auto [maxd, maxd_t] = fl::max_difference(F, U, L.opt.t0);
  {
    std::ofstream f(out.file("events.json"));
    f << json{{"filippov", events_with_sets(F)}, {"utkin", events_with_sets(U)}}.dump(2) << "\n";
  }
  json summary = {{"scenario", L.name},
                  {"file", o.scenario},
                  {"states", names},
                  {"affine_in_u", aff.jointly_affine},
                  {"nonaffine", aff.nonaffine},
                  {"filippov", run_json(F, fl::Construction::Filippov, wall_F)},
                  {"utkin", run_json(U, fl::Construction::Utkin, wall_U)},
                  {"max_pointwise_difference", maxd},
                  {"max_difference_at", maxd_t},
                  {"final_difference", (F.x_final - U.x_final).norm()}};
  if (!L.widths.empty())
    summary["regularization"] = write_regularization(out.file("regularization.csv"), *sys, L, F, U);
  if (L.relay_dt > 0)
    summary["discrete_relay"] = {
        {"dt", L.relay_dt},
        {"explicit_euler", write_relay(out, *sys, L, fl::RelayScheme::ExplicitEuler)},
        {"implicit_euler", write_relay(out, *sys, L, fl::RelayScheme::ImplicitEuler)}};
  {
    std::ofstream f(out.file("summary.json"));
    f << summary.dump(2) << "\n";
  }
  if (!o.no_figure) write_figure(out, names, L.name);
  out.commit();
  std::cout << "asmc compare: " << L.name << ": Filippov " << fl::to_string(F.status) << " ("
            << F.counters.crossings << " crossings, " << F.counters.entries << " entries, "
            << F.counters.exits << " exits), Utkin " << fl::to_string(U.status)
            << "; affine in u: " << (aff.jointly_affine ? "yes" : "no")
            << "; max |x_F - x_U| = " << asmc::shortest_text(maxd) << " -> " << o.out << "\n";
  if (F.status != fl::RunStatus::Completed || U.status != fl::RunStatus::Completed) {
    std::cerr << "asmc compare: a run stopped before t_end (" << fl::to_string(F.status) << ", "
              << fl::to_string(U.status) << "): results written, see summary.json\n";
    return 3;
  }
  return 0;
}

const bool registered = asmc::app::register_command(
    "compare", "Filippov vs Utkin solution of a formula-defined system",
    [](CLI::App& sub) -> asmc::app::Action {
      auto o = std::make_shared<Options>();
      sub.add_option("scenario", o->scenario, "Scenario file (TOML)")->required();
      sub.add_option("--out", o->out, "Output directory")->required();
      sub.add_option("--set", o->overrides, "Override a scenario key: key=value (repeatable)");
      sub.add_flag("--no-figure", o->no_figure, "Skip compare.png");
      return [o] { return run(*o); };
    });

}  // namespace
