// Internal: the components of the graph over the edges whose normals agree, the parts the wavefront can
// reach from one seed (initialize_directions gives every part without a direction a random one).
//
// A union-find in parallel: each block of vertices unites its edges (u, w), w > u (the graph is symmetric),
// by compare-and-swap, always hanging the larger root under the smaller one. So every root is its
// component's smallest vertex, whatever order the unions came in, and numbering the components in the order
// of their roots gives the same result at any thread count.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_FIELD_AGREEING_COMPONENTS_H
#define DIRFIELD_INTERNAL_FIELD_AGREEING_COMPONENTS_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/parallel.h>

#include <atomic>
#include <cstdint>
#include <memory>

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

/// Components of the graph restricted to edges whose normals agree (cos at least `min_normal_cos`),
/// numbered by their first vertex.
template <class ConcurrencyTag>
Graph_components agreeing_components(const Neighborhood_graph& graph, const Direction_field& field, double min_normal_cos) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  Min_root_forest forest(n);
  for_each_block<ConcurrencyTag>(n, 4096, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t u = begin; u != end; ++u)
      for (const Vertex w : graph.neighbors(Vertex(u)))
        if (w > u && field.normal(Vertex(u)) * field.normal(w) >= min_normal_cos) forest.unite(Vertex(u), w);
  });
  Graph_components c;
  c.component_of.resize(n);
  for (Vertex v = 0; v != n; ++v) {
    const Vertex root = forest.find(v);  // v itself or a smaller vertex, numbered already
    if (root == v) {
      c.component_of[v] = std::uint32_t(c.size.size());
      c.size.push_back(0);
    } else {
      c.component_of[v] = c.component_of[root];
    }
    ++c.size[c.component_of[v]];
  }
  return c;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_FIELD_AGREEING_COMPONENTS_H
