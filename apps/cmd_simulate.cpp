// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc simulate SCENARIO.toml --out DIR [--set key=value]...` (docs/simulate.md).
#include <iostream>

#include "asmc/app/command.hpp"
#include "asmc/app/run_report.hpp"
#include "asmc/app/scenario.hpp"

namespace {

struct Options {
  std::string scenario, out;
  std::vector<std::string> overrides;
  bool no_figure = false;
};

int run(const Options& o) {
  const asmc::app::Scenario sc = asmc::app::load_scenario(o.scenario, o.overrides);
  asmc::app::OutputDir out(o.out);
  const asmc::SimResult r = asmc::app::simulate_scenario(sc);
  nlohmann::json summary;
  {  // on a terminal: one progress line through the post-processing stages (docs/trust.md)
    asmc::app::Progress progress("asmc simulate: post-processing", asmc::app::kWriteRunStages);
    summary = asmc::app::write_run(out, "", sc, r, !o.no_figure, &progress);
  }
  out.commit();
  std::cout << "asmc simulate: " << sc.name << ": t = " << r.t_final << " s, " << r.counters.steps
            << " steps, " << r.counters.rhs_calls << " RHS calls, "
            << "final error " << summary["final_error"].get<double>() << ", max |u| " << r.max_abs_u
            << " -> " << o.out << "\n";
  if (const std::string w = asmc::app::leg_stroke_warning(summary); !w.empty())
    std::cerr << "asmc simulate: warning: " << w << "\n";
  if (r.diverged) {
    std::cerr << "asmc simulate: " << r.message << " (partial result written, marked partial)\n";
    return 3;
  }
  return 0;
}

const bool registered = asmc::app::register_command(
    "simulate", "Simulate one scenario file", [](CLI::App& sub) -> asmc::app::Action {
      auto o = std::make_shared<Options>();
      sub.add_option("scenario", o->scenario, "Scenario file (TOML)")->required();
      sub.add_option("--out", o->out, "Output directory")->required();
      sub.add_option("--set", o->overrides, "Override a scenario key: key=value (repeatable)");
      sub.add_flag("--no-figure", o->no_figure, "Skip trajectory.png");
      return [o] { return run(*o); };
    });

}  // namespace
