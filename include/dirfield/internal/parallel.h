// Internal: deterministic parallel loops.
//
// Work is split into blocks of a fixed size, independent of the number of threads, and each block writes
// only its own slots; so the result is the same at any thread count. Without TBB (or with a
// `CGAL::Sequential_tag`) the blocks run in order on the calling thread.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_PARALLEL_H
#define DIRFIELD_INTERNAL_PARALLEL_H

#include <CGAL/tags.h>

#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <vector>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#endif

namespace dirfield {
namespace internal {

template <class ConcurrencyTag>
constexpr bool is_parallel() {
#ifdef CGAL_LINKED_WITH_TBB
  return std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value;
#else
  static_assert(!std::is_convertible<ConcurrencyTag, CGAL::Parallel_tag>::value,
                "Parallel_tag is enabled but TBB is unavailable.");
  return false;
#endif
}

/// Calls `body(block_index, begin, end)` for the blocks [b*block_size, min(n, (b+1)*block_size)).
template <class ConcurrencyTag, class Body>
void for_each_block(std::size_t n, std::size_t block_size, const Body& body) {
  const std::size_t blocks = (n + block_size - 1) / block_size;
  auto run = [&](std::size_t b) { body(b, b * block_size, std::min(n, (b + 1) * block_size)); };
#ifdef CGAL_LINKED_WITH_TBB
  if constexpr (is_parallel<ConcurrencyTag>()) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t b = r.begin(); b != r.end(); ++b) run(b);
                      });
    return;
  }
#endif
  for (std::size_t b = 0; b != blocks; ++b) run(b);
}

/// The block size of the solvers' deterministic sums.
constexpr std::size_t solver_block = 4096;

/// Sums `term(v)` over [0, n) per block, blocks added in order.
template <class ConcurrencyTag, class Term>
double block_sum(std::size_t n, const Term& term) {
  std::vector<double> partial((n + solver_block - 1) / solver_block, 0.);
  for_each_block<ConcurrencyTag>(n, solver_block, [&](std::size_t b, std::size_t begin, std::size_t end) {
    double s = 0;
    for (std::size_t v = begin; v != end; ++v) s += term(v);
    partial[b] = s;
  });
  double s = 0;
  for (double p : partial) s += p;
  return s;
}

/// Calls `body(i)` for every i in [0, n); `body` must write only slot i.
template <class ConcurrencyTag, class Body>
void for_each_index(std::size_t n, const Body& body) {
  for_each_block<ConcurrencyTag>(n, 1024, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) body(i);
  });
}

/// Runs `a` and `b`, at the same time with a parallel tag (their results must not depend on it).
template <class ConcurrencyTag, class A, class B>
void run_beside(const A& a, const B& b) {
#ifdef CGAL_LINKED_WITH_TBB
  if constexpr (is_parallel<ConcurrencyTag>()) {
    tbb::parallel_invoke(a, b);
    return;
  }
#endif
  a();
  b();
}

/// Builds a CGAL kd-tree now (a lazy build on the first query is not thread-safe),
/// its subtrees in parallel with a parallel tag: the same tree either way.
template <class ConcurrencyTag, class Tree>
void build_kd_tree(Tree& tree) {
#ifdef CGAL_LINKED_WITH_TBB
  if constexpr (is_parallel<ConcurrencyTag>()) {
    tree.template build<CGAL::Parallel_tag>();
    return;
  }
#endif
  tree.build();
}

/// One T per thread that runs a loop's blocks (one in all without TBB or with `CGAL::Sequential_tag`),
/// made by `make()`: scratch space that outlives blocks, or per-thread sums. What a T holds must not
/// change a block's result.
template <class ConcurrencyTag, class T>
class Per_thread {
 public:
  template <class Make>
  explicit Per_thread(Make make) : local_(make) {}
  T& local() { return local_.local(); }
  /// Calls f on each thread's T (in an unspecified order: f must commute, as sums do).
  template <class F>
  void each(F f) {
    for (T& t : local_) f(t);
  }

 private:
  struct Single {  // sequential: one T, made at once
    template <class Make>
    explicit Single(Make make) : value(make()) {}
    T& local() { return value; }
    T* begin() { return &value; }
    T* end() { return &value + 1; }
    T value;
  };
#ifdef CGAL_LINKED_WITH_TBB
  std::conditional_t<is_parallel<ConcurrencyTag>(), tbb::enumerable_thread_specific<T>, Single> local_;
#else
  Single local_;
#endif
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_PARALLEL_H
