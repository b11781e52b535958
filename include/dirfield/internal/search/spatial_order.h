// Internal: the spatial (Hilbert) order in which dirfield stores points. Neighbor queries issued in this
// order touch the tree's nodes and the points in cache order, much faster than in input order, and
// every later pass over the graph gains the same locality.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_SPATIAL_ORDER_H
#define DIRFIELD_INTERNAL_SPATIAL_ORDER_H

#include <dirfield/internal/kernel.h>
#include <dirfield/internal/parallel.h>

#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/property_map.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace dirfield {
namespace internal {

/// The indices of `points` in Hilbert order (median policy), and, if `sorted` is given, the points in that
/// order. Deterministic: CGAL shuffles with a fixed seed, and the parallel sort splits the range exactly as
/// the sequential one does. The points are sorted along with their indices, so that each comparison finds
/// its point at hand instead of behind an index, and the order is the same (the sort makes the same
/// comparisons).
template <class ConcurrencyTag>
Index_array hilbert_order(const Point_array& points, Point_array* sorted = nullptr) {
  using Indexed = std::pair<Point, std::uint32_t>;
  std::vector<Indexed, Large_allocator<Indexed>> indexed(points.size());
  for (std::size_t v = 0; v != points.size(); ++v) indexed[v] = {points[v], std::uint32_t(v)};
  CGAL::Spatial_sort_traits_adapter_3<Work_kernel, CGAL::First_of_pair_property_map<Indexed>> traits;
#ifdef CGAL_LINKED_WITH_TBB
  if constexpr (is_parallel<ConcurrencyTag>())
    CGAL::hilbert_sort<CGAL::Parallel_tag>(indexed.begin(), indexed.end(), traits);
  else
#endif
    CGAL::hilbert_sort<CGAL::Sequential_tag>(indexed.begin(), indexed.end(), traits);
  Index_array order(points.size());
  if (sorted) sorted->resize(points.size());
  for (std::size_t v = 0; v != points.size(); ++v) {
    order[v] = indexed[v].second;
    if (sorted) (*sorted)[v] = indexed[v].first;
  }
  return order;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_SPATIAL_ORDER_H
