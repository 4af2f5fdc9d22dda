// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The units of a suite or a sweep (cases, runs) on the executor of exec/: threads and MPI
/// ranks, deterministic results, interruptible.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace asmc::analysis {

/// results[i] = work(i) for i < n (exec::run_distributed: null if not done; `done` reports
/// progress). An InputError of unit i is rethrown as "<where>: <unit> i: <message>".
/// Returns false when interrupted.
bool run_units(std::size_t n, const std::function<nlohmann::json(std::size_t)>& work, int threads,
               std::vector<nlohmann::json>& results, const std::function<void(std::size_t)>& done,
               const std::string& where, const std::string& unit);

}  // namespace asmc::analysis
