// SPDX-License-Identifier: GPL-3.0-or-later
// Checkpoints in an --out folder and the end of a resumable run (asmc/app/distributed.hpp);
// the executor itself is exec/ (asmc/exec/executor.hpp).
#include "asmc/app/distributed.hpp"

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

exec::Units load_checkpoint(const fs::path& dir, const std::string& fp, std::size_t n) {
  try {
    return exec::read_checkpoint_units(dir / "checkpoint.json", fp, n);
  } catch (const exec::CheckpointError& e) {
    throw InputError(e.where(), e.what());
  }
}

int commit_resumable(OutputDir& out, bool complete, const std::string& fp,
                     const std::vector<json>& units, const std::string& command) {
  if (!complete) write_checkpoint_as(out, fp, units);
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
