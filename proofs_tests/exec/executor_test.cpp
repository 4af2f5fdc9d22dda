// SPDX-License-Identifier: GPL-3.0-or-later
// The executor of the long workloads (exec/include/asmc/exec/executor.hpp, docs/check.md "Threads,
// MPI, interruption"): run_parallel and run_distributed put every result at its index
// whatever the thread count, call `done` with 1..n, skip the indices already done (resume),
// stop at an interrupt with the unstarted entries null, rethrow a worker's error; RankShares
// splits a batch over the ranks and gathers every packet, in order, on every rank.
// The [.mpi2] cases run on two ranks (ctest entry executor_2_ranks, mpiexec -n 2).
#include <atomic>
#include <catch2/catch.hpp>
#include <csignal>
#include <mutex>
#include <numeric>
#include <stdexcept>

#include "asmc/exec/executor.hpp"

using nlohmann::json;
namespace app = asmc::exec;

namespace {

json unit(std::size_t i) {
  return json{{"i", i}, {"square", static_cast<double>(i) * static_cast<double>(i)}};
}

std::vector<json> expected(std::size_t n) {
  std::vector<json> r;
  for (std::size_t i = 0; i < n; ++i) r.push_back(unit(i));
  return r;
}

/// work(i) = unit(i), counting the calls.
struct CountingWork {
  std::atomic<std::size_t> calls{0};
  std::function<json(std::size_t)> fn() {
    return [this](std::size_t i) {
      ++calls;
      return unit(i);
    };
  }
};

void restore_default_signals() {
  for (int sig : {SIGINT, SIGTERM, SIGUSR1}) std::signal(sig, SIG_DFL);
}

}  // namespace

TEST_CASE("executor: run_parallel puts every result at its index for 1, 2 and 5 threads",
          "[exec]") {
  const std::size_t n = 37;
  for (int threads : {1, 2, 5}) {
    INFO("threads " << threads);
    CountingWork w;
    std::vector<json> results;
    std::vector<std::size_t> counts;
    std::mutex m;
    REQUIRE(app::run_parallel(n, w.fn(), threads, results, [&](std::size_t k) {
      std::lock_guard<std::mutex> lock(m);  // serialized by the pool; the lock checks nothing
      counts.push_back(k);
    }));
    CHECK(results == expected(n));
    CHECK(w.calls == n);
    std::vector<std::size_t> one_to_n(n);
    std::iota(one_to_n.begin(), one_to_n.end(), std::size_t{1});
    CHECK(counts == one_to_n);
  }
}

TEST_CASE("executor: run_parallel resumes, computing only the null entries", "[exec]") {
  const std::size_t n = 20;
  std::vector<json> results(n);
  for (std::size_t i : {0u, 3u, 4u, 19u}) results[i] = unit(i);
  CountingWork w;
  std::size_t last = 0;
  REQUIRE(app::run_parallel(n, w.fn(), 2, results, [&](std::size_t k) { last = k; }));
  CHECK(results == expected(n));
  CHECK(w.calls == n - 4);
  CHECK(last == n);  // the count includes what was done before
}

TEST_CASE("executor: an interrupt stops run_parallel, unstarted entries stay null; resume ends it",
          "[exec][resume]") {
  const std::size_t n = 40;
  app::install_interrupt_handlers();
  std::vector<json> results;
  const auto interrupting = [](std::size_t i) {
    if (i == 5) std::raise(SIGINT);  // the handler only sets the flag
    return unit(i);
  };
  const bool complete = app::run_parallel(n, interrupting, 1, results);
  CHECK_FALSE(complete);
  CHECK(app::interrupt_requested());
  std::size_t done = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!results[i].is_null()) {
      ++done;
      CHECK(results[i] == unit(i));
    }
  CHECK(done == 6);                   // one thread: indices 0..5, then no new one starts
  app::install_interrupt_handlers();  // clears the flag
  CountingWork w;
  CHECK(app::run_parallel(n, w.fn(), 2, results));
  CHECK(results == expected(n));
  CHECK(w.calls == n - 6);
  restore_default_signals();
}

TEST_CASE("executor: a worker's exception is rethrown by run_parallel", "[exec]") {
  std::vector<json> results;
  const auto failing = [](std::size_t i) -> json {
    if (i == 7) throw std::runtime_error("unit 7 failed");
    return unit(i);
  };
  CHECK_THROWS_WITH(app::run_parallel(30, failing, 3, results), "unit 7 failed");
}

TEST_CASE("executor: one rank: run_distributed is run_parallel, RankShares keeps everything",
          "[exec]") {
  REQUIRE(app::mpi_ranks().size == 1);
  CountingWork w;
  std::vector<json> results(12);
  results[2] = unit(2);
  REQUIRE(app::run_distributed(12, w.fn(), 2, results));
  CHECK(results == expected(12));
  CHECK(w.calls == 11);
  app::RankShares shares;
  const auto mine = shares.share(5);
  CHECK(mine == std::vector<std::size_t>{0, 1, 2, 3, 4});
  std::vector<std::vector<double>> packets{{0.1}, {}, {2, 3}, {-0.0}, {1e300, 5}};
  CHECK(shares.all_gather(5, packets) == packets);
  CHECK(app::all_gather("x") == std::vector<std::string>{"x"});
}

TEST_CASE("executor on 2 ranks: every index computed once, results in order on rank 0", "[.mpi2]") {
  const app::Ranks ranks = app::mpi_ranks();
  REQUIRE(ranks.size == 2);
  const std::size_t n = 61;
  std::vector<json> results(n);
  for (std::size_t i : {1u, 30u}) results[i] = unit(i);  // resumed: only rank 0's state counts
  CountingWork w;
  std::size_t last = 0;
  REQUIRE(app::run_distributed(n, w.fn(), 2, results, [&](std::size_t k) { last = k; }));
  // each rank's number of calls, gathered: together every unfinished index exactly once
  std::size_t total = 0;
  for (const auto& c : app::all_gather(std::to_string(w.calls.load()))) total += std::stoul(c);
  CHECK(total == n - 2);
  if (ranks.root()) {
    CHECK(results == expected(n));
    CHECK(last == n);
  }
}

TEST_CASE("executor on 2 ranks: RankShares interleaves equal speeds, gathers every packet",
          "[.mpi2]") {
  const app::Ranks ranks = app::mpi_ranks();
  REQUIRE(ranks.size == 2);
  app::RankShares shares;
  for (std::size_t batch : {9u, 4u, 1u}) {
    const auto mine = shares.share(batch);
    std::vector<std::vector<double>> packets, all;
    for (std::size_t k : mine) packets.push_back({static_cast<double>(k), 1.0 / (k + 3)});
    for (std::size_t k = 0; k < batch; ++k) all.push_back({static_cast<double>(k), 1.0 / (k + 3)});
    if (batch == 9) {  // the first batch: no speeds measured, k % 2 == rank
      std::vector<std::size_t> interleaved;
      for (std::size_t k = static_cast<std::size_t>(ranks.rank); k < batch; k += 2)
        interleaved.push_back(k);
      CHECK(mine == interleaved);
    }
    CHECK(shares.all_gather(batch, packets) == all);  // bit for bit, on every rank
  }
}
