// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The state of a stopped branch and bound (BnbState) as JSON and back, doubles bit for bit
/// (exec::exact_number): the checkpoint `asmc verify --resume` continues from
/// (docs/verification.md, "Threads, MPI and --resume").
#include <nlohmann/json.hpp>

#include "asmc/lyapunov/branch_and_bound.hpp"

namespace asmc::lyapunov {

nlohmann::json bnb_state_json(const BnbState& state);
BnbState bnb_state_from_json(const nlohmann::json& j);

}  // namespace asmc::lyapunov
