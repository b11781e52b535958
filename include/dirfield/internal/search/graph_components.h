// Internal: connected components of a symmetric graph over the edges a predicate accepts: the graph's own
// (`Neighborhood_graph::connected_components`), those over neighbors whose normals agree, the parts the
// wavefront can reach from one seed (`initialize_directions` seeds every part without a direction), and the
// pieces of the umbrella Laplacian (`positive_components`).
//
// A union-find in parallel: each block of vertices unites its edges (u, w), w > u (the graph is symmetric),
// by compare-and-swap, always hanging the larger root under the smaller one. So every root is its
// component's smallest vertex, whatever order the unions came in, and numbering the components in the order
// of their roots gives the same result at any thread count.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_SEARCH_GRAPH_COMPONENTS_H
#define DIRFIELD_INTERNAL_SEARCH_GRAPH_COMPONENTS_H

#include <dirfield/internal/parallel.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace dirfield {
namespace internal {

/// A union-find forest whose roots are the smallest vertices of their sets; `unite` may run concurrently.
class Min_root_forest {
 public:
  explicit Min_root_forest(std::size_t n) : parent_(new std::atomic<std::uint32_t>[n]) {
    for (std::size_t v = 0; v != n; ++v) parent_[v].store(std::uint32_t(v), std::memory_order_relaxed);
  }

  /// The root of v's set, halving the path on the way (a parent only ever moves to a smaller vertex).
  std::uint32_t find(std::uint32_t v) {
    for (;;) {
      const std::uint32_t p = parent_[v].load(std::memory_order_relaxed);
      if (p == v) return v;
      const std::uint32_t grand = parent_[p].load(std::memory_order_relaxed);
      if (grand != p) {
        std::uint32_t expected = p;
        parent_[v].compare_exchange_weak(expected, grand, std::memory_order_relaxed);
      }
      v = grand;
    }
  }

  void unite(std::uint32_t a, std::uint32_t b) {
    for (;;) {
      a = find(a);
      b = find(b);
      if (a == b) return;
      if (a > b) std::swap(a, b);
      std::uint32_t expected = b;  // b is still a root: hang it under a
      if (parent_[b].compare_exchange_strong(expected, a, std::memory_order_relaxed)) return;
    }
  }

 private:
  std::unique_ptr<std::atomic<std::uint32_t>[]> parent_;
};

/// The components of `graph` (symmetric: w lists v if v lists w) over the edges (u, w) with `counts(u, w, e)`,
/// e the edge's index in CSR order (a symmetric test: it is asked from the smaller end only), numbered by
/// their first vertex: each vertex's component into `component_of`, each component's size into `size`.
template <class ConcurrencyTag, class Graph, class Counts>
void components_over(const Graph& graph, const Counts& counts, std::vector<std::uint32_t>& component_of,
                     std::vector<std::size_t>& size) {
  const std::size_t n = graph.number_of_vertices();
  Min_root_forest forest(n);
  for_each_block<ConcurrencyTag>(n, 4096, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t u = begin; u != end; ++u) {
      std::size_t e = graph.first_edge(std::uint32_t(u));
      for (const auto w : graph.neighbors(std::uint32_t(u))) {
        if (w > u && counts(std::uint32_t(u), w, e)) forest.unite(std::uint32_t(u), w);
        ++e;
      }
    }
  });
  component_of.resize(n);
  size.clear();
  for (std::uint32_t v = 0; v != n; ++v) {
    const std::uint32_t root = forest.find(v);  // v itself or a smaller vertex, numbered already
    if (root == v) {
      component_of[v] = std::uint32_t(size.size());
      size.push_back(0);
    } else {
      component_of[v] = component_of[root];
    }
    ++size[component_of[v]];
  }
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_SEARCH_GRAPH_COMPONENTS_H
