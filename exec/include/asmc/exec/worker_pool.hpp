// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// A persistent pool of worker threads for repeated parallel loops (the branch and bound's
/// batches, the rows of a singularity map): the threads start once, each run() hands out the
/// indices of one loop from an atomic counter (load balancing), and each job writes only its
/// own slot, so results do not depend on which thread ran what.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace asmc::exec {

/// A worker thread that could not start (the pool stopped the ones already started).
class ThreadStartFailure : public std::runtime_error {
 public:
  ThreadStartFailure(int started, const std::string& what)
      : std::runtime_error(what), started_(started) {}
  /// Threads running when it failed, the caller's included.
  int started() const { return started_; }

 private:
  int started_;
};

class WorkerPool {
 public:
  /// `workers` threads besides the caller (none: run() is a plain loop). Throws
  /// ThreadStartFailure, never hangs.
  explicit WorkerPool(int workers);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int workers() const { return static_cast<int>(workers_.size()); }

  /// job(k) for every k in [0, count); the caller works too. Returns when all are done and
  /// rethrows the first error.
  void run(std::size_t count, const std::function<void(std::size_t)>& job);
  /// The same, but the caller only reports: report(finished) about every `period` until all
  /// are done (then once more with count).
  void run(std::size_t count, const std::function<void(std::size_t)>& job,
           const std::function<void(std::size_t)>& report, std::chrono::milliseconds period);

  /// job(k) for every k in [0, count) on the workers alone, returning at once (the caller
  /// is free, e.g. to talk MPI); `job` must live until wait(). Needs workers() >= 1.
  void launch(std::size_t count, const std::function<void(std::size_t)>& job);
  /// Waits for the launched loop and rethrows its first error.
  void wait();

 private:
  void drain();
  void loop();
  void stop_all();

  std::vector<std::thread> workers_;
  std::mutex m_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t count_ = 0;
  std::atomic<std::size_t> next_{0}, finished_{0};
  std::size_t active_ = 0;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace asmc::exec
