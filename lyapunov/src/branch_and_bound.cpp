// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/lyapunov/branch_and_bound.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <utility>

#include "asmc/common/errors.hpp"
#include "asmc/exec/worker_pool.hpp"

namespace asmc::lyapunov {

std::string to_string(Verdict v) {
  switch (v) {
    case Verdict::Certified:
      return "certified";
    case Verdict::Refuted:
      return "refuted";
    case Verdict::Undecided:
      break;
  }
  return "undecided";
}
std::string to_string(BoxVerdict v) {
  switch (v) {
    case BoxVerdict::Certified:
      return "certified";
    case BoxVerdict::Refuted:
      return "refuted";
    case BoxVerdict::Undecided:
      break;
  }
  return "undecided";
}
std::string to_string(SplitRule r) {
  return r == SplitRule::Smear ? "smear" : "largest";
}
std::string to_string(EnclosureForm f) {
  switch (f) {
    case EnclosureForm::Natural:
      return "natural";
    case EnclosureForm::MeanValue:
      return "mean_value";
    case EnclosureForm::Best:
      break;
  }
  return "best";
}

double normalized_volume(const IntervalVector& box, const IntervalVector& domain) {
  double v = 1.0;
  for (Eigen::Index i = 0; i < box.size(); ++i) {
    const double W = boost::numeric::width(domain(i));
    if (W > 0) v *= boost::numeric::width(box(i)) / W;
  }
  return v;
}

namespace {

using Node = BnbNode;  // key: largest normalized width
double largest_width(const IntervalVector& box, const IntervalVector& domain, int* index) {
  double best = -1;
  for (Eigen::Index i = 0; i < box.size(); ++i) {
    const double W = boost::numeric::width(domain(i));
    if (W <= 0) continue;
    const double w = boost::numeric::width(box(i)) / W;
    if (w > best) best = w, *index = static_cast<int>(i);
  }
  return best;
}

/// A persistent pool for the batches (exec's WorkerPool): threads - 1 workers started once
/// per search, the caller works too. A thread that cannot start stops the ones already
/// started and is reported (NumericalFailure), never a hang.
exec::WorkerPool batch_pool(int threads) {
  try {
    return exec::WorkerPool(threads - 1);
  } catch (const exec::ThreadStartFailure& e) {
    throw NumericalFailure("could not start search thread " + std::to_string(e.started() + 1) +
                           " of " + std::to_string(threads) + ": " + e.what());
  }
}

struct Outcome {
  BoxCheck check;
  bool tried_point = false;
  bool point_violated = false;
  Eigen::VectorXd point;
  double point_margin = 0;
  // What merge does with the box, prepared on the worker (Search::prepare): finish it with
  // its normalized volume, or split it into the node's own box (lower part) and `upper`.
  bool splits = false;
  double volume = 0;
  IntervalVector upper;
  double key_lower = 0, key_upper = 0;
};

/// The queue of boxes in NodeOrder (largest key first, then the smallest id): one FIFO per
/// key, since boxes are pushed in increasing id (a split's two children get the next two) and
/// keys repeat (widths halve). Pops what a binary heap in NodeOrder pops, in O(log keys).
class NodeQueue {
 public:
  bool empty() const { return buckets_.empty(); }
  void push(Node&& n) {
    std::deque<Node>& q = buckets_[n.key];
    if (q.empty() || q.back().id < n.id) {
      q.push_back(std::move(n));
      return;
    }
    // out of order (never from the search itself): keep the bucket sorted by id
    const auto at = std::upper_bound(q.begin(), q.end(), n.id,
                                     [](long id, const Node& m) { return id < m.id; });
    q.insert(at, std::move(n));
  }
  Node pop() {
    const auto first = buckets_.begin();
    Node n = std::move(first->second.front());
    first->second.pop_front();
    if (first->second.empty()) buckets_.erase(first);
    return n;
  }

 private:
  std::map<double, std::deque<Node>, std::greater<double>> buckets_;
};

/// An outcome as doubles (bit for bit) for the processes' exchange, and back.
std::vector<double> pack(const Outcome& o) {
  std::vector<double> p{static_cast<double>(o.check.verdict),
                        o.check.mean_value_helped ? 1.0 : 0.0,
                        static_cast<double>(o.check.hint.index),
                        o.check.hint.value,
                        o.tried_point ? 1.0 : 0.0,
                        o.point_violated ? 1.0 : 0.0,
                        o.point_margin,
                        static_cast<double>(o.check.smear.size())};
  p.insert(p.end(), o.check.smear.begin(), o.check.smear.end());
  if (o.tried_point) p.insert(p.end(), o.point.data(), o.point.data() + o.point.size());
  return p;
}
Outcome unpack(const std::vector<double>& p) {
  Outcome o;
  o.check.verdict = static_cast<BoxVerdict>(static_cast<int>(p.at(0)));
  o.check.mean_value_helped = p.at(1) != 0;
  o.check.hint.index = static_cast<int>(p.at(2));
  o.check.hint.value = p.at(3);
  o.tried_point = p.at(4) != 0;
  o.point_violated = p.at(5) != 0;
  o.point_margin = p.at(6);
  const auto ns = static_cast<std::size_t>(p.at(7));
  o.check.smear.assign(p.begin() + 8, p.begin() + 8 + static_cast<std::ptrdiff_t>(ns));
  const auto rest = p.size() - 8 - ns;
  o.point = Eigen::Map<const Eigen::VectorXd>(p.data() + 8 + ns, static_cast<Eigen::Index>(rest));
  return o;
}

/// One search: the property, its settings and domain, the queue and the result so far.
/// verify() below runs its steps: seed, then batches of take, evaluate and merge, then the
/// verdict.
class Search {
 public:
  Search(const Property& property, const BnbSettings& s, const BnbDistribution& dist, BnbRun& run)
      : property_(property),
        s_(s),
        dist_(dist),
        domain_(property.domain()),
        run_(run),
        r_(run.result),
        batch_(std::max(1, s.batch)),
        size_(static_cast<std::size_t>(std::max(1, dist.size))),
        rank_(static_cast<std::size_t>(std::max(0, dist.rank))),
        pool_(batch_pool(std::max(1, s.threads))) {}

  /// The whole domain, or the queue and result of a stopped search.
  void seed(const BnbState* from) {
    if (from != nullptr) {
      r_ = from->result;
      next_id_ = from->next_id;
      for (const Node& n : from->queue) push(Node(n));  // (key, id) orders them totally
      return;
    }
    int dummy = 0;
    push({domain_, 0, next_id_++, largest_width(domain_, domain_, &dummy)});
  }

  /// Batches until the queue is empty, the budget is spent or `stop` says so.
  void run_batches() {
    while (!queue_.empty()) {
      if (r_.boxes >= s_.max_boxes || (s_.stop_at_counterexample && r_.counterexample)) {
        drain_budget();
        return;
      }
      if (dist_.progress) dist_.progress(r_.boxes, s_.max_boxes);
      if (dist_.stop && dist_.stop()) {
        run_.interrupted = true;
        return;
      }
      take_batch();
      evaluate_batch();
      for (std::size_t k = 0; k < work_.size(); ++k) merge(work_[k], out_[k]);
    }
  }

  /// The state a resumed search starts from (the queue in order).
  void keep_state() {
    run_.state.next_id = next_id_;
    run_.state.result = r_;
    while (!queue_.empty()) run_.state.queue.push_back(pop());
  }

  /// The fractions capped at 1 and the verdict.
  void conclude() {
    // each fraction is a sum of volumes rounded one by one: over thousands of boxes it can
    // end a few ulps above 1, which no share of the domain can be
    for (double* f : {&r_.certified_fraction, &r_.refuted_fraction, &r_.undecided_fraction})
      *f = std::min(*f, 1.0);
    if (r_.counterexample)
      r_.verdict = Verdict::Refuted;
    else if (r_.undecided_fraction == 0.0 && r_.refuted_fraction == 0.0)
      r_.verdict = Verdict::Certified;
    else
      r_.verdict = Verdict::Undecided;
  }

 private:
  /// The budget is spent: every box still queued ends undecided.
  void drain_budget() {
    r_.budget_exhausted = r_.boxes >= s_.max_boxes;
    while (!queue_.empty()) {
      Node n = pop();
      finish(n, BoxVerdict::Undecided, normalized_volume(n.box, domain_));
    }
  }

  void push(Node&& n) { queue_.push(std::move(n)); }
  Node pop() { return queue_.pop(); }

  /// The next batch into work_ (its storage reused batch after batch).
  void take_batch() {
    work_.clear();
    while (!queue_.empty() && static_cast<int>(work_.size()) < batch_) work_.push_back(pop());
  }

  /// The outcome of each box of work_ into out_: on this process's threads, or shared among
  /// the processes and gathered (every process then holds every outcome, in batch order).
  /// out_'s slots keep their storage, so a batch allocates nothing on one process.
  void evaluate_batch() {
    const std::vector<Node>& work = work_;
    std::vector<Outcome>& out = out_;
    out.resize(work.size());
    if (size_ == 1) {
      pool_.run(work.size(), job_);  // check and prepare
      return;
    }
    std::vector<std::size_t> mine;
    if (dist_.share)
      mine = dist_.share(work.size());
    else
      for (std::size_t k = rank_; k < work.size(); k += size_) mine.push_back(k);
    std::vector<std::vector<double>> packets(mine.size());
    pool_.run(mine.size(), [&](std::size_t m) {
      evaluate(work[mine[m]], out[mine[m]]);
      packets[m] = pack(out[mine[m]]);
    });
    const auto all = dist_.all_gather(work.size(), packets);
    for (std::size_t k = 0; k < work.size(); ++k) out[k] = unpack(all.at(k));
    pool_.run(work.size(), [this](std::size_t k) { prepare(work_[k], out_[k]); });
  }

  /// The property on one box into o (overwritten, its storage reused); an undecided box has
  /// its midpoint tried as a counterexample.
  void evaluate(const Node& n, Outcome& o) const {
    property_.check_into(n.box, s_.form, o.check);
    o.tried_point = o.point_violated = false;
    o.point_margin = 0;
    if (o.check.verdict == BoxVerdict::Undecided) {
      o.tried_point = true;
      midpoint_into(n.box, o.point);
      o.point_violated =
          o.check.midpoint_checked ? o.check.midpoint_violated : property_.violated_at(o.point);
      if (o.point_violated) o.point_margin = property_.margin_at(o.point);
    }
  }

  /// What merge will do with a checked box, computed where the box was checked (in
  /// parallel): a decided box, or an undecided one at min_width, is finished with its
  /// volume; another is split, its lower part written into n's box, its upper into o.upper.
  void prepare(Node& n, Outcome& o) const {
    o.splits = false;
    int index = -1;
    if (o.check.verdict == BoxVerdict::Undecided) {
      const double widest = largest_width(n.box, domain_, &index);
      o.splits = widest >= s_.min_width && index >= 0;
    }
    if (!o.splits) {
      o.volume = normalized_volume(n.box, domain_);
      return;
    }
    const auto [at, along] = split_point(n.box, o.check, index);
    o.upper = n.box;  // no allocation once o.upper has the box's size
    o.upper(along) = Interval(at, n.box(along).upper());
    n.box(along) = Interval(n.box(along).lower(), at);
    int d = 0;
    o.key_lower = largest_width(n.box, domain_, &d);
    o.key_upper = largest_width(o.upper, domain_, &d);
  }

  /// One box's outcome into the result: counters, counterexample, and a decided box
  /// finished or an undecided one split (or finished at min_width), as prepare() decided.
  void merge(Node& n, Outcome& o) {
    ++r_.boxes;
    r_.max_depth = std::max(r_.max_depth, n.depth);
    if (o.check.mean_value_helped) ++r_.mean_value_helped;
    if (o.point_violated && !r_.counterexample) {
      const bool agrees = property_.strict() ? o.point_margin >= 0.0 : o.point_margin > 0.0;
      r_.counterexample = Counterexample{o.point, o.point_margin, agrees};
    }
    if (o.check.verdict != BoxVerdict::Undecided) {
      if (o.check.verdict == BoxVerdict::Refuted && !r_.counterexample) {
        const Eigen::VectorXd c = midpoint(n.box);
        const double m = property_.margin_at(c);
        const bool agrees = property_.strict() ? m >= 0.0 : m > 0.0;
        r_.counterexample = Counterexample{c, m, agrees};
      }
      finish(n, o.check.verdict, o.volume);
      return;
    }
    if (!o.splits) {
      finish(n, BoxVerdict::Undecided, o.volume);
      return;
    }
    // the lower part in n's own box, the upper one in o.upper, which takes a spare box back
    const long lower_id = next_id_++, upper_id = next_id_++;
    push({std::move(n.box), n.depth + 1, lower_id, o.key_lower});
    push({std::move(o.upper), n.depth + 1, upper_id, o.key_upper});
    if (!spare_.empty()) {
      o.upper = std::move(spare_.back());
      spare_.pop_back();
    }
  }

  /// Where to split a box: {at, along} at the property's hint, else along the largest smear,
  /// else the widest side (`widest`), at the midpoint.
  std::pair<double, int> split_point(const IntervalVector& box, const BoxCheck& check,
                                     int widest) const {
    if (s_.use_hints && check.hint.index >= 0) {
      const Interval& xi = box(check.hint.index);
      const double W = boost::numeric::width(domain_(check.hint.index));
      const double lo = xi.lower(), hi = xi.upper(), v = check.hint.value;
      if (W > 0 && (hi - lo) / W >= s_.min_width && v > lo + 0.1 * (hi - lo) &&
          v < hi - 0.1 * (hi - lo))
        return {v, check.hint.index};
    }
    int index = widest;
    if (s_.split == SplitRule::Smear && !check.smear.empty()) {
      double best = 0;
      int bi = -1;
      for (Eigen::Index i = 0; i < box.size(); ++i) {
        const double W = boost::numeric::width(domain_(i));
        if (W <= 0 || boost::numeric::width(box(i)) / W < s_.min_width) continue;
        if (check.smear[i] > best) best = check.smear[i], bi = static_cast<int>(i);
      }
      if (bi >= 0) index = bi;
    }
    return {value_of(box(index)), index};
  }

  /// A final box: its volume `vol` to the verdict's fraction, and a leaf if leaves are kept.
  /// n's box goes to the leaf, or back to the spare boxes.
  void finish(Node& n, BoxVerdict v, double vol) {
    if (v == BoxVerdict::Certified) r_.certified_fraction += vol;
    if (v == BoxVerdict::Refuted) r_.refuted_fraction += vol;
    if (v == BoxVerdict::Undecided) r_.undecided_fraction += vol;
    if (s_.keep_leaves)
      r_.leaves.push_back({std::move(n.box), v, n.depth});
    else
      spare_.push_back(std::move(n.box));
  }

  const Property& property_;
  const BnbSettings& s_;
  const BnbDistribution& dist_;
  const IntervalVector domain_;
  BnbRun& run_;
  BnbResult& r_;
  const int batch_;
  const std::size_t size_, rank_;
  exec::WorkerPool pool_;
  NodeQueue queue_;
  long next_id_ = 0;
  std::vector<Node> work_;             // the batch being checked
  std::vector<Outcome> out_;           // its outcomes
  std::vector<IntervalVector> spare_;  // boxes of finished nodes, for new ones
  const std::function<void(std::size_t)> job_ = [this](std::size_t k) {
    evaluate(work_[k], out_[k]);
    prepare(work_[k], out_[k]);
  };
};

}  // namespace

BnbResult verify(const Property& property, const BnbSettings& s) {
  return verify(property, s, {}, nullptr).result;
}

BnbRun verify(const Property& property, const BnbSettings& s, const BnbDistribution& dist,
              const BnbState* from) {
  check_interval_rounding();
  const auto start = std::chrono::steady_clock::now();
  BnbRun run;
  Search search(property, s, dist, run);
  search.seed(from);
  const double earlier_seconds = run.result.seconds;
  search.run_batches();
  run.result.seconds =
      earlier_seconds +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (run.interrupted)
    search.keep_state();
  else
    search.conclude();
  return run;
}

}  // namespace asmc::lyapunov
