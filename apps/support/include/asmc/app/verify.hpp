// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// `asmc verify PROBLEM.toml --out DIR` as a library call (docs/verification.md), so that
/// `asmc reproduce` runs the seed's verification problems with the same code.
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "asmc/app/output_dir.hpp"

namespace asmc::app {

struct VerifyOptions {
  std::filesystem::path problem;
  std::vector<std::string> overrides;
  bool no_figure = false;
  /// Printed in report.json's replay command: the directory the outputs end up in.
  std::filesystem::path out;
  int threads = 0;             ///< > 0: overrides [search] threads (not part of the result)
  bool resume = false;         ///< continue from the checkpoint in `out` (+ prefix)
  bool interruptible = false;  ///< SIGINT/SIGTERM stop the search: partial report + checkpoint
  bool local = false;          ///< this process alone, even on MPI ranks (asmc check)
};

/// Loads and validates the problem file (InputError on bad input; nothing is written).
/// Returns an opaque handle that `run_verify` consumes; validation happens before any output.
struct VerifyProblem;
std::shared_ptr<VerifyProblem> load_verify_problem(const VerifyOptions& options);

/// Runs the search and writes report.json (+ paving.png/.dat for 2-D problems, replay.toml for
/// a refuted SMC problem) under `prefix` of `out` (not committed). Returns report.json.
/// Interrupted (options.interruptible), report["partial"] is true and the checkpoint is staged.
nlohmann::json run_verify(const VerifyProblem& problem, OutputDir& out,
                          const std::string& prefix = "");

/// The exit code of `asmc verify` for a report: 0 certified, 1 refuted or undecided.
int verify_exit_code(const nlohmann::json& report);

}  // namespace asmc::app
