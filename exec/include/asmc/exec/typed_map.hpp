// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The executor with typed results: `map_parallel<T>` and `map_distributed<T>` are
/// run_parallel and run_distributed (executor.hpp) for results of any type T with a
/// CheckpointCodec<T> (checkpoint.hpp), the codec a resumable run needs anyway. Entry i of
/// `results` is index i's result, empty where not done (an interrupt) and, on entry, where
/// it is still to be computed (a resume passes what a checkpoint held). T crosses MPI ranks
/// as its codec's JSON (CBOR packets, doubles bit for bit with exact_number); on one process
/// each result is encoded and decoded once, a cost meant for units of real work (a case, a
/// row of a map), not for fine-grained loops (WorkerPool).
#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "asmc/exec/checkpoint.hpp"
#include "asmc/exec/executor.hpp"

namespace asmc::exec {
namespace detail {

template <class T>
nlohmann::json encode_unit(const T& value) {
  nlohmann::json j = CheckpointCodec<T>::encode(value);
  // null marks "not done" in the units: a codec must encode every value as something else
  if (j.is_null()) throw std::logic_error("CheckpointCodec::encode gave null for a result");
  return j;
}

/// results through `run(work_json, units)`: the units of the done results, then the new ones
/// decoded into the empty entries.
template <class T, class Run>
bool map_units(std::size_t n, const std::function<T(std::size_t)>& work,
               std::vector<std::optional<T>>& results, Run&& run) {
  results.resize(n);
  std::vector<nlohmann::json> units(n);
  for (std::size_t i = 0; i < n; ++i)
    if (results[i]) units[i] = encode_unit(*results[i]);
  const bool complete = run([&work](std::size_t i) { return encode_unit(work(i)); }, units);
  for (std::size_t i = 0; i < n; ++i)
    if (!results[i] && !units[i].is_null()) results[i] = CheckpointCodec<T>::decode(units[i]);
  return complete;
}

}  // namespace detail

/// results[i] = work(i) for every i < n whose entry is empty, on `threads` workers of this
/// process (run_parallel: interruptible, the first error rethrown). False when interrupted.
template <class T>
bool map_parallel(std::size_t n, const std::type_identity_t<std::function<T(std::size_t)>>& work,
                  int threads, std::vector<std::optional<T>>& results,
                  const std::function<void(std::size_t)>& done = {}) {
  return detail::map_units<T>(n, work, results, [&](const auto& w, auto& units) {
    return run_parallel(n, w, threads, units, done);
  });
}

/// The same over the MPI ranks (run_distributed): `results` is complete on rank 0 only.
template <class T>
bool map_distributed(std::size_t n, const std::type_identity_t<std::function<T(std::size_t)>>& work,
                     int threads, std::vector<std::optional<T>>& results,
                     const std::function<void(std::size_t)>& done = {}) {
  return detail::map_units<T>(n, work, results, [&](const auto& w, auto& units) {
    return run_distributed(n, w, threads, units, done);
  });
}

}  // namespace asmc::exec
