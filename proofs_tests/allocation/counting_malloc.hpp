// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Heap allocations counted by interposing malloc (counting_malloc.cpp, linked into
// test_allocation only): Eigen's dynamic storage and operator new both end in malloc.
// Only the calling thread's allocations between start() and stop() count.
namespace asmc_test {

/// Counts this thread's mallocs while it lives (or until stop()).
class AllocationCount {
 public:
  AllocationCount();
  ~AllocationCount();
  AllocationCount(const AllocationCount&) = delete;
  AllocationCount& operator=(const AllocationCount&) = delete;
  /// Stops counting and returns the allocations made since construction.
  long long stop();

 private:
  long long start_ = 0;
  bool running_ = true;
};

}  // namespace asmc_test
