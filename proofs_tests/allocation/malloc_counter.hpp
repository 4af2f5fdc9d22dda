// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Counts heap allocations by interposing malloc: include it in exactly one file of a test
/// executable of its own (so no other test pays for it; not under the sanitizers, they own
/// malloc). Counts only while `counting` is set; Eigen's dynamic storage and operator new
/// both end in malloc.
#include <cstdlib>

extern "C" void* __libc_malloc(std::size_t);  // glibc's own allocator

namespace malloc_counter {
inline thread_local bool counting = false;
inline long long allocations = 0;
}  // namespace malloc_counter

extern "C" void* malloc(std::size_t n) {
  if (malloc_counter::counting) ++malloc_counter::allocations;
  return __libc_malloc(n);
}
