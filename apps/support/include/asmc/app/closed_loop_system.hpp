// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// `asmc compare` on a simulate scenario (docs/filippov.md, "A simulate scenario"): the
/// closed loop of a formula or linear plant (2.1) under its conventional SMC (2.4)/(2.6) as a
/// discontinuous system with one switching input per surface,
///   q' = v,   v' = f + g u + xi,   u = -g^{-1} [k w + (f + C v if cancel_known)],
///   sigma_i = v_i + c_i (q_i - q*_i),   w_i in -Sign(sigma_i),
/// i.e. v' = -C v + k w + xi (f cancelled) or v' = f + k w + xi: g cancels exactly, so the
/// field is the plant's own formulas and no symbolic inverse is needed.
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
