// Internal: an allocator for dirfield's big per-point and per-edge arrays.
//
// Arrays of 2 MiB or more are aligned to 2 MiB and marked for transparent huge pages (Linux madvise). On
// a kernel in the common "madvise" THP mode this makes first touching the memory up to 40 times cheaper
// than with 4 KiB pages (64 MiB: 0.2 s against 0.005 s on the 2-core build machine), which was a third of the
// time of building a 1M-point graph. Elsewhere, and for small arrays, it is plain operator new.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_LARGE_ALLOCATOR_H
#define DIRFIELD_INTERNAL_LARGE_ALLOCATOR_H

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace dirfield {
namespace internal {

template <class T>
struct Large_allocator {
  using value_type = T;
  static constexpr std::size_t huge_page = std::size_t(2) << 20;

  Large_allocator() = default;
  template <class U>
  Large_allocator(const Large_allocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_alloc();
    if (bytes < huge_page) return static_cast<T*>(::operator new(bytes));
    const std::size_t rounded = (bytes + huge_page - 1) / huge_page * huge_page;
    void* p = std::aligned_alloc(huge_page, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    ::madvise(p, rounded, MADV_HUGEPAGE);  // a hint: failure only means 4 KiB pages
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < huge_page) ::operator delete(p);
    else std::free(p);
  }
  template <class U>
  bool operator==(const Large_allocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const Large_allocator<U>&) const noexcept { return false; }
};

template <class T>
using Large_vector = std::vector<T, Large_allocator<T>>;

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_LARGE_ALLOCATOR_H
