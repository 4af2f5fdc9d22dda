// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The executor of exec/ (asmc/exec/executor.hpp) as the commands use it, and a run's
/// checkpoint in its --out folder that `--resume` continues from (docs/check.md "Threads,
/// MPI, interruption").
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "asmc/app/output_dir.hpp"
#include "asmc/common/errors.hpp"
#include "asmc/exec/checkpoint.hpp"
#include "asmc/exec/executor.hpp"

namespace asmc::app {

using exec::all_gather;
using exec::exact_number;
using exec::fingerprint;
using exec::install_interrupt_handlers;
using exec::interrupt_requested;
using exec::interrupt_requested_anywhere;
using exec::mpi_ranks;
using exec::Ranks;
using exec::RankShares;
using exec::run_distributed;
using exec::run_parallel;
using exec::test_interrupt_tick;
using exec::worker_threads;

/// Checkpoint of a run in its --out folder (exec/checkpoint.hpp): the inputs' fingerprint and
/// the state so far, typed (exec::CheckpointCodec<T>; JSON, exec::Units, lyapunov's
/// BnbState). Errors (missing, unreadable, other inputs, wrong size) are InputError naming the
/// file and key. `prefix`: a subfolder of the --out folder ("verify/<id>/"), "" for the folder.
template <class T>
void write_checkpoint_as(OutputDir& out, const std::string& fingerprint, const T& state,
                         const std::string& prefix = "") {
  try {
    exec::write_checkpoint(out.file(prefix + "checkpoint.json"), fingerprint, state);
  } catch (const exec::CheckpointError& e) {
    throw InputError(e.where(), e.what());
  }
}
template <class T>
T load_checkpoint_as(const std::filesystem::path& dir, const std::string& fingerprint) {
  try {
    return exec::read_checkpoint<T>(dir / "checkpoint.json", fingerprint);
  } catch (const exec::CheckpointError& e) {
    throw InputError(e.where(), e.what());
  }
}
/// The units of run_distributed, exactly n of them (null: not done).
exec::Units load_checkpoint(const std::filesystem::path& dir, const std::string& fingerprint,
                            std::size_t n);

/// The end of an interruptible run: a partial one (complete = false) also stages its
/// checkpoint; then the outputs are committed, and a complete run removes a checkpoint left
/// by an earlier interrupted one. Returns 0, or 130 after telling stderr how to continue.
/// The state is the array of units, built only for a partial run (a complete map's blocks
/// hold tens of MB of CSV text: no copy of them on the way out).
int commit_resumable(OutputDir& out, bool complete, const std::string& fingerprint,
                     const std::vector<nlohmann::json>& units, const std::string& command);
/// The same when the caller staged the checkpoint itself (write_checkpoint).
int commit_resumable(OutputDir& out, bool complete, const std::string& command);

}  // namespace asmc::app
