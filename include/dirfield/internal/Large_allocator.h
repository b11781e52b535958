// Internal: an allocator for dirfield's big per-point and per-edge arrays.
//
// Arrays of 2 MiB or more are aligned to 2 MiB and their whole 2 MiB pages marked for transparent huge pages
// (Linux madvise; the last part stays in 4 KiB pages, so that it is resident only as far as written). On
// a kernel in the common "madvise" THP mode this makes first touching the memory up to 40 times cheaper
// than with 4 KiB pages (64 MiB: 0.2 s against 0.005 s on the 2-core build machine), which was a third of the
// time of building a 1M-point graph. On Linux they are mapped directly (mmap), not taken from malloc's heap:
// a freed array goes back to the system at once and reserved but unwritten capacity is not resident, which
// is what keeps the peak memory of a build that fills one array while freeing others at the sum of what is
// written (malloc serves such sizes from its heap once its mmap threshold has risen, and keeps them).
// Elsewhere, and for small arrays, it is plain operator new.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_LARGE_ALLOCATOR_H
#define DIRFIELD_INTERNAL_LARGE_ALLOCATOR_H

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#ifdef __linux__
#include <sys/mman.h>
#include <unistd.h>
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
    const std::size_t rounded = rounded_size(bytes);
#ifdef __linux__
    // Map one huge page more than needed and unmap the ends, leaving `rounded` bytes aligned to huge_page.
    void* mapped = ::mmap(nullptr, rounded + huge_page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) throw std::bad_alloc();
    char* begin = static_cast<char*>(mapped);
    const std::size_t head = (huge_page - reinterpret_cast<std::uintptr_t>(begin) % huge_page) % huge_page;
    char* aligned = begin + head;
    if (head != 0) ::munmap(begin, head);
    ::munmap(aligned + rounded, huge_page - head);  // the tail: what the head did not take of the extra page
#ifdef MADV_HUGEPAGE
    // Huge pages for the whole ones only: the array's last part stays in small pages, so that it does not
    // make up to 2 MiB resident (about 1 MiB per array on average: 7 bytes per point over the arrays of a
    // pipeline on a million points).
    ::madvise(aligned, bytes / huge_page * huge_page, MADV_HUGEPAGE);  // a hint: failure only means 4 KiB pages
#endif
    return reinterpret_cast<T*>(aligned);
#else
    void* p = std::aligned_alloc(huge_page, rounded_size(bytes, huge_page));
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
#endif
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < huge_page) {
      ::operator delete(p);
    } else {
#ifdef __linux__
      ::munmap(p, rounded_size(bytes));
#else
      std::free(p);
#endif
    }
  }
  /// Whole pages of `unit` bytes (by default the system's page: what mmap maps).
  static std::size_t rounded_size(std::size_t bytes, std::size_t unit = page_size()) { return (bytes + unit - 1) / unit * unit; }
  static std::size_t page_size() {
#ifdef __linux__
    static const std::size_t size = std::size_t(::sysconf(_SC_PAGESIZE));
    return size;
#else
    return huge_page;
#endif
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
