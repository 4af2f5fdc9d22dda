// SPDX-License-Identifier: GPL-3.0-or-later
// A verification problem built from its config and certified (asmc/lyapunov/verification.hpp).
#include "asmc/lyapunov/verification.hpp"

#include <memory>
#include <stdexcept>

#include "asmc/common/shortest.hpp"
#include "asmc/exec/executor.hpp"

namespace asmc::lyapunov {
namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

/// The reaching premise of (2.5): an SMC decrease problem, the initial box inside x1 x x2.
void check_reaching(const VerificationConfig& config) {
  const auto* smc = std::get_if<SmcProblemConfig>(&config.problem);
  if (!smc || smc->claim != SmcClaim::LyapunovDecrease)
    throw std::invalid_argument(
        "a reaching-time bound (2.5) needs an SMC problem with the Lyapunov-decrease claim");
  const ReachingConfig& r = *config.reaching;
  const Eigen::Index n = smc->x1.size();
  if (r.x1_0.size() != n || r.x2_0.size() != n)
    throw std::invalid_argument("the reaching-time initial box needs n rows in x1 and x2");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!boost::numeric::subset(r.x1_0(i), smc->x1(i)) ||
        !boost::numeric::subset(r.x2_0(i), smc->x2(i)))
      throw std::invalid_argument("the initial box must lie inside the verified box");
}

/// The search spread over exec's MPI ranks (every rank the same search, its share of each
/// batch) and stopped by SIGINT/SIGTERM on any rank before the next batch.
BnbDistribution distribution(const CertifyOptions& o) {
  BnbDistribution d;
  if (o.mpi) {
    const exec::Ranks ranks = exec::mpi_ranks();
    d.rank = ranks.rank;
    d.size = ranks.size;
    auto shares = std::make_shared<exec::RankShares>();
    d.share = [shares](std::size_t count) { return shares->share(count); };
    d.all_gather = [shares](std::size_t count, const std::vector<std::vector<double>>& mine) {
      return shares->all_gather(count, mine);
    };
  }
  if (o.interruptible)
    d.stop = [] {
      exec::test_interrupt_tick();  // a tick per batch on every rank: the same batch everywhere
      return exec::interrupt_requested_anywhere();
    };
  d.progress = o.progress;
  return d;
}

}  // namespace

const Property& VerificationProblem::property() const {
  return *std::visit([](const auto& b) -> const Property* { return b.property.get(); }, built);
}

VerificationProblem build_verification(const VerificationConfig& config) {
  if (config.reaching) check_reaching(config);
  VerificationProblem v;
  v.reaching = config.reaching;
  v.settings = config.settings;
  std::visit(Overloaded{[&](const SmcProblemConfig& c) {
                          SmcProblem p = build_smc_problem(c, config.plant);
                          v.equations = config.reaching ? "(2.5)" : p.equations;
                          v.built = std::move(p);
                        },
                        [&](const AdaptiveProblemConfig& c) {
                          v.equations = "(2.17)-(2.20), section 2.3.2";
                          v.built = build_adaptive_problem(c, config.plant);
                        },
                        [&](const ObserverProblemConfig& c) {
                          v.equations = "(3.11)-(3.14), (3.19)-(3.27)";
                          v.built = build_observer_problem(c, config.plant);
                        },
                        [&](const FormulaProblemConfig& c) {
                          v.equations = "user formulas";
                          v.built = FormulaProblem{std::make_unique<MarginProperty<FormulaMargins>>(
                              make_formula_property(c.name, c.variables, c.box, c.claims, c.strict,
                                                    c.where))};
                        }},
             config.problem);
  return v;
}

VerificationOutcome decide(const VerificationProblem& problem, BnbRun run,
                           const BnbSettings& settings) {
  VerificationOutcome d;
  d.run = std::move(run);
  d.settings = settings;
  const BnbResult& r = d.run.result;
  d.verdict = r.verdict;
  if (problem.reaching) {
    const ReachingConfig& q = *problem.reaching;
    const SmcProblem& smc = std::get<SmcProblem>(problem.built);
    d.reaching =
        compute_reaching_time_bound(q.x1_0, q.x2_0, smc.law.c, smc.law.x1_target, smc.rate);
    d.within_t_max = q.t_max < 0 || d.reaching->upper <= q.t_max;
    // (2.5) bounds the reaching time from above: a bound beyond t_max proves nothing either
    // way, so it is undecided, never refuted (refuted means a counterexample exists).
    if (d.verdict == Verdict::Certified && !d.within_t_max) {
      d.verdict = Verdict::Undecided;
      d.reason = "the certified bound " + shortest_text(d.reaching->upper) +
                 " s exceeds t_max = " + shortest_text(q.t_max) +
                 " s; (2.5) is an upper bound, so this is not a counterexample";
    }
  }
  if (d.verdict == Verdict::Refuted && !r.counterexample) {
    d.verdict = Verdict::Undecided;
    d.reason = "a box failed everywhere but no point counterexample was re-checked";
  }
  if (d.verdict == Verdict::Undecided && d.reason.empty())
    d.reason = r.budget_exhausted ? "the box budget (search.max_boxes) ran out"
                                  : "boxes reached search.min_width undecided";
  return d;
}

VerificationOutcome certify(const VerificationProblem& problem, const CertifyOptions& options) {
  BnbSettings settings = problem.settings;
  if (options.threads != 0) settings.threads = exec::worker_threads(options.threads);
  check_interval_rounding();
  settings.keep_leaves = true;
  const BnbState* from = options.resume ? &*options.resume : nullptr;
  BnbRun run = verify(problem.property(), settings, distribution(options), from);
  return decide(problem, std::move(run), settings);
}

}  // namespace asmc::lyapunov
