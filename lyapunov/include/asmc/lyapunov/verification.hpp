// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// A whole verification problem of `asmc verify` (docs/verification.md) as plain data, built
/// and certified without TOML: the property's config (problems.hpp, or a formula problem), its
/// plant, the reaching-time premise of (2.5) and the search settings; `certify` runs the branch
/// and bound (on threads, optionally over the MPI ranks of exec/, interruptible and resumable)
/// and decides the verdict the report states. The command reads the TOML into this config and
/// writes report.json, replay.toml and the paving from the outcome.
#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "asmc/lyapunov/branch_and_bound.hpp"
#include "asmc/lyapunov/formula_property.hpp"
#include "asmc/lyapunov/problems.hpp"
#include "asmc/lyapunov/smc_properties.hpp"
#include "asmc/scalar/interval.hpp"

namespace asmc::lyapunov {

/// property = "formula": a user's margins on a box (formula_property.hpp). `where` prefixes
/// the formulas' error messages (the TOML key they came from).
struct FormulaProblemConfig {
  std::string name;
  std::vector<std::string> variables;
  IntervalVector box;
  std::vector<FormulaClaim> claims;
  bool strict = true;
  std::string where;
};
struct FormulaProblem {
  std::unique_ptr<Property> property;
};

/// The reaching-time bound (2.5) of an SMC problem whose claim is LyapunovDecrease: from the
/// initial box x1_0 x x2_0 (inside the verified box), within t_max (< 0: no limit).
struct ReachingConfig {
  IntervalVector x1_0, x2_0;
  double t_max = -1;
};

/// Everything a verification needs. `plant` is ignored by a formula problem.
struct VerificationConfig {
  std::variant<SmcProblemConfig, AdaptiveProblemConfig, ObserverProblemConfig, FormulaProblemConfig>
      problem;
  ProblemPlant plant = LinearPlantConfig{};
  std::optional<ReachingConfig> reaching;
  BnbSettings settings;
};

/// A built problem: the property with what a report needs of it (the built SMC, adaptive,
/// observer or formula problem: summaries, the law's parameter indices).
struct VerificationProblem {
  std::variant<SmcProblem, AdaptiveProblem, ObserverProblem, FormulaProblem> built;
  std::string equations;  ///< the seed's equations it checks ("user formulas" for formulas)
  std::optional<ReachingConfig> reaching;
  BnbSettings settings;
  const Property& property() const;
};
/// Builds the property (std::invalid_argument on a combination no builder covers, on a
/// reaching-time premise for another problem than an SMC decrease, and on a reaching box not
/// inside the verified one).
VerificationProblem build_verification(const VerificationConfig& config);

/// How `certify` runs the search. `threads` > 0 overrides settings.threads. `mpi`: every
/// MPI rank runs the same search and checks its share of each batch (exec::mpi_ranks; false:
/// this process alone). `interruptible`: SIGINT/SIGTERM (exec::install_interrupt_handlers),
/// polled before every batch on every rank, stop the search with a resumable state.
/// `resume`: continue from such a state. `progress`: told the boxes so far before each batch.
struct CertifyOptions {
  int threads = 0;
  bool mpi = false;
  bool interruptible = false;
  std::optional<BnbState> resume;
  std::function<void(long boxes, long max_boxes)> progress;
};

/// The report's verdict: the search's, undecided where a reaching-time bound exceeds t_max or
/// a refutation has no re-checked point; `reason` says why it is undecided.
struct VerificationOutcome {
  BnbRun run;
  BnbSettings settings;  ///< as run (threads resolved, leaves kept)
  Verdict verdict = Verdict::Undecided;
  std::string reason;
  std::optional<ReachingTimeBound> reaching;  ///< the bound (2.5) from the initial box
  bool within_t_max = true;
};
VerificationOutcome certify(const VerificationProblem& problem, const CertifyOptions& options = {});
/// The decision alone, for a search run elsewhere.
VerificationOutcome decide(const VerificationProblem& problem, BnbRun run,
                           const BnbSettings& settings);

}  // namespace asmc::lyapunov
