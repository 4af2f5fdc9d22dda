// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// What `asmc check` and `asmc sweep` share (docs/check.md, docs/sweep.md): the
/// [[parameter]] tables read into analysis/'s ParameterSpec (the seeded draws live there),
/// applied through the --set mechanism; threads, MPI, interruption and checkpoints come from
/// distributed.hpp.
#include <Eigen/Dense>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "asmc/analysis/run_metrics.hpp"
#include "asmc/analysis/sampling.hpp"
#include "asmc/app/claims.hpp"
#include "asmc/app/distributed.hpp"
#include "asmc/app/output_dir.hpp"
#include "asmc/app/toml_reader.hpp"

namespace asmc::app {

using analysis::CaseValues;
using analysis::finite_or_null;
using analysis::number_or_nan;
using analysis::number_text;
using analysis::ParameterSpec;
using analysis::sample_case;
using analysis::unit_draw;

/// Reads the `[[parameter]]` tables. `sweep` accepts `steps`/`scale` for grids.
std::vector<ParameterSpec> read_parameters(const TomlSection& suite, bool sweep);

/// The --set assignments of a case (null values are left out), then `extra`.
std::vector<std::string> case_overrides(const std::vector<ParameterSpec>& specs,
                                        const CaseValues& values,
                                        const std::vector<std::string>& extra = {});

/// A value as text for reports ("0.25", "0.1;0.2", "implicit"), numbers in the shortest
/// round-trip format (asmc/common/shortest.hpp).
std::string value_text(const nlohmann::json& v);
/// The CSV columns of a parameter, one value each: its key, or key[0], key[1], ... for an
/// array-valued key (docs/check.md, "Outputs").
std::vector<std::string> value_columns(const ParameterSpec& p);
/// ",cell" per column of `p` for the value v (empty cells for null, the scenario's own
/// value); strings are CSV-quoted.
std::string value_cells(const ParameterSpec& p, const nlohmann::json& v);

/// A scenario path given in a suite: relative paths are relative to the suite's folder.
std::filesystem::path resolve_scenario(const TomlSection& suite, const std::string& key,
                                       const std::filesystem::path& suite_file);

/// Loads a case: the scenario with the overrides, simulated. InputError names the case.
RunData run_case(const std::filesystem::path& scenario, const std::vector<std::string>& overrides);

}  // namespace asmc::app
