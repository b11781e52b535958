// Internal: the spatial (Hilbert) order in which dirfield stores points. Neighbor queries issued in this
// order were 2.3 to 3 times faster than in input order (CGAL-NOTES.md section 3), and every later pass over
// the graph gains the same cache locality.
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
#include <numeric>
#include <vector>

namespace dirfield {
namespace internal {

/// The indices of `points` in Hilbert order (median policy). Deterministic: CGAL shuffles with a fixed
/// seed, and the parallel sort splits the range exactly as the sequential one does.
template <class ConcurrencyTag>
Index_array hilbert_order(const Point_array& points) {
  Index_array order(points.size());
  std::iota(order.begin(), order.end(), std::uint32_t(0));
  // A map keyed by std::uint32_t: the traits' point type must be the value type being sorted.
  using Point_pmap = boost::iterator_property_map<const Point*, boost::typed_identity_property_map<std::uint32_t>,
                                                  Point, const Point&>;
  CGAL::Spatial_sort_traits_adapter_3<Work_kernel, Point_pmap> traits(Point_pmap(points.data()));
#ifdef CGAL_LINKED_WITH_TBB
  if constexpr (is_parallel<ConcurrencyTag>()) {
    CGAL::hilbert_sort<CGAL::Parallel_tag>(order.begin(), order.end(), traits);
    return order;
  }
#endif
  CGAL::hilbert_sort<CGAL::Sequential_tag>(order.begin(), order.end(), traits);
  return order;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_SPATIAL_ORDER_H
