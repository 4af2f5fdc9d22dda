// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// One run of the flexible tether (model/flexible_tether.hpp) with the sparse implicit stepper
/// (sparse_implicit.hpp), side by side with its rigid-rod limit integrated by odeint's
/// dense Dormand-Prince, recorded on the same instants (docs/flexible-tether.md).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "asmc/model/flexible_tether.hpp"
#include "asmc/sim/recorder.hpp"
#include "asmc/sim/sparse_implicit.hpp"

namespace asmc {

struct TetherRunSettings {
  /// t_end, tolerances, first step and record_every of the flexible run.
  SparseImplicitSettings integrator;
  /// Also integrate the rigid rod from the same angles (columns rigid_*).
  bool rigid_reference = true;
  /// Tolerance of the rigid rod's Dormand-Prince (absolute and relative).
  double rigid_tol = 1e-12;
};

struct TetherRunResult {
  /// Columns: t, alpha, beta, dalpha, dbeta, [rigid_alpha, rigid_beta, rigid_dalpha,
  /// rigid_dbeta,] tension_carrier, tension_module, tension_min, tension_max, slack_segments,
  /// jacobi.
  Recording recording;
  SparseImplicitCounters counters;
  bool failed = false;
  std::string message;
  double t_final = 0;
  double wall_time_s = 0;
  /// max over the record instants of |alpha - rigid_alpha| (wrapped) and |beta - rigid_beta|.
  double max_alpha_error = 0, max_beta_error = 0;
  /// max |E(t) - E(0)| / |E(0)| of the flexible Jacobi integral.
  double jacobi_drift = 0;
  double tension_min = 0, tension_max = 0;
  /// Record instants at which at least one segment was slack.
  long slack_samples = 0;
  /// Bytes KLU held at the end (symbolic and numeric factorization).
  std::size_t klu_bytes = 0;
};

/// Runs the flexible tether from flexible_tether_initial_state(model, angles0).
/// \throws std::invalid_argument on bad settings (t_end <= 0, non-positive tolerances).
TetherRunResult run_tether(const FlexibleTether& model, const Eigen::Vector4d& angles0,
                           const TetherRunSettings& settings);

/// One run of a convergence study (docs/flexible-tether.md "[convergence]"): the tether
/// with `segments` segments and modulus `elastic_modulus` against the rigid rod (its
/// recording dropped: a study keeps only the errors and counters).
struct TetherConvergenceRun {
  int segments = 0;
  double elastic_modulus = 0;
  TetherRunResult result;
};

/// Every (E, N) of `moduli` x `segments`, E the slower index, each from `parameters` with N and
/// E replaced and run with the rigid reference on. 	hrows NumericalFailure naming N when a
/// run fails (a study of a failed run would compare nothing).
std::vector<TetherConvergenceRun> run_tether_convergence(const FlexibleTetherParameters& parameters,
                                                         const Eigen::Vector4d& angles0,
                                                         TetherRunSettings settings,
                                                         const std::vector<double>& moduli,
                                                         const std::vector<int>& segments);

}  // namespace asmc
