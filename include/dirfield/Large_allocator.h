/// \file Large_allocator.h
/// The allocator of dirfield's per-point and per-edge arrays, and `Large_vector`, the array type that uses it.
///
/// Arrays of 2 MiB or more are aligned to 2 MiB, mapped directly from the system (mmap on Linux) and their
/// whole 2 MiB pages marked for transparent huge pages: first touching such memory is much cheaper than in
/// 4 KiB pages, a freed array returns to the system at once, and reserved but unwritten capacity is not
/// resident, so a pipeline's peak memory is the sum of what it writes. Small arrays, and all arrays off
/// Linux, use plain operator new (aligned allocation for large ones).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_LARGE_ALLOCATOR_H
#define DIRFIELD_LARGE_ALLOCATOR_H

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

/// A standard allocator (same interface as `std::allocator`) for large arrays; all instances are equal.
/// \tparam T the element type
template <class T>
struct Large_allocator {
  using value_type = T;  ///< the element type
  static constexpr std::size_t huge_page = std::size_t(2) << 20;  ///< the size from which arrays are page-mapped

  Large_allocator() = default;  ///< a stateless allocator
  /// Rebinding copy (stateless). \tparam U the other allocator's element type
  template <class U>
  Large_allocator(const Large_allocator<U>&) noexcept {}

  /// Storage for `n` elements. \throws std::bad_alloc when the system has none
  /// \param n the number of elements
  /// \returns uninitialized storage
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
    // make up to 2 MiB resident.
    ::madvise(aligned, bytes / huge_page * huge_page, MADV_HUGEPAGE);  // a hint: failure only means 4 KiB pages
#endif
    return reinterpret_cast<T*>(aligned);
#else
    void* p = std::aligned_alloc(huge_page, rounded_size(bytes, huge_page));
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
#endif
  }
  /// Returns storage obtained from `allocate(n)`.
  /// \param p the storage \param n the number of elements it was allocated for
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
  /// \param bytes a size \param unit the page size \returns `bytes` rounded up to a multiple of `unit`
  static std::size_t rounded_size(std::size_t bytes, std::size_t unit = page_size()) { return (bytes + unit - 1) / unit * unit; }
  /// \returns the system's page size (the huge page off Linux)
  static std::size_t page_size() {
#ifdef __linux__
    static const std::size_t size = std::size_t(::sysconf(_SC_PAGESIZE));
    return size;
#else
    return huge_page;
#endif
  }

  /// \tparam U the other allocator's element type \returns true: all instances are equal
  template <class U>
  bool operator==(const Large_allocator<U>&) const noexcept { return true; }
  /// \tparam U the other allocator's element type \returns false: all instances are equal
  template <class U>
  bool operator!=(const Large_allocator<U>&) const noexcept { return false; }
};

/// The array type of dirfield's per-point results: a `std::vector` with `Large_allocator`.
/// \tparam T the element type
template <class T>
using Large_vector = std::vector<T, Large_allocator<T>>;

}  // namespace dirfield

#endif  // DIRFIELD_LARGE_ALLOCATOR_H
