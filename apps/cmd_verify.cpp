// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc verify PROBLEM.toml --out DIR [--set key=value]...` (docs/verification.md; the work is
// in apps/support/src/verify.cpp). Exit 0 certified, 1 refuted or undecided, 2 bad input.
#include <iostream>

#include "asmc/app/command.hpp"
#include "asmc/app/verify.hpp"

namespace {

int run(const asmc::app::VerifyOptions& o) {
  const auto problem = asmc::app::load_verify_problem(o);
  asmc::app::OutputDir out(o.out);
  const auto report = asmc::app::run_verify(*problem, out);
  out.commit();
  const auto& f = report["fractions"];
  const auto& c = report["counters"];
  std::cout << "asmc verify: " << report["problem"].get<std::string>() << " "
            << report["equations"].get<std::string>() << ": "
            << report["verdict"].get<std::string>() << " (certified " << f["certified"]
            << ", refuted " << f["refuted"] << ", undecided " << f["undecided"] << "; "
            << c["boxes"] << " boxes, depth " << c["max_depth"] << ", " << c["seconds"] << " s) -> "
            << o.out.string() << "\n";
  if (report["replay"].is_object() && report["replay"].contains("command"))
    std::cout << "replay: " << report["replay"]["command"].get<std::string>() << "\n";
  return asmc::app::verify_exit_code(report);
}

const bool registered = asmc::app::register_command(
    "verify", "Interval verification of sliding existence, Lyapunov decrease, reaching time",
    [](CLI::App& sub) -> asmc::app::Action {
      auto o = std::make_shared<asmc::app::VerifyOptions>();
      sub.add_option("problem", o->problem, "Problem file (TOML)")->required();
      sub.add_option("--out", o->out, "Output directory")->required();
      sub.add_option("--set", o->overrides, "Override a problem key: key=value (repeatable)");
      sub.add_flag("--no-figure", o->no_figure, "Skip paving.png");
      return [o] { return run(*o); };
    });

}  // namespace
