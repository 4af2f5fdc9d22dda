// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// Suite and sweep files for the `asmc check` / `asmc sweep` tests and benchmarks
/// (docs/check.md, docs/sweep.md): one place for the TOML text they share. Needs
/// ASMC_SOURCE_DIR (the repository root).
#include <filesystem>
#include <fstream>
#include <string>

namespace asmc_test {

/// `scenario = "<repo>/scenarios/chapter5/tss_5_1_1_smc.toml"`: the TSS of study 5.1.1.
inline std::string tss_scenario_line() {
  // appended piece by piece: GCC 12 at -O2 takes literal + string + literal for an overflow
  // (a false -Warray-bounds inside std::string's move)
  std::string line = "scenario = \"";
  line += ASMC_SOURCE_DIR;
  line += "/scenarios/chapter5/tss_5_1_1_smc.toml\"\n";
  return line;
}

/// A `[[parameter]]` table with a numeric range; `extra` adds keys (steps, scale, ...).
inline std::string parameter(const std::string& key, const std::string& low,
                             const std::string& high, const std::string& extra = "") {
  return "[[parameter]]\nkey = \"" + key + "\"\nlow = " + low + "\nhigh = " + high + "\n" + extra;
}

/// The two parameters most suites sample: the disturbance amplitude in [0, 2] (the
/// scenario's L follows it) and the margin rho of k = L + rho in [4, 8].
inline std::string disturbance_and_rho() {
  return parameter("disturbance.amplitude", "0.0", "2.0") +
         parameter("controller.rho", "4.0", "8.0");
}

/// The header of a TSS suite: scenario, cases, seed and the horizon t_end [s].
inline std::string tss_suite_head(int cases, int seed, const std::string& t_end) {
  return tss_scenario_line() + "cases = " + std::to_string(cases) +
         "\nseed = " + std::to_string(seed) + "\nset = [\"sim.t_end=" + t_end + "\"]\n";
}

/// Writes `text` to dir/name and returns the path.
inline std::filesystem::path write_text(const std::filesystem::path& dir, const std::string& name,
                                        const std::string& text) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

}  // namespace asmc_test
