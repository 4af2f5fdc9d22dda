// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The state of a stopped branch and bound (BnbState) as JSON and back, doubles bit for bit
/// (exec::exact_number): the checkpoint `asmc verify --resume` continues from
/// (docs/verification.md, "Threads, MPI and --resume").
#include <nlohmann/json.hpp>

#include "asmc/exec/checkpoint.hpp"
#include "asmc/lyapunov/branch_and_bound.hpp"

namespace asmc::lyapunov {

nlohmann::json bnb_state_json(const BnbState& state);
BnbState bnb_state_from_json(const nlohmann::json& j);

}  // namespace asmc::lyapunov

/// A BnbState in an exec checkpoint: exec::write_checkpoint(file, fingerprint, state) and
/// exec::read_checkpoint<BnbState>(file, fingerprint).
template <>
struct asmc::exec::CheckpointCodec<asmc::lyapunov::BnbState> {
  static nlohmann::json encode(const lyapunov::BnbState& s) { return lyapunov::bnb_state_json(s); }
  static lyapunov::BnbState decode(const nlohmann::json& j) {
    return lyapunov::bnb_state_from_json(j);
  }
};
