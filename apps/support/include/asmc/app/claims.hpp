// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The claim measures of analysis/measures.hpp (docs/reproduce.md lists them) on the runs of
/// scenario files, their parameters read from a claim's TOML table: messages name the file
/// and the key.
#include <map>
#include <string>

#include "asmc/analysis/measures.hpp"
#include "asmc/app/run_metrics.hpp"
#include "asmc/app/scenario.hpp"
#include "asmc/app/toml_reader.hpp"

namespace asmc::app {

using analysis::check_run_tracks;
using analysis::default_track_tolerance;
using analysis::final_tracking_error;
using analysis::measure_names;
using analysis::MeasureValue;
using analysis::peak_abs_u;
using analysis::recorded_columns;
using analysis::RunCheck;

/// A scenario's run: the analysis' Run (its setup read off the scenario) and the scenario.
struct RunData : analysis::Run {
  RunData(Scenario sc, SimResult r = {})
      : analysis::Run{run_setup(sc), std::move(r)}, scenario(std::move(sc)) {}
  Scenario scenario;
};

/// analysis::evaluate_measure with the parameters of the TOML table `claim`.
MeasureValue evaluate_measure(const std::string& name, const TomlSection& claim,
                              const std::map<std::string, RunData>& runs);
/// analysis::check_claim_precondition with the parameters of the TOML table `claim`.
RunCheck check_claim_precondition(const TomlSection& claim,
                                  const std::map<std::string, RunData>& runs);

}  // namespace asmc::app
