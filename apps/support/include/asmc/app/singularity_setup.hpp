// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The optional `[singularity]` table of a simulate scenario (docs/simulate.md): the
/// singularity monitor of a hexapod run and the analyser-driven epsilon policy of the
/// regularized SMC (2.23). singularity/ provides the analyser and the policies, sim/ the
/// monitor; this file wires them to a scenario.
///
///   [singularity]
///   length = 0.697               # L [m] of the unit-consistent line matrix (default: geometry's)
///   thresholds = [0.2, 0.1]      # sigma_min levels reported as near-singularity events
///   [singularity.epsilon]        # eps of regularized_smc driven by sigma_min(W)
///   threshold = 0.2
///   eps_min = 1e-4
///   eps_max = 2e-3
#include <optional>
#include <string>

#include "asmc/app/toml_reader.hpp"
#include "asmc/control/regularized_smc.hpp"
#include "asmc/sim/singularity_monitor.hpp"

namespace asmc::app {

struct SingularitySetup {
  std::optional<SingularityMonitorSpec> monitor;  ///< set when the table is present
  EpsilonPolicy epsilon;                          ///< empty: the controller's own eps
};

/// Reads `[singularity]` of `root` (absent: an empty setup). Needs a hexapod plant
/// (InputError on `singularity` otherwise); `epsilon` needs controller type regularized_smc.
SingularitySetup read_singularity_setup(const TomlSection& root, const std::string& plant_type,
                                        const std::string& controller_type);

}  // namespace asmc::app
