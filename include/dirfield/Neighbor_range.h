/// \file Neighbor_range.h
/// The neighbors of one vertex of a `Neighborhood_graph`, as the graph stores them: a list of 16-bit
/// differences to the vertex where all fit (vertices in spatial order are mostly close to their neighbors),
/// else of 32-bit vertices. The iterator decodes them as it reads.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_NEIGHBOR_RANGE_H
#define DIRFIELD_NEIGHBOR_RANGE_H

#include <cstddef>
#include <cstdint>
#include <iterator>

namespace dirfield {

/// A position in one vertex's list: a random-access iterator yielding vertices (by value).
class Neighbor_iterator {
 public:
  using Vertex = std::uint32_t;  ///< a vertex of the graph

  using iterator_category = std::random_access_iterator_tag;  ///< random access
  using value_type = Vertex;                                  ///< a neighbor
  using difference_type = std::ptrdiff_t;                     ///< positions' difference
  using pointer = void;                                       ///< none: neighbors are decoded values
  using reference = Vertex;                                   ///< a neighbor, by value

  /// A singular iterator.
  Neighbor_iterator() = default;
  /// The i-th neighbor of vertex `base`, whose list is either the 16-bit differences `deltas` or the vertices
  /// `wide` (the other one null).
  /// \param deltas the differences w - base, or null \param wide the vertices, or null
  /// \param base the list's vertex \param i the position in the list
  Neighbor_iterator(const std::int16_t* deltas, const Vertex* wide, Vertex base, difference_type i)
      : deltas_(deltas), wide_(wide), base_(base), i_(i) {}

  // The operations of a random-access iterator. (Unsigned wrap-around adds a negative difference.)
  // The iterators compared or subtracted below must be positions in the same list.
  Vertex operator*() const { return wide_ ? wide_[i_] : base_ + Vertex(std::int32_t(deltas_[i_])); }  ///< \returns the neighbor here
  Vertex operator[](difference_type k) const { return *(*this + k); }  ///< \param k an offset \returns the neighbor k positions on
  Neighbor_iterator& operator++() { ++i_; return *this; }  ///< Moves to the next position. \returns `*this`
  Neighbor_iterator operator++(int) { Neighbor_iterator old = *this; ++i_; return old; }  ///< Moves to the next position. \returns the position before
  Neighbor_iterator& operator--() { --i_; return *this; }  ///< Moves to the previous position. \returns `*this`
  Neighbor_iterator operator--(int) { Neighbor_iterator old = *this; --i_; return old; }  ///< Moves to the previous position. \returns the position before
  Neighbor_iterator& operator+=(difference_type k) { i_ += k; return *this; }  ///< Moves k positions on. \param k an offset \returns `*this`
  Neighbor_iterator& operator-=(difference_type k) { i_ -= k; return *this; }  ///< Moves k positions back. \param k an offset \returns `*this`
  friend Neighbor_iterator operator+(Neighbor_iterator it, difference_type k) { return it += k; }  ///< \param it a position \param k an offset \returns the position k on from it
  friend Neighbor_iterator operator+(difference_type k, Neighbor_iterator it) { return it += k; }  ///< \param k an offset \param it a position \returns the position k on from it
  friend Neighbor_iterator operator-(Neighbor_iterator it, difference_type k) { return it -= k; }  ///< \param it a position \param k an offset \returns the position k back from it
  friend difference_type operator-(const Neighbor_iterator& a, const Neighbor_iterator& b) { return a.i_ - b.i_; }  ///< \param a a position \param b a position \returns the number of positions from b to a
  friend bool operator==(const Neighbor_iterator& a, const Neighbor_iterator& b) { return a.i_ == b.i_; }  ///< \param a a position \param b a position \returns whether they are the same
  friend bool operator!=(const Neighbor_iterator& a, const Neighbor_iterator& b) { return a.i_ != b.i_; }  ///< \param a a position \param b a position \returns whether they differ
  friend bool operator<(const Neighbor_iterator& a, const Neighbor_iterator& b) { return a.i_ < b.i_; }  ///< \param a a position \param b a position \returns whether a is before b
  friend bool operator>(const Neighbor_iterator& a, const Neighbor_iterator& b) { return a.i_ > b.i_; }  ///< \param a a position \param b a position \returns whether a is after b
  friend bool operator<=(const Neighbor_iterator& a, const Neighbor_iterator& b) { return a.i_ <= b.i_; }  ///< \param a a position \param b a position \returns whether a is not after b
  friend bool operator>=(const Neighbor_iterator& a, const Neighbor_iterator& b) { return a.i_ >= b.i_; }  ///< \param a a position \param b a position \returns whether a is not before b

 private:
  const std::int16_t* deltas_ = nullptr;  // the narrow list's first difference, or null
  const Vertex* wide_ = nullptr;          // the wide list's first vertex, or null
  Vertex base_ = 0;                       // the list's vertex
  difference_type i_ = 0;
};

/// The neighbors of one vertex: a sorted range of vertices.
class Neighbor_range {
 public:
  using Vertex = std::uint32_t;  ///< a vertex of the graph

  /// The neighbors from `b` to `e`.
  /// \param b the first neighbor \param e past the last neighbor
  Neighbor_range(Neighbor_iterator b, Neighbor_iterator e) : begin_(b), end_(e) {}
  /// \returns the position of the first neighbor
  Neighbor_iterator begin() const { return begin_; }
  /// \returns the position past the last neighbor
  Neighbor_iterator end() const { return end_; }
  /// \returns the number of neighbors
  std::size_t size() const { return std::size_t(end_ - begin_); }
  /// \returns whether there is no neighbor
  bool empty() const { return begin_ == end_; }
  /// The i-th neighbor, in sorted order.
  /// \param i a position \pre `i < size()`
  /// \returns the neighbor at position `i`
  Vertex operator[](std::size_t i) const { return begin_[std::ptrdiff_t(i)]; }

 private:
  Neighbor_iterator begin_, end_;
};


}  // namespace dirfield

#endif  // DIRFIELD_NEIGHBOR_RANGE_H
