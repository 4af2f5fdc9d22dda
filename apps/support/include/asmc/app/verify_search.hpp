// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The branch and bound of `asmc verify` over threads and MPI ranks, interruptible and
/// resumable (docs/verification.md, "Threads, MPI and --resume"): every rank runs the same
/// search and checks its share of each batch (lyapunov::BnbDistribution), SIGINT/SIGTERM on
/// any rank stops all of them before the next batch, and the search state is the checkpoint.
#include <nlohmann/json.hpp>
#include <optional>

#include "asmc/lyapunov/branch_and_bound.hpp"

namespace asmc::app {

/// `interruptible`: poll SIGINT/SIGTERM (install_interrupt_handlers) before every batch.
/// `resume`: a state written by bnb_state_json. `local`: this process alone, even on MPI
/// ranks (`asmc check` runs its properties' problems on rank 0 only).
lyapunov::BnbRun search(const lyapunov::Property& property, const lyapunov::BnbSettings& settings,
                        bool interruptible, const std::optional<nlohmann::json>& resume,
                        bool local = false);

/// The search state as JSON (doubles bit for bit) and back.
nlohmann::json bnb_state_json(const lyapunov::BnbState& state);
lyapunov::BnbState bnb_state_from_json(const nlohmann::json& j);

}  // namespace asmc::app
