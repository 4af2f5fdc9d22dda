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
#include "asmc/model/hexapod.hpp"
#include "asmc/singularity/map.hpp"

namespace asmc::app {

struct VerifyProblem;

struct VerificationSpec {
  std::string id, text, seed, expect, note;
  /// What the paving of a 2-D problem shows (`paving_caption`): the figure goes into the
  /// report with this sentence when the problem has two free variables.
  std::string paving_caption;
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

/// A `[[singularity_map]]` of the manifest: a singularity scenario (scenarios/singularity/,
/// its [plant] and [singularity.map]) mapped into the report with a sentence on what it shows.
struct SingularityMapSpec {
  std::string id, caption;
  HexapodParameters params;
  singularity::MapSpec map;
};

/// Reads and validates every [[singularity_map]] (its scenario's [plant] and
/// [singularity] length, rank_tolerance and map; optional `points` replaces the grid). Runs
/// only when `only` is empty or names "singularity"; `quick` caps the grid at 101 x 101.
std::vector<SingularityMapSpec> parse_singularity_maps(const TomlSection& root,
                                                       const std::filesystem::path& base,
                                                       const std::vector<std::string>& only,
                                                       bool quick);

/// Computes each map in this process (asmc::singularity through map_block), writes
/// singularity/<id>/ (map.csv, locus.csv, coordinate_locus.csv, map.png, summary.json) and
/// returns the report's markdown section.
std::string run_singularity_maps(const std::vector<SingularityMapSpec>& specs, OutputDir& out);

}  // namespace asmc::app
