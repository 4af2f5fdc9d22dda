// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Builds a controller from a `[controller]` table of a scenario file (docs/control.md lists
/// every key). `type` = none | smc | smc_boundary_layer | smc_equivalent_adaptive |
/// regularized_smc | adaptive_smc_observer | pid | adaptive_pid | smc_lowpass_differentiator.
/// Every key goes through the TomlSection getters, so a bad value names file and key; the
/// caller's TomlDocument::finish() refuses unknown keys. The plant must outlive the result.
#include <memory>

#include "asmc/app/toml_reader.hpp"
#include "asmc/control/controller.hpp"
#include "asmc/control/controllers.hpp"
#include "asmc/control/regularized_smc.hpp"
#include "asmc/control/super_twisting.hpp"
#include "asmc/model/plant.hpp"

namespace asmc::app {

/// `disturbance_bound` is the scenario's a-priori bound L of ||xi|| (the default of the laws'
/// L / xi_plus keys). `epsilon` overrides the regularized SMC's constant eps policy when set
/// (the singularity module's policies are wired by the caller).
std::unique_ptr<asmc::Controller> make_controller(const TomlSection& table,
                                                  const asmc::Plant& plant,
                                                  double disturbance_bound,
                                                  asmc::EpsilonPolicy epsilon = {});

/// The law's keys of `adaptive_smc_observer` (c, x1_target, p0..p2, alpha, gamma, rho, eps,
/// e2_plus, L_f, xi_plus (default `xi_plus`), gain_form); also read by `asmc verify`.
SuperTwistingParams<double> read_observer_law(const TomlSection& table, int n, double xi_plus);

/// The keys of type `smc` (c, x1_target, gain, k, rho, L (default `disturbance_bound`),
/// discretization, cancel_known); also read by `asmc verify` on a simulate scenario, so the
/// verified law is the simulated one.
SmcConfig read_smc_law(const TomlSection& table, int n, double disturbance_bound);

/// The accepted values of `type`.
const std::vector<std::string>& controller_types();

}  // namespace asmc::app
