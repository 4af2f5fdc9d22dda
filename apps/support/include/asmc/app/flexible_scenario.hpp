// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Scenario keys of the flexible tether (docs/flexible-tether.md): the [tether] parameter
/// keys of `asmc tether`, and the [flexible] table that closes a TSS scenario's loop around
/// the lumped-mass tether instead of the rigid model (4.3).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "asmc/app/toml_reader.hpp"
#include "asmc/model/flexible_tether.hpp"
#include "asmc/model/tss.hpp"
#include "asmc/sim/tether_closed_loop.hpp"

namespace asmc::app {

/// The tether parameter keys (segments, carrier_mass, module_mass, tether_mass,
/// tether_length, elastic_modulus, cross_section, damping, mu, orbit_radius, omega_z) of
/// `table` over `defaults`, validated by the model (InputError naming file and key).
FlexibleTetherParameters read_tether_parameters(const TomlSection& table,
                                                FlexibleTetherParameters defaults = {});

/// [flexible] of a scenario, if present: the tether keys above (carrier_mass, tether_length,
/// mu, orbit_radius and omega_z default to the [plant] values M, l, mu, r, omega_z of
/// `design`), `inertia` = "physical" (default) or "matched" (tether_length chosen so the
/// rigid-rod inertia equals design I_s: with_rod_inertia), `abs_tol`, `rel_tol`.
/// \throws InputError if present for a plant other than "tss".
std::optional<FlexibleLoopSettings> read_flexible_loop(const TomlSection& root,
                                                       const std::string& plant_type,
                                                       const TssParameters& design);

/// The `flexible` object of summary.json: the tether, rod_inertia against design_inertia,
/// and over the recorded run tension_min, tension_max, slack_samples, max_bend.
nlohmann::json flexible_summary(const FlexibleLoopSettings& loop, const Recording& recording);

}  // namespace asmc::app
