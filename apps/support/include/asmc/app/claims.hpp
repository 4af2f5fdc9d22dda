// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Measures of recorded runs used by the claims table of `asmc reproduce`
/// (docs/reproduce.md lists them). Each takes the named runs and the claim's parameters.
#include <map>
#include <string>

#include "asmc/app/scenario.hpp"
#include "asmc/app/toml_reader.hpp"

namespace asmc::app {

struct RunData {
  Scenario scenario;
  SimResult result;
};

struct MeasureValue {
  double value = 0;
  std::string detail;  // how it was computed, for the report
};

/// Evaluates measure `name` (reading its parameters from `claim`) on `runs`.
/// Throws InputError naming the claim key for an unknown measure or run.
MeasureValue evaluate_measure(const std::string& name, const TomlSection& claim,
                              const std::map<std::string, RunData>& runs);

/// Measures shared with `asmc check` and `asmc sweep` (docs/check.md):
/// max |u_i| over t in [t0, t1]; ||x1(t_end) - x1*||; the recording's columns named prefix*.
double peak_abs_u(const RunData& run, double t0, double t1);
double final_tracking_error(const RunData& run);
std::vector<std::size_t> recorded_columns(const Recording& rec, const std::string& prefix);

/// Whether a run can carry a claim: it did not diverge and it tracks its target,
/// ||x1(t_end) - x1*|| <= `tolerance` (docs/reproduce.md, "Preconditions").
struct RunCheck {
  bool ok = true;
  std::string reason;  // why not, naming the run ("" when ok)
};
RunCheck check_run_tracks(const std::string& name, const RunData& run, double tolerance);
/// The default tracking tolerance of a run: min(0.05, 0.1 ||x1(0) - x1*||) (a run that does
/// not move towards its target cannot pass by starting close to it).
double default_track_tolerance(const RunData& run);
/// The claim's precondition, key `precondition`: "tracks" (default: `run` and, if given,
/// `other` track their targets), "run_tracks" (only `run` must), "finishes" (no run of the
/// claim diverged), "none". Key `track_tolerance` overrides the default tolerance.
RunCheck check_claim_precondition(const TomlSection& claim,
                                  const std::map<std::string, RunData>& runs);

/// The names of every measure (for docs and errors).
std::vector<std::string> measure_names();

}  // namespace asmc::app
