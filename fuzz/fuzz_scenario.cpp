// SPDX-License-Identifier: GPL-3.0-or-later
/// \file
/// Fuzz target: the scenario reader `asmc::app::load_scenario`, the entry point of
/// `asmc simulate` (and of check's and sweep's cases). The input is the scenario file's
/// text, written to a private temporary file and loaded as simulate loads it. A clean
/// refusal is an InputError; anything else is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "asmc/app/scenario.hpp"
#include "asmc/common/errors.hpp"

namespace {

const std::filesystem::path& scratch_file() {
  static const std::filesystem::path p =
      std::filesystem::temp_directory_path() /
      ("asmc-fuzz-scenario-" + std::to_string(getpid()) + ".toml");
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream f(scratch_file(), std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)asmc::app::load_scenario(scratch_file());
  } catch (const asmc::InputError&) {
    // the clean refusal
  }
  std::filesystem::remove(scratch_file());
  return 0;
}
