// Buffers of a volume's size: left uninitialised (they are written in full right after) and, where
// the kernel gives them on request, backed by large pages (a 512^3 volume of 16-bit greys takes
// 65 000 fewer page faults).
#pragma once

#include <sys/mman.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace pavetwin::imaging {

template <class T>
struct BigBufferAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = BigBufferAllocator<U>;
  };
  BigBufferAllocator() = default;
  template <class U>
  BigBufferAllocator(const BigBufferAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    T* p = std::allocator<T>::allocate(n);
    const std::size_t bytes = n * sizeof(T);
    if (bytes > (std::size_t{4} << 20)) {
      const auto start = (reinterpret_cast<std::uintptr_t>(p) + 4095) & ~std::uintptr_t{4095};
      const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~std::uintptr_t{4095};
      if (end > start) ::madvise(reinterpret_cast<void*>(start), end - start, MADV_HUGEPAGE);
    }
    return p;
  }
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T>
using BigVector = std::vector<T, BigBufferAllocator<T>>;

}  // namespace pavetwin::imaging
