// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// `asmc compare` on a simulate scenario (docs/filippov.md, "A simulate scenario"): the
/// closed loop of a formula or linear plant (2.1) under its conventional SMC (2.4)/(2.6) as a
/// discontinuous system with one switching input per surface (filippov::smc_closed_loop,
/// asmc/filippov/smc_closed_loop.hpp); this file reads the scenario into its config and
/// writes the system as a compare document.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace asmc::app {

/// The compare problem (a [system], [parameters], [[inputs]] and [run] document, TOML text)
/// of the scenario at `file` when it is a simulate scenario (it has [controller] and no
/// [system]); nullopt otherwise. The scenario is validated by load_scenario first; a plant,
/// law or disturbance with no such form is refused naming its key. The scenario's
/// [compare] keys become [run] keys (t0, sample_dt, abs_tol, rel_tol, max_dt, ...).
std::optional<std::string> closed_loop_compare_text(const std::filesystem::path& file,
                                                    const std::vector<std::string>& overrides);

}  // namespace asmc::app
