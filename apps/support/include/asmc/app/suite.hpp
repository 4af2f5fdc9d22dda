// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// What `asmc check` and `asmc sweep` share (docs/check.md, docs/sweep.md): sampled scenario
/// parameters applied through the --set mechanism, seeded per-case draws; threads, MPI,
/// interruption and checkpoints come from distributed.hpp.
#include <Eigen/Dense>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "asmc/app/claims.hpp"
#include "asmc/app/distributed.hpp"
#include "asmc/app/output_dir.hpp"
#include "asmc/app/toml_reader.hpp"

namespace asmc::app {

/// One parameter of a suite: a scenario key path (any key a scenario file has, e.g.
/// "disturbance.amplitude" or "initial.x1") and how its values are drawn.
struct ParameterSpec {
  std::string key;
  std::string distribution;            // uniform | log_uniform | choice
  Eigen::VectorXd low, high;           // componentwise range (size 1 for a scalar key)
  bool vector = false;                 // the key holds an array
  std::vector<nlohmann::json> values;  // choice / explicit sweep values
  int steps = 0;                       // grid points (sweep)
  std::string where;                   // "suite.toml: parameter[i]", for messages
};

/// The value of each parameter in one case (spec order); null = the scenario's own value.
using CaseValues = std::vector<nlohmann::json>;

/// Reads the `[[parameter]]` tables. `sweep` accepts `steps`/`scale` for grids.
std::vector<ParameterSpec> read_parameters(const TomlSection& suite, bool sweep);

/// The --set assignments of a case (null values are left out), then `extra`.
std::vector<std::string> case_overrides(const std::vector<ParameterSpec>& specs,
                                        const CaseValues& values,
                                        const std::vector<std::string>& extra = {});

/// Seeded draw of case `index`: depends only on (seed, index), not on other cases or threads.
CaseValues sample_case(const std::vector<ParameterSpec>& specs, std::uint64_t seed,
                       std::size_t index);

/// Uniform in [0, 1) determined by (seed, a, b, c) alone (portable splitmix64 draws).
double unit_draw(std::uint64_t seed, std::size_t a, std::size_t b, std::size_t c);

/// A value as text for CSV cells and reports ("0.25", "0.1;0.2", "implicit").
std::string value_text(const nlohmann::json& v);
std::string number_text(double v);
/// Finite doubles as JSON numbers, NaN and infinities as null (and back).
nlohmann::json finite_or_null(double v);
double number_or_nan(const nlohmann::json& v);

/// A scenario path given in a suite: relative paths are relative to the suite's folder.
std::filesystem::path resolve_scenario(const TomlSection& suite, const std::string& key,
                                       const std::filesystem::path& suite_file);

/// Loads a case: the scenario with the overrides, simulated. InputError names the case.
RunData run_case(const std::filesystem::path& scenario, const std::vector<std::string>& overrides);

}  // namespace asmc::app
