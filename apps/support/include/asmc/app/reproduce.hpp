// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// `asmc reproduce`: runs the studies of a manifest (scenarios/chapter5/studies.toml),
/// draws their figures, evaluates the claims table and writes report.md (docs/reproduce.md).
#include <filesystem>
#include <string>
#include <vector>

namespace asmc::app {

struct ReproduceOptions {
  std::filesystem::path manifest;
  std::filesystem::path out;
  std::vector<std::string> only;  // study ids; empty = all
  bool quick = false;             // cap every horizon at 2 s (smoke tests)
  int threads = -1;               // runs simulated at once (-1: every core)
};

/// Returns the exit code: 0 when every run completed (claims may be "not reproduced":
/// that is a finding, not a failure), 3 when a run failed numerically.
int run_reproduce(const ReproduceOptions& options);

}  // namespace asmc::app
