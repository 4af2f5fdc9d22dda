// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc verify PROBLEM.toml --out DIR [--set key=value]...` (docs/verification.md; the work is
// in apps/support/src/verify.cpp). Exit 0 certified, 1 refuted or undecided, 2 bad input,
// 130 interrupted (partial report and checkpoint; --resume continues).
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "asmc/app/command.hpp"
#include "asmc/app/distributed.hpp"
#include "asmc/app/verify.hpp"

namespace {

/// A rank other than 0 runs the same search (its share of every batch) into a scratch
/// folder that it removes; rank 0 writes the outputs.
int follow(asmc::app::VerifyOptions o, int rank) {
  namespace fs = std::filesystem;
  o.no_figure = true;
  const auto problem = asmc::app::load_verify_problem(o);
  const fs::path scratch = fs::temp_directory_path() / ("asmc-verify-rank-" + std::to_string(rank) +
                                                        "-" + std::to_string(::getpid()));
  asmc::app::install_interrupt_handlers();
  {
    asmc::app::OutputDir out(scratch);
    (void)asmc::app::run_verify(*problem, out);
  }
  fs::remove_all(scratch);
  return 0;
}

int run(const asmc::app::VerifyOptions& o) {
  const auto ranks = asmc::app::mpi_ranks();
  if (!ranks.root()) return follow(o, ranks.rank);
  const auto problem = asmc::app::load_verify_problem(o);
  asmc::app::OutputDir out(o.out);
  asmc::app::install_interrupt_handlers();
  const auto report = asmc::app::run_verify(*problem, out);
  const bool complete = !report["partial"].get<bool>();
  const int rc = asmc::app::commit_resumable(out, complete, "verify");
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
  return rc != 0 ? rc : asmc::app::verify_exit_code(report);
}

const bool registered = asmc::app::register_command(
    "verify", "Interval verification of sliding existence, Lyapunov decrease, reaching time",
    [](CLI::App& sub) -> asmc::app::Action {
      auto o = std::make_shared<asmc::app::VerifyOptions>();
      sub.add_option("problem", o->problem, "Problem file (TOML)")->required();
      sub.add_option("--out", o->out, "Output directory")->required();
      sub.add_option("--set", o->overrides, "Override a problem key: key=value (repeatable)");
      sub.add_flag("--no-figure", o->no_figure, "Skip paving.png");
      sub.add_option("--threads", o->threads,
                     "Worker threads per rank, -1 all cores (overrides [search] threads)")
          ->check(asmc::app::threads_rule());
      sub.add_flag("--resume", o->resume,
                   "Continue an interrupted search from DIR/checkpoint.json");
      return [o] {
        o->interruptible = true;
        return run(*o);
      };
    });

}  // namespace
