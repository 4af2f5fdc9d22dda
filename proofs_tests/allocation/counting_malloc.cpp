// SPDX-License-Identifier: GPL-3.0-or-later
#include "counting_malloc.hpp"

#include <cstdlib>

extern "C" void* __libc_malloc(std::size_t);  // glibc's own allocator

namespace {
thread_local bool counting = false;
thread_local long long allocations = 0;
}  // namespace

extern "C" void* malloc(std::size_t n) {
  if (counting) ++allocations;
  return __libc_malloc(n);
}

namespace asmc_test {

AllocationCount::AllocationCount() : start_(allocations) {
  counting = true;
}
AllocationCount::~AllocationCount() {
  if (running_) stop();
}
long long AllocationCount::stop() {
  counting = false;
  running_ = false;
  return allocations - start_;
}

}  // namespace asmc_test
