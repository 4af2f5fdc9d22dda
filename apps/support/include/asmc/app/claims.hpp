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

/// The names of every measure (for docs and errors).
std::vector<std::string> measure_names();

}  // namespace asmc::app
