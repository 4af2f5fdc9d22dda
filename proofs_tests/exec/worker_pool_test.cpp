// SPDX-License-Identifier: GPL-3.0-or-later
// The persistent worker pool (exec/include/asmc/exec/worker_pool.hpp) the branch and bound's
// batches and the singularity map's rows run on: every index of a loop once, in its own slot,
// whatever the number of workers; the pool is reused across loops; a job's error is rethrown;
// the reporting caller sees the final count.
#include <atomic>
#include <catch2/catch.hpp>
#include <stdexcept>
#include <vector>

#include "asmc/exec/worker_pool.hpp"
#include "asmc_test/rc.hpp"

using asmc::exec::WorkerPool;

TEST_CASE("worker pool: every index of every loop runs once, in its own slot", "[exec]") {
  rc::prop("0 to 4 workers, loops of 0 to 300 indices, three loops per pool", [] {
    const int workers = *rc::gen::inRange(0, 5);
    WorkerPool pool(workers);
    RC_ASSERT(pool.workers() == workers);
    for (int loop = 0; loop < 3; ++loop) {
      const auto count = static_cast<std::size_t>(*rc::gen::inRange(0, 301));
      std::vector<long> slot(count, -1);
      std::atomic<std::size_t> calls{0};
      pool.run(count, [&](std::size_t k) {
        ++calls;
        slot[k] = static_cast<long>(k * k) + loop;
      });
      RC_ASSERT(calls.load() == count);
      for (std::size_t k = 0; k < count; ++k) RC_ASSERT(slot[k] == static_cast<long>(k * k) + loop);
    }
  });
}

TEST_CASE("worker pool: a job's exception is rethrown by run, and the pool runs on", "[exec]") {
  WorkerPool pool(3);
  CHECK_THROWS_WITH(pool.run(50,
                             [](std::size_t k) {
                               if (k == 17) throw std::runtime_error("job 17 failed");
                             }),
                    "job 17 failed");
  std::atomic<int> calls{0};
  pool.run(10, [&](std::size_t) { ++calls; });
  CHECK(calls.load() == 10);
}

TEST_CASE("worker pool: a reporting caller does no job and sees the final count", "[exec]") {
  WorkerPool pool(2);
  std::vector<std::size_t> reports;
  std::vector<int> slot(40, 0);
  pool.run(
      slot.size(), [&](std::size_t k) { slot[k] = 1; },
      [&](std::size_t done) { reports.push_back(done); }, std::chrono::milliseconds(1));
  REQUIRE(!reports.empty());
  CHECK(reports.back() == slot.size());
  for (std::size_t i = 1; i < reports.size(); ++i) CHECK(reports[i - 1] <= reports[i]);
  for (int v : slot) CHECK(v == 1);
}
