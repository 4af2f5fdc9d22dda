// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// What `asmc simulate` writes for one run (docs/simulate.md): trajectory.csv,
/// summary.json and trajectory.png. Shared with `asmc reproduce`, which runs many.
#include <nlohmann/json.hpp>
#include <string>

#include "asmc/app/output_dir.hpp"
#include "asmc/app/progress.hpp"
#include "asmc/app/scenario.hpp"

namespace asmc::app {

/// An event list as JSON: [{t, kind, surface, x, pattern, sliding, detail}] (docs/filippov.md).
nlohmann::json events_json(const std::vector<filippov::Event>& events);
/// Event-driven counters as JSON: {steps, rhs_calls, crossings, sliding_entries, ...}.
nlohmann::json counters_json(const filippov::Counters& counters);

/// The plant integrator of a run: the [sim] stepper, or "ros2_klu" for the flexible tether.
std::string stepper_name(const Scenario& scenario);

/// The summary.json object of a run.
nlohmann::json summarize(const Scenario& scenario, const SimResult& result);

/// The summary's leg-stroke warning of a hexapod run ("" when every recorded pose is inside
/// the stroke or the run is not a hexapod run).
std::string leg_stroke_warning(const nlohmann::json& summary);

/// Writes `<prefix>trajectory.csv`, `<prefix>summary.json`, `<prefix>trajectory.png` and, in
/// ideal mode, `<prefix>events.json`. `progress` (if given, total kWriteRunStages) shows
/// each stage as it starts: trajectory.csv, metrics, figure, summary.json.
nlohmann::json write_run(OutputDir& out, const std::string& prefix, const Scenario& scenario,
                         const SimResult& result, bool figure = true, Progress* progress = nullptr);
inline constexpr std::size_t kWriteRunStages = 4;

/// A gnuplot figure of chosen columns of a CSV file: one panel per group of columns.
struct Panel {
  std::string ylabel;
  std::vector<std::string> columns;
};
void plot_columns(const std::filesystem::path& csv, const Recording& rec,
                  const std::vector<Panel>& panels, const std::filesystem::path& png,
                  const std::string& title);

}  // namespace asmc::app
