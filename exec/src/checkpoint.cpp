// SPDX-License-Identifier: GPL-3.0-or-later
// The checkpoint file of a resumable run (asmc/exec/checkpoint.hpp).
#include "asmc/exec/checkpoint.hpp"

#include <fstream>

namespace asmc::exec {

void write_checkpoint_json(const std::filesystem::path& file, const std::string& fingerprint,
                           const nlohmann::json& state) {
  nlohmann::json j;
  j["fingerprint"] = fingerprint;
  j["state"] = state;
  std::ofstream out(file);
  out << j.dump() << "\n";
  if (!out) throw CheckpointError(file.string(), "cannot write the checkpoint");
}

nlohmann::json read_checkpoint_json(const std::filesystem::path& file,
                                    const std::string& fingerprint) {
  if (!std::filesystem::is_regular_file(file))
    throw CheckpointError(file.string(), "--resume: no checkpoint here (nothing to resume)");
  nlohmann::json j;
  try {
    std::ifstream in(file);
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw CheckpointError(file.string(),
                          std::string("--resume: unreadable checkpoint: ") + e.what());
  }
  if (!j.is_object() || !j.contains("fingerprint") || j["fingerprint"] != fingerprint ||
      !j.contains("state"))
    throw CheckpointError(
        file.string() + ": fingerprint",
        "--resume: the checkpoint belongs to other inputs (file, scenario or --set)");
  return j["state"];
}

Units read_checkpoint_units(const std::filesystem::path& file, const std::string& fingerprint,
                            std::size_t n) {
  const nlohmann::json state = read_checkpoint_json(file, fingerprint);
  if (!state.is_array() || state.size() != n)
    throw CheckpointError(file.string() + ": state",
                          "--resume: expected " + std::to_string(n) + " entries");
  return state.get<Units>();
}

}  // namespace asmc::exec
