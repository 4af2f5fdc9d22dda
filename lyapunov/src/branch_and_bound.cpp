// SPDX-License-Identifier: GPL-3.0-or-later
#include "asmc/lyapunov/branch_and_bound.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <queue>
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
  p.insert(p.end(), o.point.data(), o.point.data() + o.point.size());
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

}  // namespace

BnbResult verify(const Property& property, const BnbSettings& s) {
  return verify(property, s, {}, nullptr).result;
}

BnbRun verify(const Property& property, const BnbSettings& s, const BnbDistribution& dist,
              const BnbState* from) {
  check_interval_rounding();
  const auto start = std::chrono::steady_clock::now();
  const IntervalVector domain = property.domain();
  BnbRun run;
  BnbResult& r = run.result;
  std::priority_queue<Node, std::vector<Node>, NodeOrder> queue;
  long next_id = 0;
  if (from != nullptr) {
    r = from->result;
    next_id = from->next_id;
    for (const Node& n : from->queue) queue.push(n);  // (key, id) orders them totally
  } else {
    int dummy = 0;
    queue.push({domain, 0, next_id++, largest_width(domain, domain, &dummy)});
  }
  const double earlier_seconds = r.seconds;
  const int threads = std::max(1, s.threads);
  const int batch = std::max(1, s.batch);
  const auto size = static_cast<std::size_t>(std::max(1, dist.size));
  const auto rank = static_cast<std::size_t>(std::max(0, dist.rank));
  exec::WorkerPool pool = batch_pool(threads);

  auto finish = [&](const Node& n, BoxVerdict v) {
    const double vol = normalized_volume(n.box, domain);
    if (v == BoxVerdict::Certified) r.certified_fraction += vol;
    if (v == BoxVerdict::Refuted) r.refuted_fraction += vol;
    if (v == BoxVerdict::Undecided) r.undecided_fraction += vol;
    if (s.keep_leaves) r.leaves.push_back({n.box, v, n.depth});
  };
  auto evaluate = [&](const Node& n) {
    Outcome o;
    o.check = property.check(n.box, s.form);
    if (o.check.verdict == BoxVerdict::Undecided) {
      o.tried_point = true;
      o.point = midpoint(n.box);
      o.point_violated = property.violated_at(o.point);
      if (o.point_violated) o.point_margin = property.margin_at(o.point);
    }
    return o;
  };

  while (!queue.empty()) {
    if (r.boxes >= s.max_boxes || (s.stop_at_counterexample && r.counterexample)) {
      r.budget_exhausted = r.boxes >= s.max_boxes;
      while (!queue.empty()) {
        finish(queue.top(), BoxVerdict::Undecided);
        queue.pop();
      }
      break;
    }
    if (dist.progress) dist.progress(r.boxes, s.max_boxes);
    if (dist.stop && dist.stop()) {
      run.interrupted = true;
      break;
    }
    std::vector<Node> work;
    while (!queue.empty() && static_cast<int>(work.size()) < batch) {
      work.push_back(queue.top());
      queue.pop();
    }
    std::vector<Outcome> out(work.size());
    if (size == 1) {
      pool.run(work.size(), [&](std::size_t k) { out[k] = evaluate(work[k]); });
    } else {  // this process's share, then every process gets every outcome
      std::vector<std::size_t> mine;
      if (dist.share)
        mine = dist.share(work.size());
      else
        for (std::size_t k = rank; k < work.size(); k += size) mine.push_back(k);
      std::vector<std::vector<double>> packets(mine.size());
      pool.run(mine.size(), [&](std::size_t m) { packets[m] = pack(evaluate(work[mine[m]])); });
      const auto all = dist.all_gather(work.size(), packets);
      for (std::size_t k = 0; k < work.size(); ++k) out[k] = unpack(all.at(k));
    }
    for (std::size_t k = 0; k < work.size(); ++k) {
      const Node& n = work[k];
      const Outcome& o = out[k];
      ++r.boxes;
      r.max_depth = std::max(r.max_depth, n.depth);
      if (o.check.mean_value_helped) ++r.mean_value_helped;
      if (o.point_violated && !r.counterexample) {
        const bool agrees = property.strict() ? o.point_margin >= 0.0 : o.point_margin > 0.0;
        r.counterexample = Counterexample{o.point, o.point_margin, agrees};
      }
      if (o.check.verdict != BoxVerdict::Undecided) {
        if (o.check.verdict == BoxVerdict::Refuted && !r.counterexample) {
          const Eigen::VectorXd c = midpoint(n.box);
          const double m = property.margin_at(c);
          const bool agrees = property.strict() ? m >= 0.0 : m > 0.0;
          r.counterexample = Counterexample{c, m, agrees};
        }
        finish(n, o.check.verdict);
        continue;
      }
      // choose the split
      int index = -1;
      double at = 0;
      const double widest = largest_width(n.box, domain, &index);
      if (widest < s.min_width || index < 0) {
        finish(n, BoxVerdict::Undecided);
        continue;
      }
      bool have = false;
      if (s.use_hints && o.check.hint.index >= 0) {
        const Interval& xi = n.box(o.check.hint.index);
        const double W = boost::numeric::width(domain(o.check.hint.index));
        const double lo = xi.lower(), hi = xi.upper(), v = o.check.hint.value;
        if (W > 0 && (hi - lo) / W >= s.min_width && v > lo + 0.1 * (hi - lo) &&
            v < hi - 0.1 * (hi - lo)) {
          index = o.check.hint.index, at = v, have = true;
        }
      }
      if (!have && s.split == SplitRule::Smear && !o.check.smear.empty()) {
        double best = 0;
        int bi = -1;
        for (Eigen::Index i = 0; i < n.box.size(); ++i) {
          const double W = boost::numeric::width(domain(i));
          if (W <= 0 || boost::numeric::width(n.box(i)) / W < s.min_width) continue;
          if (o.check.smear[i] > best) best = o.check.smear[i], bi = static_cast<int>(i);
        }
        if (bi >= 0) index = bi;
      }
      if (!have) at = value_of(n.box(index));
      Node a{n.box, n.depth + 1, next_id++, 0}, b{n.box, n.depth + 1, next_id++, 0};
      a.box(index) = Interval(n.box(index).lower(), at);
      b.box(index) = Interval(at, n.box(index).upper());
      int d = 0;
      a.key = largest_width(a.box, domain, &d);
      b.key = largest_width(b.box, domain, &d);
      queue.push(std::move(a));
      queue.push(std::move(b));
    }
  }
  r.seconds = earlier_seconds +
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (run.interrupted) {
    run.state.next_id = next_id;
    run.state.result = r;
    for (; !queue.empty(); queue.pop()) run.state.queue.push_back(queue.top());
    return run;
  }
  // each fraction is a sum of volumes rounded one by one: over thousands of boxes it can end
  // a few ulps above 1, which no share of the domain can be
  for (double* f : {&r.certified_fraction, &r.refuted_fraction, &r.undecided_fraction})
    *f = std::min(*f, 1.0);
  if (r.counterexample)
    r.verdict = Verdict::Refuted;
  else if (r.undecided_fraction == 0.0 && r.refuted_fraction == 0.0)
    r.verdict = Verdict::Certified;
  else
    r.verdict = Verdict::Undecided;
  return run;
}

}  // namespace asmc::lyapunov
