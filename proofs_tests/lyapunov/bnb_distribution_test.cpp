// SPDX-License-Identifier: GPL-3.0-or-later
// The resumable, distributable branch and bound (lyapunov/branch_and_bound.hpp, used by
// `asmc verify` on MPI ranks and with --resume): a search stopped after any batch and resumed
// from its state, and a search whose batches are split over several replicas that exchange
// their packets, give exactly the one-process result.
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include <catch2/catch.hpp>
#include "asmc/lyapunov/branch_and_bound.hpp"

using namespace asmc;
using namespace asmc::lyapunov;

namespace {

// V = (x^2 + y^2)/2 for x' = -x + x^3, y' = -y: V' = x^2 (x^2 - 1) - y^2 changes sign on
// |x| = 1 (some boxes certified, some refuted, some undecided at the boundary).
struct CubicMargins {
  template <class S>
  void operator()(const Eigen::Matrix<S, Eigen::Dynamic, 1>& v, MarginSet<S>& out) const {
    const S x = v(0), y = v(1);
    out.add(x * (-x + x * x * x) - y * y, Tri::True, Role::Both);
  }
};

MarginProperty<CubicMargins> cubic() {
  IntervalVector d(2);
  d << Interval(-2.0, 1.5), Interval(0.25, 1.0);
  return MarginProperty<CubicMargins>(CubicMargins{}, "cubic", {"x", "y"}, d, true);
}

BnbSettings settings(int threads) {
  BnbSettings s;
  s.max_boxes = 3000;
  s.min_width = 1e-3;
  s.batch = 16;
  s.threads = threads;
  return s;
}

void same_result(const BnbResult& a, const BnbResult& b) {
  CHECK(a.verdict == b.verdict);
  CHECK(a.boxes == b.boxes);
  CHECK(a.max_depth == b.max_depth);
  CHECK(a.certified_fraction == b.certified_fraction);
  CHECK(a.refuted_fraction == b.refuted_fraction);
  CHECK(a.undecided_fraction == b.undecided_fraction);
  CHECK(a.budget_exhausted == b.budget_exhausted);
  REQUIRE(a.counterexample.has_value() == b.counterexample.has_value());
  if (a.counterexample) CHECK(a.counterexample->point == b.counterexample->point);
  REQUIRE(a.leaves.size() == b.leaves.size());
  for (std::size_t i = 0; i < a.leaves.size(); ++i) {
    CHECK(a.leaves[i].verdict == b.leaves[i].verdict);
    for (Eigen::Index k = 0; k < 2; ++k) {
      CHECK(a.leaves[i].box(k).lower() == b.leaves[i].box(k).lower());
      CHECK(a.leaves[i].box(k).upper() == b.leaves[i].box(k).upper());
    }
  }
}

/// `size` replicas in threads; all_gather is a barrier at which they swap packets. Box k of
/// a batch belongs to replica owner(k) (k % size by default).
class Exchange {
 public:
  explicit Exchange(int size, std::function<std::size_t(std::size_t)> owner = {})
      : size_(static_cast<std::size_t>(size)), mine_(size_), owner_(std::move(owner)) {
    if (!owner_) owner_ = [this](std::size_t k) { return k % size_; };
  }
  /// Replica `rank`'s boxes of a batch of `count` (the BnbDistribution::share of the owners).
  std::vector<std::size_t> share(int rank, std::size_t count) const {
    std::vector<std::size_t> mine;
    for (std::size_t k = 0; k < count; ++k)
      if (owner_(k) == static_cast<std::size_t>(rank)) mine.push_back(k);
    return mine;
  }
  std::vector<std::vector<double>> all_gather(int rank, std::size_t count,
                                              const std::vector<std::vector<double>>& mine) {
    std::unique_lock<std::mutex> lk(m_);
    const std::uint64_t round = round_;
    mine_[static_cast<std::size_t>(rank)] = mine;
    if (++arrived_ == size_) {
      all_.assign(count, {});
      std::vector<std::size_t> next(size_, 0);
      for (std::size_t k = 0; k < count; ++k) {
        const std::size_t r = owner_(k);
        all_[k] = mine_[r].at(next[r]++);
      }
      arrived_ = 0;
      ++round_;
      cv_.notify_all();
    } else {
      cv_.wait(lk, [&] { return round_ != round; });
    }
    return all_;
  }

 private:
  std::size_t size_, arrived_ = 0;
  std::uint64_t round_ = 0;
  std::vector<std::vector<std::vector<double>>> mine_;
  std::vector<std::vector<double>> all_;
  std::function<std::size_t(std::size_t)> owner_;
  std::mutex m_;
  std::condition_variable cv_;
};

}  // namespace

TEST_CASE("branch and bound: stopped after any batch and resumed, the result is unchanged",
          "[lyapunov][bnb][resume]") {
  const auto p = cubic();
  const BnbResult straight = verify(p, settings(2));
  REQUIRE(straight.boxes > 200);
  REQUIRE(straight.refuted_fraction > 0);
  REQUIRE(straight.certified_fraction > 0);
  const int batches_in_all = static_cast<int>((straight.boxes + 15) / 16);
  // every 7th batch boundary, the first and the last: resumed on another thread count
  for (int stop_after = 0; stop_after <= batches_in_all; stop_after += 7) {
    INFO("stopped before batch " << stop_after);
    int batches = 0;
    BnbDistribution d;
    d.stop = [&] { return batches++ == stop_after; };
    const BnbRun first = verify(p, settings(2), d, nullptr);
    if (!first.interrupted) {  // asked after the last batch: it finished first
      same_result(first.result, straight);
      continue;
    }
    CHECK(first.result.boxes <= 16L * stop_after);  // the first batches are not full
    CHECK(first.result.boxes < straight.boxes);
    CHECK(first.state.queue.size() > 0);
    const BnbRun rest = verify(p, settings(1), {}, &first.state);
    CHECK_FALSE(rest.interrupted);
    same_result(rest.result, straight);
  }
}

TEST_CASE("branch and bound: batches split over 2 or 3 replicas give the one-process result",
          "[lyapunov][bnb][mpi]") {
  const auto p = cubic();
  const BnbResult one = verify(p, settings(1));
  // round robin over 2 and 3 replicas, and an uneven split given by `share` (replica 1
  // checks every third box, as a slower rank of asmc verify would)
  const std::function<std::size_t(std::size_t)> third = [](std::size_t k) {
    return k % 3 == 2 ? std::size_t{1} : std::size_t{0};
  };
  for (const auto& [size, owner] : {std::pair{2, std::function<std::size_t(std::size_t)>{}},
                                    std::pair{3, decltype(third){}}, std::pair{2, third}}) {
    Exchange ex(size, owner);
    std::vector<BnbRun> runs(static_cast<std::size_t>(size));
    std::vector<std::thread> replicas;
    for (int r = 0; r < size; ++r)
      replicas.emplace_back([&, r, uneven = static_cast<bool>(owner)] {
        BnbDistribution d;
        d.rank = r;
        d.size = size;
        if (uneven) d.share = [&, r](std::size_t count) { return ex.share(r, count); };
        d.all_gather = [&, r](std::size_t count, const std::vector<std::vector<double>>& mine) {
          return ex.all_gather(r, count, mine);
        };
        runs[static_cast<std::size_t>(r)] = verify(p, settings(1), d, nullptr);
      });
    for (auto& t : replicas) t.join();
    INFO(size << " replicas" << (owner ? ", uneven split" : ""));
    for (const auto& run : runs) same_result(run.result, one);
  }
}
