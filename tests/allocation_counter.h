// Counts every allocation of a test binary by replacing the global operator new and delete
// (replaceable functions, [new.delete]; they may not be inline, so this header defines them).
// Include it in exactly one translation unit of a binary: tests/test_dem_threads.cpp (the one-process
// step loop) and tests/test_domain_allocations.cpp (the decomposed one).
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace pavetwin::test {
// Allocations so far by this binary's C++ code (a C library's malloc, Open MPI's, is not counted).
inline std::atomic<long long> allocations{0};
}  // namespace pavetwin::test

void* operator new(std::size_t n) {
  pavetwin::test::allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n > 0 ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
