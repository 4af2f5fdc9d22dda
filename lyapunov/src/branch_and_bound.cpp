// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/lyapunov/branch_and_bound.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>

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
struct NodeOrder {
  bool operator()(const Node& a, const Node& b) const {
    if (a.key != b.key) return a.key < b.key;  // larger key first
    return a.id > b.id;                        // then older first
  }
};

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
      finish(n, BoxVerdict::Undecided);
    }
  }

  /// The queue is a binary heap in a vector (the order of std::priority_queue with
  /// NodeOrder), so that boxes can be moved out of it.
  void push(Node&& n) {
    queue_.push_back(std::move(n));
    std::push_heap(queue_.begin(), queue_.end(), NodeOrder{});
  }
  Node pop() {
    std::pop_heap(queue_.begin(), queue_.end(), NodeOrder{});
    Node n = std::move(queue_.back());
    queue_.pop_back();
    return n;
  }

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
      pool_.run(work.size(), job_);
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
      o.point_violated = property_.violated_at(o.point);
      if (o.point_violated) o.point_margin = property_.margin_at(o.point);
    }
  }

  /// One box's outcome into the result: counters, counterexample, and a decided box
  /// finished or an undecided one split (or finished at min_width).
  void merge(Node& n, const Outcome& o) {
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
      finish(n, o.check.verdict);
      return;
    }
    int index = -1;
    const double widest = largest_width(n.box, domain_, &index);
    if (widest < s_.min_width || index < 0) {
      finish(n, BoxVerdict::Undecided);
      return;
    }
    split(n, o.check, index);
  }

  /// Splits n in two: at the property's hint, else along the largest smear, else the
  /// widest side (`widest`), at the midpoint.
  void split(Node& n, const BoxCheck& check, int widest) {
    int index = widest;
    double at = 0;
    bool have = false;
    if (s_.use_hints && check.hint.index >= 0) {
      const Interval& xi = n.box(check.hint.index);
      const double W = boost::numeric::width(domain_(check.hint.index));
      const double lo = xi.lower(), hi = xi.upper(), v = check.hint.value;
      if (W > 0 && (hi - lo) / W >= s_.min_width && v > lo + 0.1 * (hi - lo) &&
          v < hi - 0.1 * (hi - lo)) {
        index = check.hint.index, at = v, have = true;
      }
    }
    if (!have && s_.split == SplitRule::Smear && !check.smear.empty()) {
      double best = 0;
      int bi = -1;
      for (Eigen::Index i = 0; i < n.box.size(); ++i) {
        const double W = boost::numeric::width(domain_(i));
        if (W <= 0 || boost::numeric::width(n.box(i)) / W < s_.min_width) continue;
        if (check.smear[i] > best) best = check.smear[i], bi = static_cast<int>(i);
      }
      if (bi >= 0) index = bi;
    }
    if (!have) at = value_of(n.box(index));
    // b in a recycled box (no allocation once boxes are finished), a in n's own
    Node b{spare_box(), n.depth + 1, 0, 0};
    b.box = n.box;
    b.box(index) = Interval(at, n.box(index).upper());
    Node a{std::move(n.box), n.depth + 1, next_id_++, 0};
    b.id = next_id_++;
    a.box(index) = Interval(a.box(index).lower(), at);
    int d = 0;
    a.key = largest_width(a.box, domain_, &d);
    b.key = largest_width(b.box, domain_, &d);
    push(std::move(a));
    push(std::move(b));
  }

  IntervalVector spare_box() {
    if (spare_.empty()) return IntervalVector(domain_.size());
    IntervalVector box = std::move(spare_.back());
    spare_.pop_back();
    return box;
  }

  /// A final box: its volume to the verdict's fraction, and a leaf if leaves are kept.
  /// n's box goes to the leaf, or back to the spare boxes.
  void finish(Node& n, BoxVerdict v) {
    const double vol = normalized_volume(n.box, domain_);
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
  std::vector<Node> queue_;  // a heap (push, pop)
  long next_id_ = 0;
  std::vector<Node> work_;             // the batch being checked
  std::vector<Outcome> out_;           // its outcomes
  std::vector<IntervalVector> spare_;  // boxes of finished nodes, for new ones
  const std::function<void(std::size_t)> job_ = [this](std::size_t k) {
    evaluate(work_[k], out_[k]);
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
