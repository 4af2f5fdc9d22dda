// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Branch and bound over boxes (SPEC 6). Boxes are taken largest first (normalized width,
/// ties by creation order), checked in batches by `threads` std::threads, and the results
/// merged in batch order, so the outcome is the same for any thread count. Each box ends
///   certified   the property holds on all of it;
///   refuted     it fails on all of it;
///   undecided   it reached `min_width` (normalized) or the budget ran out.
/// Undecided boxes have their midpoint tried as a counterexample: rigorously (intervals on
/// the degenerate box) and re-checked in double; the first one (in processing order) is
/// reported. Splitting: the property's hint (sign of sigma_i), else the smear rule
/// (largest |dm/dx_i| w_i), else the largest normalized width.
#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "asmc/lyapunov/property.hpp"

namespace asmc::lyapunov {

enum class SplitRule { LargestWidth, Smear };
enum class Verdict { Certified, Refuted, Undecided };
std::string to_string(Verdict v);
std::string to_string(BoxVerdict v);
std::string to_string(SplitRule r);
std::string to_string(EnclosureForm f);

struct BnbSettings {
  long max_boxes = 200000;  ///< budget: boxes checked
  double min_width = 1e-3;  ///< normalized (by the domain's width) side below which a box stops
  SplitRule split = SplitRule::Smear;
  EnclosureForm form = EnclosureForm::Best;
  bool use_hints = true;  ///< split where the property asks (sigma_i = 0)
  int threads = 2;
  int batch = 64;           ///< boxes per parallel batch (fixed: determinism)
  bool keep_leaves = true;  ///< record every final box (for pavings)
  bool stop_at_counterexample = false;
};

struct Leaf {
  IntervalVector box;
  BoxVerdict verdict;
  int depth;
};

struct Counterexample {
  Eigen::VectorXd point;
  double margin_double;  ///< margin_at(point): the double re-check
  bool rechecked;        ///< the double re-check agrees (margin > 0, >= 0 for strict)
};

struct BnbResult {
  Verdict verdict = Verdict::Undecided;
  /// Fractions of the domain's normalized volume (variables of zero width do not count).
  double certified_fraction = 0, refuted_fraction = 0, undecided_fraction = 0;
  long boxes = 0;  ///< boxes checked
  int max_depth = 0;
  double seconds = 0;
  long mean_value_helped = 0;  ///< boxes where the mean-value form tightened a margin
  bool budget_exhausted = false;
  std::optional<Counterexample> counterexample;
  std::vector<Leaf> leaves;
};

/// Runs the search. Calls check_interval_rounding() first (throws NumericalFailure).
BnbResult verify(const Property& property, const BnbSettings& settings = {});

/// A box waiting in the queue (largest normalized width first, then lowest id).
struct BnbNode {
  IntervalVector box;
  int depth = 0;
  long id = 0;
  double key = 0;
};

/// The search between two batches: what a checkpoint holds. `result` is the finished part
/// (fractions, counters, leaves, counterexample); `queue` the boxes still to check.
struct BnbState {
  std::vector<BnbNode> queue;
  long next_id = 0;
  BnbResult result;
};

/// How a search is spread over processes and stopped (apps/ supplies MPI and SIGINT).
/// Every process runs the same search: process `rank` of `size` checks its share of the
/// boxes k of a batch (on its own threads), then `all_gather` hands every process the packets
/// of all boxes, so all of them merge the same outcomes in the same order and the result does
/// not depend on `size` nor on the shares. `stop` is asked before every batch and must give
/// the same answer on every process.
struct BnbDistribution {
  int rank = 0, size = 1;
  /// This process's boxes k of a batch of `count`, increasing; the shares of all processes
  /// partition [0, count). Empty: the boxes with k % size == rank.
  std::function<std::vector<std::size_t>(std::size_t count)> share;
  /// `mine`: this process's packets, in k order; returns the `count` packets of the batch.
  std::function<std::vector<std::vector<double>>(std::size_t count,
                                                 const std::vector<std::vector<double>>& mine)>
      all_gather;
  std::function<bool()> stop;
  /// Told before every batch the boxes decided so far and the budget (progress lines; may
  /// be empty).
  std::function<void(long boxes, long max_boxes)> progress;
};

struct BnbRun {
  BnbResult result;          ///< complete when !interrupted; else the finished part only
  bool interrupted = false;  ///< `stop` said so: `state` continues the search
  BnbState state;
};

/// The resumable, distributable search: starts from `from` (nullptr: the whole domain).
/// verify(p, s, {}, nullptr).result equals verify(p, s); a search stopped and resumed from
/// its state gives the same result as one run straight through.
BnbRun verify(const Property& property, const BnbSettings& settings,
              const BnbDistribution& distribution, const BnbState* from);

/// Normalized volume of `box` relative to `domain` (sides of zero domain width skipped).
double normalized_volume(const IntervalVector& box, const IntervalVector& domain);

}  // namespace asmc::lyapunov
