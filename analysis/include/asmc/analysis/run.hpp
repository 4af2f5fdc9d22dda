// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// A recorded run as the analysis reads it: the simulator's result and the few facts of the
/// scenario that produced it (a C++ user fills RunSetup from its plant and settings; apps/
/// fills it from a scenario file).
#include <Eigen/Dense>
#include <map>
#include <string>
#include <vector>

#include "asmc/sim/simulate.hpp"

namespace asmc::analysis {

/// What the measures need of a run's scenario.
struct RunSetup {
  int dof = 0;                           // n: the plant's degrees of freedom
  std::vector<std::string> coordinates;  // the plant's x1 column names (n of them)
  Eigen::VectorXd x0;                    // (x1(0), x2(0))
  Eigen::VectorXd x1_target;             // x1* (zero without a reference)
  double h = 0;                          // the sampling period of the controller
};

/// One run: its setup and what the simulator returned.
struct Run {
  RunSetup setup;
  SimResult result;
};

/// The runs a claim may name, by name (borrowed: the caller keeps them alive).
using NamedRuns = std::map<std::string, const Run*>;

/// The recording's columns whose names start with `prefix` (u1, u2, ...; sigma1, ...).
std::vector<std::size_t> recorded_columns(const Recording& rec, const std::string& prefix);
/// max |u_i(t)| over the recorded t in [t0, t1] (0 without u columns).
double peak_abs_u(const Run& run, double t0, double t1);
/// ||x1(t_end) - x1*||.
double final_tracking_error(const Run& run);

}  // namespace asmc::analysis
