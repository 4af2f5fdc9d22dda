// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// `asmc check SUITE.toml --out DIR` (docs/check.md): samples N cases of a scenario, checks
/// properties of every simulated run, shrinks the first failing case to a simpler one and
/// writes it as a replayable scenario file; without failures reports each property's
/// worst-case margin. `asmc sweep SWEEP.toml --out DIR` (docs/sweep.md): a grid or
/// Latin-hypercube sweep with a metric table and a figure.
#include <filesystem>
#include <string>
#include <vector>

namespace asmc::app {

struct SuiteRunOptions {
  std::filesystem::path suite, out;
  std::vector<std::string> overrides;  // --set on the suite file
  int threads = 0;                     // 0: all cores
  bool resume = false;                 // continue from DIR/checkpoint.json
};

/// Exit code: 0 every property held, 1 a counterexample was found, 2 bad input,
/// 130 interrupted (partial result and checkpoint written).
int run_check(const SuiteRunOptions& options);
/// Exit code: 0 done, 2 bad input, 130 interrupted.
int run_sweep(const SuiteRunOptions& options);

/// For `asmc reproduce`: runs the check suite `suite` into `out` and returns the rows of the
/// report's property-suite table ("| suite | property | type | failures | worst margin |
/// verdict |"), `link` being the suite's folder relative to the report.
std::string check_suite_rows(const std::filesystem::path& suite, const std::filesystem::path& out,
                             const std::string& link);

}  // namespace asmc::app
