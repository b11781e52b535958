// Internal: a graph's neighbor lists in compressed sparse row order, in 2 bytes per neighbor where they fit.
//
// The graph's vertices are in spatial (Hilbert) order, so nearly all neighbors of a vertex lie within 32,767
// positions of it. Such a vertex ("narrow") stores its list as the 16-bit differences w - v; the others
// ("wide": a few vertices, with a neighbor that far in the order) store theirs as 32-bit vertices in a
// second array. The lists then take about half the memory of 32-bit lists, and iterating a list reads half
// the memory. A list is decoded by its iterator, which yields vertices.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_NEIGHBOR_LISTS_H
#define DIRFIELD_INTERNAL_NEIGHBOR_LISTS_H

#include <dirfield/Neighbor_range.h>
#include <dirfield/errors.h>
#include <dirfield/internal/kernel.h>

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>

namespace dirfield {
namespace internal {

class Neighbor_lists {
 public:
  using Vertex = std::uint32_t;

  using iterator = Neighbor_iterator;
  using Range = Neighbor_range;

  /// Empty lists whose first vertex will be `first_vertex` (a block of a larger graph's lists, see `append`).
  explicit Neighbor_lists(Vertex first_vertex = 0) { clear(first_vertex); }

  /// Removes every list, keeping the memory; the next list appended is first_vertex's.
  void clear(Vertex first_vertex) {
    first_vertex_ = first_vertex;
    first_edge_.assign(1, 0);
    first_wide_.assign(1, 0);
    deltas_.clear();
    wide_.clear();
  }
  /// Room for this many edges in total (narrow ones; the wide ones grow as needed).
  void reserve(std::size_t vertices, std::size_t edges) {
    first_edge_.reserve(vertices + 1);
    first_wide_.reserve(vertices + 1);
    deltas_.reserve(edges);
  }
  std::size_t edge_capacity() const { return deltas_.capacity(); }

  /// Appends the list of the next vertex: [begin, end), sorted, without the vertex itself.
  template <class Iterator>
  void append(Iterator begin, Iterator end) {
    const Vertex v = first_vertex_ + Vertex(vertices());
    const std::size_t count = std::size_t(std::distance(begin, end));
    check_edges(edges() + count);
    const bool wide = count != 0 && (!near(v, *begin) || !near(v, *std::prev(end)));  // sorted: the ends
    if (wide)
      wide_.insert(wide_.end(), begin, end);
    else
      for (Iterator it = begin; it != end; ++it) deltas_.push_back(std::int16_t(std::int32_t(*it - v)));
    first_edge_.push_back(first_edge_.back() + Vertex(count));
    first_wide_.push_back(Vertex(wide_.size()));
  }
  /// Appends the lists of `next`, whose first vertex must follow this one's last.
  void append(const Neighbor_lists& next) {
    if (next.first_vertex_ != first_vertex_ + vertices()) throw Invalid_input("neighbor lists: blocks out of order");
    const Vertex edge_base = Vertex(edges()), wide_base = Vertex(wide_.size());
    check_edges(edges() + next.edges());
    for (std::size_t i = 1; i != next.first_edge_.size(); ++i) {
      first_edge_.push_back(edge_base + next.first_edge_[i]);
      first_wide_.push_back(wide_base + next.first_wide_[i]);
    }
    deltas_.insert(deltas_.end(), next.deltas_.begin(), next.deltas_.end());
    wide_.insert(wide_.end(), next.wide_.begin(), next.wide_.end());
  }
  /// Frees unused capacity (each array is copied if it has any).
  void shrink_to_fit() {
    first_edge_.shrink_to_fit();
    first_wide_.shrink_to_fit();
    deltas_.shrink_to_fit();
    wide_.shrink_to_fit();
  }

  /// The number of lists.
  std::size_t vertices() const { return first_edge_.size() - 1; }
  /// The number of neighbors in all lists.
  std::size_t edges() const { return first_edge_.back(); }
  /// The index of v's first edge (v counted from this block's first vertex).
  std::size_t first_edge(Vertex v) const { return first_edge_[v]; }
  std::size_t degree(Vertex v) const { return first_edge_[v + 1] - first_edge_[v]; }
  /// The list of v (counted from this block's first vertex).
  Range neighbors(Vertex v) const {
    const std::ptrdiff_t count = std::ptrdiff_t(degree(v));
    const Vertex wide_begin = first_wide_[v];
    const iterator b = first_wide_[v + 1] != wide_begin
                           ? iterator(nullptr, wide_.data() + wide_begin, 0, 0)
                           : iterator(deltas_.data() + (first_edge_[v] - wide_begin), nullptr, first_vertex_ + v, 0);
    return {b, b + count};
  }
  /// Bytes held, capacity included.
  std::size_t memory_bytes() const {
    return (first_edge_.capacity() + first_wide_.capacity() + wide_.capacity()) * sizeof(Vertex) +
           deltas_.capacity() * sizeof(std::int16_t);
  }

 private:
  static bool near(Vertex v, Vertex w) {
    const std::int64_t d = std::int64_t(w) - std::int64_t(v);
    return d >= -std::numeric_limits<std::int16_t>::max() && d <= std::numeric_limits<std::int16_t>::max();
  }
  static void check_edges(std::size_t edges) {
    if (edges >= std::numeric_limits<Vertex>::max())
      throw Resource_error("the neighborhood graph has more than 2^32 - 1 edges: use a smaller radius");
  }

  Vertex first_vertex_ = 0;
  Index_array first_edge_;  // per vertex and one more: the edges before it
  Index_array first_wide_;  // per vertex and one more: the wide lists' edges before it
  Large_vector<std::int16_t> deltas_;  // the narrow lists, w - v
  Index_array wide_;                   // the wide lists
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_NEIGHBOR_LISTS_H
