// SPDX-License-Identifier: GPL-3.0-or-later
// `asmc verify PROBLEM.toml --out DIR [--set key=value]...` (docs/verification.md; the work is
// in apps/support/src/verify.cpp). Exit 0 certified, 1 refuted or undecided, 2 bad input,
// 130 interrupted (partial report and checkpoint; --resume continues).
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "asmc/app/command.hpp"
#include "asmc/app/distributed.hpp"
#include "asmc/app/verify.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/common/shortest.hpp"
#include "asmc/lyapunov/formula_property.hpp"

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

/// --enclose EXPR --var NAME=LO,HI (or NAME=V) ...: the enclosures of a formula over a box.
struct EncloseOptions {
  std::string formula;
  std::vector<std::string> vars;
};

double strict_number(const std::string& text, const std::string& var) {
  double v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(v))
    throw asmc::InputError("--var " + var, "'" + text + "' is not a finite number");
  return v;
}

/// NAME=LO,HI or NAME=V.
std::pair<std::string, asmc::Interval> read_var(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw asmc::InputError("--var " + arg, "expected NAME=LO,HI or NAME=VALUE");
  const std::string name = arg.substr(0, eq), value = arg.substr(eq + 1);
  const auto comma = value.find(',');
  if (comma == std::string::npos) return {name, asmc::Interval(strict_number(value, arg))};
  const double lo = strict_number(value.substr(0, comma), arg);
  const double hi = strict_number(value.substr(comma + 1), arg);
  if (!(lo <= hi)) throw asmc::InputError("--var " + arg, "needs LO <= HI");
  return {name, asmc::Interval(lo, hi)};
}

std::string interval_text(const asmc::Interval& x) {
  // + 0.0: a zero bound prints as 0, not -0
  return "[" + asmc::shortest_text(x.lower() + 0.0) + ", " + asmc::shortest_text(x.upper() + 0.0) +
         "]";
}

int enclose(const EncloseOptions& e) {
  std::vector<std::string> names;
  asmc::IntervalVector box(static_cast<Eigen::Index>(e.vars.size()));
  for (std::size_t i = 0; i < e.vars.size(); ++i) {
    const auto [name, range] = read_var(e.vars[i]);
    names.push_back(name);
    box(static_cast<Eigen::Index>(i)) = range;
  }
  const auto r = asmc::lyapunov::enclose_formula(e.formula, names, box, "--enclose");
  const auto print = [](const std::string& label, const std::string& text,
                        const asmc::lyapunov::Enclosures& x) {
    std::cout << label << ": " << text << "\n  natural     " << interval_text(x.natural)
              << "\n  mean_value  " << interval_text(x.mean_value) << "\n  best        "
              << interval_text(x.best) << "\n";
  };
  print("as written", r.written, r.of_written);
  print("sign/abs normal form (what verify encloses)", r.normal_form, r.of_normal_form);
  return 0;
}

const bool registered = asmc::app::register_command(
    "verify", "Interval verification of sliding existence, Lyapunov decrease, reaching time",
    [](CLI::App& sub) -> asmc::app::Action {
      auto o = std::make_shared<asmc::app::VerifyOptions>();
      auto e = std::make_shared<EncloseOptions>();
      sub.add_option("problem", o->problem, "Problem file (TOML)");
      sub.add_option("--out", o->out, "Output directory");
      sub.add_option("--enclose", e->formula,
                     "Print the natural, mean-value and best enclosures of a formula over the "
                     "box of --var (no problem file)");
      sub.add_option("--var", e->vars, "A variable of --enclose: NAME=LO,HI or NAME=VALUE")
          ->needs("--enclose");
      sub.add_option("--set", o->overrides, "Override a problem key: key=value (repeatable)");
      sub.add_flag("--no-figure", o->no_figure, "Skip paving.png");
      sub.add_option("--threads", o->threads,
                     "Worker threads per rank, -1 all cores (overrides [search] threads)")
          ->check(asmc::app::threads_rule());
      sub.add_flag("--resume", o->resume,
                   "Continue an interrupted search from DIR/checkpoint.json");
      return [o, e] {
        if (!e->formula.empty()) {
          if (!o->problem.empty())
            throw asmc::InputError("--enclose", "takes no problem file (its box is --var)");
          return enclose(*e);
        }
        if (o->problem.empty()) throw asmc::InputError("problem", "a problem file is required");
        if (o->out.empty()) throw asmc::InputError("--out", "an output directory is required");
        o->interruptible = true;
        return run(*o);
      };
    });

}  // namespace
