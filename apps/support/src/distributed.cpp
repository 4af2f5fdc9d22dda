// SPDX-License-Identifier: GPL-3.0-or-later
// Checkpoints in an --out folder and the end of a resumable run (asmc/app/distributed.hpp);
// the executor itself is exec/ (asmc/exec/executor.hpp).
#include "asmc/app/distributed.hpp"

#include <fstream>
#include <iostream>
#include <system_error>

#include "asmc/common/errors.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace asmc::app {
namespace {

/// Errors cross MPI ranks as they were raised: InputError (exit 2) or NumericalFailure.
[[maybe_unused]] const bool codec_installed = [] {
  exec::set_error_codec(
      {[](const std::exception& e) { return dynamic_cast<const InputError*>(&e) ? 1 : 0; },
       [](int kind, const std::string& what) {
         if (kind == 1) throw InputError("", what);
         throw NumericalFailure(what);
       }});
  return true;
}();

}  // namespace

void write_checkpoint(OutputDir& out, const std::string& fp, const json& state,
                      const std::string& prefix) {
  json j;
  j["fingerprint"] = fp;
  j["state"] = state;
  std::ofstream(out.file(prefix + "checkpoint.json")) << j.dump() << "\n";
}

json load_checkpoint(const fs::path& dir, const std::string& fp) {
  const fs::path file = dir / "checkpoint.json";
  if (!fs::is_regular_file(file))
    throw InputError(file.string(), "--resume: no checkpoint here (nothing to resume)");
  json j;
  try {
    std::ifstream in(file);
    j = json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(file.string(), std::string("--resume: unreadable checkpoint: ") + e.what());
  }
  if (!j.contains("fingerprint") || j["fingerprint"] != fp || !j.contains("state"))
    throw InputError(file.string() + ": fingerprint",
                     "--resume: the checkpoint belongs to other inputs (file, scenario or --set)");
  return j["state"];
}

std::vector<json> load_checkpoint(const fs::path& dir, const std::string& fp, std::size_t n) {
  const json r = load_checkpoint(dir, fp);
  if (!r.is_array() || r.size() != n)
    throw InputError((dir / "checkpoint.json").string() + ": state",
                     "--resume: expected " + std::to_string(n) + " entries");
  return r.get<std::vector<json>>();
}

int commit_resumable(OutputDir& out, bool complete, const std::string& fp,
                     const std::vector<json>& units, const std::string& command) {
  if (!complete) write_checkpoint(out, fp, units);
  return commit_resumable(out, complete, command);
}

int commit_resumable(OutputDir& out, bool complete, const std::string& command) {
  out.commit();
  if (complete) {
    std::error_code ec;
    fs::remove(out.dir() / "checkpoint.json", ec);
    return 0;
  }
  std::cerr << "asmc " << command << ": interrupted; partial result written to "
            << out.dir().string() << ", continue with --resume\n";
  return 130;
}

}  // namespace asmc::app
