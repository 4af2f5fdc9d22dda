// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The claim measures of recorded runs (the claims table of `asmc reproduce`;
/// docs/reproduce.md lists them) and the claims' preconditions. Each measure takes the named
/// runs and the claim's parameters (run, other, column, t_from, t_to, tolerance, ...).
#include <string>
#include <vector>

#include "asmc/analysis/parameters.hpp"
#include "asmc/analysis/run.hpp"

namespace asmc::analysis {

struct MeasureValue {
  double value = 0;
  std::string detail;  // how it was computed, for the report
};

/// Evaluates measure `name` (reading its parameters from `claim`) on `runs`.
/// Throws (claim.fail) naming the claim key for an unknown measure or run.
MeasureValue evaluate_measure(const std::string& name, const Parameters& claim,
                              const NamedRuns& runs);

/// Whether a run can carry a claim: it did not diverge and it tracks its target,
/// ||x1(t_end) - x1*|| <= `tolerance` (docs/reproduce.md, "Preconditions").
struct RunCheck {
  bool ok = true;
  std::string reason;  // why not, naming the run ("" when ok)
};
RunCheck check_run_tracks(const std::string& name, const Run& run, double tolerance);
/// The default tracking tolerance of a run: min(0.05, 0.1 ||x1(0) - x1*||) (a run that does
/// not move towards its target cannot pass by starting close to it).
double default_track_tolerance(const Run& run);
/// The claim's precondition, key `precondition`: "tracks" (default: `run` and, if given,
/// `other` track their targets), "run_tracks" (only `run` must), "finishes" (no run of the
/// claim diverged), "none". Key `track_tolerance` overrides the default tolerance.
RunCheck check_claim_precondition(const Parameters& claim, const NamedRuns& runs);

/// The names of every measure (for docs and errors).
std::vector<std::string> measure_names();

}  // namespace asmc::analysis
