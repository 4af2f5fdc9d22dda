// SPDX-License-Identifier: GPL-3.0-or-later
// The persistent worker pool (asmc/exec/worker_pool.hpp).
#include "asmc/exec/worker_pool.hpp"

#include <string>
#include <system_error>

namespace asmc::exec {

WorkerPool::WorkerPool(int workers) {
  try {
    for (int t = 0; t < workers; ++t) workers_.emplace_back([this] { loop(); });
  } catch (const std::system_error& e) {
    const int started = static_cast<int>(workers_.size()) + 1;
    stop_all();
    throw ThreadStartFailure(started, e.what());
  }
}

WorkerPool::~WorkerPool() {
  stop_all();
}

void WorkerPool::stop_all() {
  {
    std::lock_guard<std::mutex> lk(m_);
    stop_ = true;
    ++generation_;
  }
  wake_.notify_all();
  for (auto& w : workers_)
    if (w.joinable()) w.join();
  workers_.clear();
}

void WorkerPool::run(std::size_t count, const std::function<void(std::size_t)>& job) {
  if (workers_.empty() || count <= 1) {
    for (std::size_t k = 0; k < count; ++k) job(k);
    return;
  }
  launch(count, job);
  drain();
  wait();
}

void WorkerPool::run(std::size_t count, const std::function<void(std::size_t)>& job,
                     const std::function<void(std::size_t)>& report,
                     std::chrono::milliseconds period) {
  if (workers_.empty()) {
    run(count, job);
    report(count);
    return;
  }
  launch(count, job);
  {
    std::unique_lock<std::mutex> lk(m_);
    while (!done_.wait_for(lk, period, [this] { return active_ == 0; })) {
      lk.unlock();
      report(finished_.load());
      lk.lock();
    }
  }
  wait();
  report(count);
}

void WorkerPool::launch(std::size_t count, const std::function<void(std::size_t)>& job) {
  if (workers_.empty() && count > 0) throw std::logic_error("WorkerPool::launch: no workers");

  {
    std::lock_guard<std::mutex> lk(m_);
    job_ = &job;
    count_ = count;
    next_.store(0);
    finished_.store(0);
    active_ = workers_.size();
    error_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
}

void WorkerPool::wait() {
  std::unique_lock<std::mutex> lk(m_);
  done_.wait(lk, [this] { return active_ == 0; });
  job_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

void WorkerPool::drain() {
  for (;;) {
    const std::size_t k = next_.fetch_add(1);
    if (k >= count_) return;
    try {
      (*job_)(k);
    } catch (...) {
      std::lock_guard<std::mutex> lk(m_);
      if (!error_) error_ = std::current_exception();
    }
    finished_.fetch_add(1);
  }
}

void WorkerPool::loop() {
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lk(m_);
      wake_.wait(lk, [&] { return generation_ != seen; });
      seen = generation_;
      if (stop_) return;
    }
    drain();
    std::lock_guard<std::mutex> lk(m_);
    if (--active_ == 0) done_.notify_all();
  }
}

}  // namespace asmc::exec
