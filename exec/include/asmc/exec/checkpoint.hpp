// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The checkpoint of a resumable run (docs/check.md "Threads, MPI, interruption"): one file
/// holding the inputs' fingerprint (exec::fingerprint) and the state so far, typed on the
/// C++ side and JSON on disk. A state type T travels through CheckpointCodec<T>:
///
///   template <> struct asmc::exec::CheckpointCodec<MyState> {
///     static nlohmann::json encode(const MyState&);
///     static MyState decode(const nlohmann::json&);   // throws CheckpointError on bad data
///   };
///
/// Provided: nlohmann::json itself and Units (one result per index of run_distributed, null
/// where not done). lyapunov/ provides one for its branch-and-bound state (BnbState).
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace asmc::exec {

/// A checkpoint that is missing, unreadable, of other inputs or of the wrong shape: `where`
/// names the file (and the key), `what()` says why, for the user.
class CheckpointError : public std::runtime_error {
 public:
  CheckpointError(std::string where, const std::string& what)
      : std::runtime_error(what), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

template <class T>
struct CheckpointCodec;

template <>
struct CheckpointCodec<nlohmann::json> {
  static nlohmann::json encode(const nlohmann::json& j) { return j; }
  static nlohmann::json decode(const nlohmann::json& j) { return j; }
};

/// The results of run_distributed / run_parallel: entry i is index i's result, null if not done.
using Units = std::vector<nlohmann::json>;

template <>
struct CheckpointCodec<Units> {
  static nlohmann::json encode(const Units& units) { return units; }
  static Units decode(const nlohmann::json& j) {
    if (!j.is_array()) throw CheckpointError("state", "--resume: the checkpoint holds no units");
    return j.get<Units>();
  }
};

/// Writes {"fingerprint": ..., "state": ...} to `file`.
void write_checkpoint_json(const std::filesystem::path& file, const std::string& fingerprint,
                           const nlohmann::json& state);
/// The state of `file`; CheckpointError when the file is missing or unreadable, or its
/// fingerprint is not `fingerprint` (the run's inputs changed).
nlohmann::json read_checkpoint_json(const std::filesystem::path& file,
                                    const std::string& fingerprint);

template <class T>
void write_checkpoint(const std::filesystem::path& file, const std::string& fingerprint,
                      const T& state) {
  write_checkpoint_json(file, fingerprint, CheckpointCodec<T>::encode(state));
}
template <class T>
T read_checkpoint(const std::filesystem::path& file, const std::string& fingerprint) {
  return CheckpointCodec<T>::decode(read_checkpoint_json(file, fingerprint));
}

/// The units of a checkpoint, which must hold exactly `n` (CheckpointError "<file>: state").
Units read_checkpoint_units(const std::filesystem::path& file, const std::string& fingerprint,
                            std::size_t n);

}  // namespace asmc::exec
