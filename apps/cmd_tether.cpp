// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc tether SCENARIO.toml --out DIR [--set key=value]... [--no-figure]`: the flexible
// lumped-mass tether on the sparse implicit stepper beside its rigid-rod limit, and an
// optional convergence study over N and E (docs/flexible-tether.md).
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "asmc/app/command.hpp"
#include "asmc/app/flexible_scenario.hpp"
#include "asmc/app/output_dir.hpp"
#include "asmc/app/run_report.hpp"
#include "asmc/app/toml_reader.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/common/shortest.hpp"
#include "asmc/sim/tether_run.hpp"

namespace {

using asmc::app::TomlSection;

struct Study {
  std::string name, file;
  asmc::FlexibleTetherParameters parameters;
  Eigen::Vector4d angles = Eigen::Vector4d::Zero();
  asmc::TetherRunSettings run;
  std::vector<int> convergence_segments;
  std::vector<double> convergence_moduli;
};

asmc::FlexibleTether make_model(const asmc::FlexibleTetherParameters& p, const std::string& file) {
  try {
    return asmc::FlexibleTether(p);
  } catch (const asmc::InputError& e) {
    throw asmc::InputError(file + ": tether", e.what());
  }
}

Study load(const std::string& path, const std::vector<std::string>& overrides) {
  const auto doc = asmc::app::TomlDocument::load(path, overrides);
  const TomlSection root = doc.root();
  Study s;
  s.file = path;
  s.name = root.string("name", std::filesystem::path(path).stem().string());
  if (const auto t = root.optional_section("tether"))
    s.parameters = asmc::app::read_tether_parameters(*t);
  if (const auto i = root.optional_section("initial"))
    s.angles = Eigen::Vector4d(i->number("alpha", 0), i->number("beta", 0), i->number("dalpha", 0),
                               i->number("dbeta", 0));
  if (!(std::abs(s.angles(1)) < 1.5))
    root.fail("initial.beta", "must lie in (-1.5, 1.5) rad (the out-of-plane angle)");
  auto& g = s.run.integrator;
  const TomlSection sim = root.section("sim");
  g.t_end = sim.positive("t_end");
  g.record_every = sim.positive("record_every", g.t_end / 500);
  if (g.t_end / g.record_every > 1e6)  // rows held in memory (docs/flexible-tether.md)
    sim.fail("record_every", "more than 1e6 recorded rows over t_end; raise record_every");
  g.abs_tol = sim.positive("abs_tol", 1e-8);
  g.rel_tol = sim.positive("rel_tol", 1e-6);
  g.h0 = sim.positive("h0", 1e-4);
  s.run.rigid_reference = sim.boolean("rigid_reference", true);
  if (const auto c = root.optional_section("convergence")) {
    const Eigen::VectorXd n = c->vector("segments");
    if (n.size() == 0) c->fail("segments", "must not be empty");
    for (double v : n) {
      if (!(v >= 1) || v != std::floor(v) || v > 1e6)
        c->fail("segments", "entries must be whole numbers in [1, 1e6]");
      s.convergence_segments.push_back(int(v));
    }
    const Eigen::VectorXd e = c->vector("elastic_modulus");
    if (e.size() == 0) c->fail("elastic_modulus", "must not be empty");
    for (double v : e) {
      if (!(v > 0)) c->fail("elastic_modulus", "entries must be positive");
      s.convergence_moduli.push_back(v);
    }
  }
  doc.finish();
  make_model(s.parameters, path);  // validates the parameters before any output
  for (int n : s.convergence_segments) {
    auto q = s.parameters;
    q.segments = n;
    for (double e : s.convergence_moduli) {
      q.elastic_modulus = e;
      make_model(q, path);
    }
  }
  return s;
}

nlohmann::json summarize(const Study& s, const asmc::FlexibleTether& m,
                         const asmc::TetherRunResult& r) {
  const auto& g = s.run.integrator;
  nlohmann::json j;
  j["scenario"] = s.name;
  j["file"] = s.file;
  j["plant"] = "flexible_tether";
  j["stepper"] = "ros2_klu";
  j["segments"] = m.segments();
  j["beads"] = m.segments() - 1;
  j["states"] = m.size();
  j["t_end"] = g.t_end;
  j["record_every"] = g.record_every;
  j["abs_tol"] = g.abs_tol;
  j["rel_tol"] = g.rel_tol;
  j["steps"] = r.counters.steps;
  j["rejected"] = r.counters.rejected;
  j["rhs_calls"] = r.counters.rhs_calls;
  j["jacobians"] = r.counters.jacobians;
  j["factorizations"] = r.counters.factorizations;
  j["symbolic_analyses"] = r.counters.symbolic_analyses;
  j["wall_time_s"] = r.wall_time_s;
  j["klu_bytes"] = r.klu_bytes;
  j["t_final"] = r.t_final;
  const Eigen::VectorXd last = r.recording.last_row();
  j["angles_final"] = {last(1), last(2), last(3), last(4)};
  j["rigid_reference"] = s.run.rigid_reference;
  if (s.run.rigid_reference) {
    j["max_alpha_error"] = r.max_alpha_error;
    j["max_beta_error"] = r.max_beta_error;
  }
  j["jacobi_drift"] = r.jacobi_drift;
  j["tension_min"] = r.tension_min;
  j["tension_max"] = r.tension_max;
  j["slack_samples"] = r.slack_samples;
  j["diverged"] = r.failed;
  j["partial"] = r.failed;
  j["message"] = r.message;
  return j;
}

void convergence(const Study& s, asmc::app::OutputDir& out, bool figure, nlohmann::json& summary) {
  const auto csv = out.file("convergence.csv");
  std::ofstream f(csv);
  f << "segments,elastic_modulus,max_alpha_error,max_beta_error,jacobi_drift,steps,"
       "factorizations,wall_time_s\n";
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [n, e, r] : asmc::run_tether_convergence(
           s.parameters, s.angles, s.run, s.convergence_moduli, s.convergence_segments)) {
    using asmc::shortest;
    f << n << "," << shortest(e) << "," << shortest(r.max_alpha_error) << ","
      << shortest(r.max_beta_error) << "," << shortest(r.jacobi_drift) << "," << r.counters.steps
      << "," << r.counters.factorizations << "," << shortest(r.wall_time_s) << "\n";
    rows.push_back({{"segments", n},
                    {"elastic_modulus", e},
                    {"max_alpha_error", r.max_alpha_error},
                    {"max_beta_error", r.max_beta_error},
                    {"jacobi_drift", r.jacobi_drift},
                    {"steps", r.counters.steps}});
  }
  f.close();
  summary["convergence"] = rows;
  if (!figure) return;
  const auto png = out.file("convergence.png");  // registered: commit() moves it into DIR
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000,420 font 'sans,10'\nset termoption noenhanced\n"
     << "set output '" << png.filename().string()
     << "'\nset datafile separator ','\nset grid\nset logscale xy\n"
     << "set key outside right\nset xlabel 'segments N'\nset multiplot layout 1,2 title "
     << "'flexible tether vs rigid rod: max angle difference over the run'\n";
  for (const char* col : {"max_alpha_error", "max_beta_error"}) {
    const int c = std::string(col) == "max_alpha_error" ? 3 : 4;
    gp << "set ylabel '" << col << " [rad]'\nplot ";
    for (std::size_t i = 0; i < s.convergence_moduli.size(); ++i) {
      const double e = s.convergence_moduli[i];
      gp << (i ? ", " : "") << "'convergence.csv' every ::1 using 1:($2==" << e << " ? $" << c
         << " : 1/0) with linespoints lw 1.5 title 'E = " << e << " Pa'";
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  asmc::app::run_gnuplot(gp.str(), csv.parent_path());
}

struct Options {
  std::string scenario, out;
  std::vector<std::string> overrides;
  bool no_figure = false;
};

int run(const Options& o) {
  const Study s = load(o.scenario, o.overrides);
  const asmc::FlexibleTether m(s.parameters);
  asmc::app::OutputDir out(o.out);
  const auto r = asmc::run_tether(m, s.angles, s.run);
  const auto csv = out.file("trajectory.csv");
  r.recording.write_csv(csv);
  nlohmann::json summary = summarize(s, m, r);
  if (!o.no_figure && r.recording.rows() > 1) {
    asmc::app::Panel a{"alpha [rad]", {"alpha"}}, b{"beta [rad]", {"beta"}},
        t{"tension [N]", {"tension_carrier", "tension_module", "tension_min", "tension_max"}};
    if (s.run.rigid_reference) {
      a.columns.push_back("rigid_alpha");
      b.columns.push_back("rigid_beta");
    }
    asmc::app::plot_columns(
        csv, r.recording, {a, b, t}, out.file("trajectory.png"),
        s.name + ": flexible tether (N = " + std::to_string(m.segments()) + ")");
  }
  if (!s.convergence_segments.empty() && !r.failed) convergence(s, out, !o.no_figure, summary);
  std::ofstream(out.file("summary.json")) << summary.dump(2) << "\n";
  out.commit();
  std::cout << "asmc tether: " << s.name << ": N = " << m.segments() << ", t = " << r.t_final
            << " s, " << r.counters.steps << " steps (" << r.counters.rejected << " rejected), "
            << r.counters.factorizations << " KLU factorizations, max |alpha - rigid| "
            << r.max_alpha_error << ", max |beta - rigid| " << r.max_beta_error << ", Jacobi drift "
            << r.jacobi_drift << " -> " << o.out << "\n";
  if (r.failed) {
    std::cerr << "asmc tether: " << r.message << " (partial result written, marked partial)\n";
    return 3;
  }
  return 0;
}

const bool registered = asmc::app::register_command(
    "tether", "Simulate the flexible lumped-mass tether (sparse implicit)",
    [](CLI::App& sub) -> asmc::app::Action {
      auto o = std::make_shared<Options>();
      sub.add_option("scenario", o->scenario, "Scenario file (TOML)")->required();
      sub.add_option("--out", o->out, "Output directory")->required();
      sub.add_option("--set", o->overrides, "Override a scenario key: key=value (repeatable)");
      sub.add_flag("--no-figure", o->no_figure, "Skip the figures");
      return [o] { return run(*o); };
    });

}  // namespace
