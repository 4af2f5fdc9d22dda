// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The verification section of `asmc reproduce` (docs/reproduce.md): the manifest's
/// `[[verification]]` tables name `asmc verify` problems (scenarios/verify/), what the seed
/// claims and the verdict that agrees with it; the report gets their verdicts.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "asmc/app/output_dir.hpp"
#include "asmc/app/toml_reader.hpp"

namespace asmc::app {

struct VerifyProblem;

struct VerificationSpec {
  std::string id, text, seed, expect, note;
  std::filesystem::path problem;
  std::shared_ptr<VerifyProblem> loaded;
};

/// Reads and validates every [[verification]] of the manifest (each problem file is loaded,
/// so bad input stops before anything runs). Runs only when `only` is empty or names "verify".
std::vector<VerificationSpec> parse_verifications(const TomlSection& root,
                                                  const std::filesystem::path& base,
                                                  const std::filesystem::path& out,
                                                  const std::vector<std::string>& only);

struct VerificationTally {
  int agree = 0, disagree = 0;  // verdict as the manifest expects, or not
};

/// Runs them, writing verify/<id>/report.json (and paving, replay) into `out`; returns the
/// markdown section of report.md.
std::string run_verifications(const std::vector<VerificationSpec>& specs, OutputDir& out,
                              VerificationTally& tally);

}  // namespace asmc::app
