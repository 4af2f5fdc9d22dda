// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/app/run_report.hpp"

#include "asmc/app/flexible_scenario.hpp"
#include "asmc/app/quote.hpp"
#include "asmc/app/run_metrics.hpp"
#include "asmc/sim/leg_stroke.hpp"

#include <fstream>
#include <sstream>

namespace asmc::app {
namespace {
std::vector<double> to_vector(const Eigen::VectorXd& v) {
  return {v.data(), v.data() + v.size()};
}

/// The monitor's part of summary.json: extremes and the near-singularity events.
nlohmann::json singularity_summary(const Scenario& sc, const SimResult& r) {
  const SingularityTrace tr = trace_singularity(r.recording, sc.monitor->thresholds);
  nlohmann::json j;
  j["length_m"] = sc.monitor->length;
  j["thresholds"] = sc.monitor->thresholds;
  j["sigma_min"] = tr.sigma_min;
  j["t_sigma_min"] = tr.t_sigma_min;
  j["condition_max"] = tr.condition_max;
  j["events"] = nlohmann::json::array();
  for (const auto& e : tr.events)
    j["events"].push_back({{"t", e.t},
                           {"sigma_min", e.sigma_min},
                           {"threshold", e.threshold},
                           {"kind", e.entering ? "below" : "above"}});
  return j;
}
/// The leg-stroke part of summary.json (docs/simulate.md, docs/hexapod.md "Leg strokes").
nlohmann::json leg_stroke_summary(const HexapodParameters& p, const SimResult& r) {
  const LegStrokeTrace tr = trace_leg_stroke(Hexapod(p), p.stroke(), r.recording);
  auto opt = [](bool has, auto v) { return has ? nlohmann::json(v) : nlohmann::json(nullptr); };
  const bool out = tr.out_of_stroke();
  return {{"leg_length_min", tr.stroke.min_length},
          {"leg_length_max", tr.stroke.max_length},
          {"defaulted", !p.leg_stroke.has_value()},
          {"out_of_stroke", out},
          {"samples", tr.samples},
          {"out_of_stroke_samples", tr.out_samples},
          {"first_time", opt(out, tr.first_time)},
          {"first_leg", opt(out, tr.first_leg)},
          {"worst_excess", tr.worst_excess},
          {"worst_leg", opt(out, tr.worst_leg)},
          {"worst_time", opt(out, tr.worst_time)},
          {"leg_length_range", {tr.min_length, tr.max_length}},
          {"warning", leg_stroke_warning(tr)}};
}
}  // namespace

nlohmann::json events_json(const std::vector<filippov::Event>& events) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& e : events)
    a.push_back({{"t", e.t},
                 {"kind", filippov::to_string(e.kind)},
                 {"surface", e.surface},
                 {"x", to_vector(e.x)},
                 {"pattern", e.pattern},
                 {"sliding", e.sliding},
                 {"detail", e.detail}});
  return a;
}

nlohmann::json counters_json(const filippov::Counters& c) {
  return {{"steps", c.steps},
          {"rhs_calls", c.rhs_calls},
          {"crossings", c.crossings},
          {"sliding_entries", c.entries},
          {"sliding_exits", c.exits},
          {"grazings", c.grazings},
          {"non_unique", c.nonunique},
          {"touches", c.touches},
          {"weight_touches", c.weight_touches}};
}

std::string stepper_name(const Scenario& sc) {
  return sc.flexible ? "ros2_klu" : to_string(sc.settings.stepper);
}

nlohmann::json summarize(const Scenario& sc, const SimResult& r) {
  const SimSettings& s = sc.settings;
  const int n = sc.plant->dof();
  nlohmann::json j;
  j["scenario"] = sc.name;
  j["file"] = sc.file;
  j["plant"] = sc.plant_type;
  j["controller"] = sc.controller_type;
  j["mode"] = to_string(s.mode);
  j["stepper"] = stepper_name(sc);
  j["h"] = s.h;
  j["t_end"] = s.t_end;
  j["abs_tol"] = s.abs_tol;
  j["rel_tol"] = s.rel_tol;
  j["substeps"] = s.substeps;
  j["steps"] = r.counters.steps;
  j["rhs_calls"] = r.counters.rhs_calls;
  j["samples"] = r.counters.samples;
  j["wall_time_s"] = r.wall_time_s;
  j["t_final"] = r.t_final;
  j["x_final"] = to_vector(r.x_final);
  j["x1_target"] = to_vector(sc.x1_target);
  j["final_error"] = (r.x_final.head(n) - sc.x1_target).norm();
  j["final_velocity"] = r.x_final.segment(n, n).norm();
  j["max_abs_u"] = r.max_abs_u;
  j["disturbance_bound"] = sc.disturbance_bound;
  j["diverged"] = r.diverged;
  j["partial"] = r.diverged;
  j["message"] = r.message;
  if (const auto m = compute_run_metrics(sc, r)) j["metrics"] = to_json(*m);
  if (s.mode == SimMode::Ideal) {
    const auto& id = r.ideal;
    auto opt = [](double v) { return v >= 0 ? nlohmann::json(v) : nlohmann::json(nullptr); };
    j["ideal"] = {{"status", id.status},
                  {"counters", counters_json(id.counters)},
                  {"events", id.events.size()},
                  {"reaching_time", opt(id.reaching_time)},
                  {"zeno_time", opt(id.zeno_time)},
                  {"max_surface_drift", id.max_surface_drift}};
  }
  if (sc.flexible) j["flexible"] = flexible_summary(*sc.flexible, r.recording);
  if (sc.monitor && r.recording.has("W_sigma_min")) j["singularity"] = singularity_summary(sc, r);
  if (sc.hexapod && r.recording.rows() > 0) j["leg_stroke"] = leg_stroke_summary(*sc.hexapod, r);
  return j;
}

void plot_columns(const std::filesystem::path& csv, const Recording& rec,
                  const std::vector<Panel>& panels, const std::filesystem::path& png,
                  const std::string& title) {
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000," << 260 * panels.size() + 60 << " font 'sans,10'\n"
     << "set termoption noenhanced\nset output " << gnuplot_quoted(png.filename().string()) << "\n"
     << "set datafile separator ','\nset grid\nset key outside right\n"
     << "set multiplot layout " << panels.size() << ",1 title " << gnuplot_quoted(title) << "\n";
  for (std::size_t p = 0; p < panels.size(); ++p) {
    gp << "set ylabel " << gnuplot_quoted(panels[p].ylabel) << "\n";
    gp << (p + 1 == panels.size() ? "set xlabel 't [s]'\n" : "unset xlabel\n");
    gp << "plot ";
    for (std::size_t i = 0; i < panels[p].columns.size(); ++i) {
      const auto col = rec.index(panels[p].columns[i]) + 1;
      gp << (i ? ", " : "") << gnuplot_quoted(csv.filename().string())
         << " every ::1 using 1:" << col << " with lines lw 1.2 title "
         << gnuplot_quoted(panels[p].columns[i]);
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  run_gnuplot(gp.str(), png.parent_path());
}

std::string leg_stroke_warning(const nlohmann::json& summary) {
  return summary.contains("leg_stroke") ? summary["leg_stroke"]["warning"].get<std::string>() : "";
}

nlohmann::json write_run(OutputDir& out, const std::string& prefix, const Scenario& sc,
                         const SimResult& r, bool figure, Progress* progress) {
  const auto stage = [progress](std::size_t done, const char* now) {
    if (progress != nullptr) progress->update(done, now);
  };
  const auto csv = out.file(prefix + "trajectory.csv");
  stage(0, "trajectory.csv");
  r.recording.write_csv(csv);
  stage(1, "metrics");
  nlohmann::json j = summarize(sc, r);
  stage(2, "figure");
  if (figure && r.recording.rows() > 1) {
    const auto names = sc.plant->coordinate_names();
    Panel pos{"x1", {}}, vel{"x2", {}}, u{"u", {}};
    for (const auto& c : names) pos.columns.push_back(c);
    for (const auto& c : names) vel.columns.push_back("d" + c);
    for (int i = 0; i < sc.plant->dof(); ++i) u.columns.push_back("u" + std::to_string(i + 1));
    plot_columns(csv, r.recording, {pos, vel, u}, out.file(prefix + "trajectory.png"),
                 sc.name + " (" + sc.controller_type + ", " + to_string(sc.settings.mode) + ")");
    j["figure"] = prefix + "trajectory.png";
  }
  stage(3, "summary.json");
  if (sc.settings.mode == SimMode::Ideal)
    std::ofstream(out.file(prefix + "events.json")) << events_json(r.ideal.events).dump(2) << "\n";
  std::ofstream(out.file(prefix + "summary.json")) << j.dump(2) << "\n";
  if (progress != nullptr) progress->update(kWriteRunStages);
  return j;
}

}  // namespace asmc::app
