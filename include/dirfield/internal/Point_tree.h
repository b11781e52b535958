// Internal: a CGAL kd-tree over points held in a vector, addressed by 32-bit index (the idiom of
// CGAL's Point_set_processing_3/internal/Neighbor_query.h, without copying the points).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_POINT_TREE_H
#define DIRFIELD_INTERNAL_POINT_TREE_H

#include <dirfield/internal/kernel.h>
#include <dirfield/internal/parallel.h>

#include <CGAL/Fuzzy_sphere.h>
#include <CGAL/Kd_tree.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/property_map.h>

#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace dirfield {
namespace internal {

class Point_tree {
  using Point_pmap = CGAL::Pointer_property_map<Point>::const_type;
  using Base_traits = CGAL::Search_traits_3<Work_kernel>;
  using Traits = CGAL::Search_traits_adapter<std::uint32_t, Point_pmap, Base_traits>;
  using Splitter = CGAL::Sliding_midpoint<Traits>;
  using Distance = CGAL::Distance_adapter<std::uint32_t, Point_pmap, CGAL::Euclidean_distance<Base_traits>>;
  using Tree = CGAL::Kd_tree<Traits, Splitter, CGAL::Tag_true, CGAL::Tag_true>;
  using Knn = CGAL::Orthogonal_k_neighbor_search<Traits, Distance, Splitter, Tree>;
  using Sphere = CGAL::Fuzzy_sphere<Traits>;

  // Counts what a search reports without storing it (Kd_tree::search copy-assigns its output iterator).
  struct Counter {
    std::size_t* count;
    Counter& operator*() { return *this; }
    Counter& operator++() { return *this; }
    Counter operator++(int) { return *this; }
    Counter& operator=(std::uint32_t) { ++*count; return *this; }
  };

 public:
  /// Indexes `points`, which must outlive the tree and not change. Built at once, never lazily: a lazy
  /// build on the first query is not thread-safe (CGAL-NOTES.md section 3).
  template <class ConcurrencyTag>
  Point_tree(const Point_array& points, ConcurrencyTag)
      : map_(points.data()), ids_(points.size()) {
    std::iota(ids_.begin(), ids_.end(), std::uint32_t(0));
    tree_.insert(ids_.begin(), ids_.end());
#ifdef CGAL_LINKED_WITH_TBB
    if constexpr (is_parallel<ConcurrencyTag>()) {
      tree_.template build<CGAL::Parallel_tag>();
      return;
    }
#endif
    tree_.build();
  }
  Point_tree(const Point_tree&) = delete;
  Point_tree& operator=(const Point_tree&) = delete;

  /// Appends to `out` the indices of all points within `radius` of `center` (and perhaps a few just outside:
  /// callers filter with their own exact test).
  void points_in_ball(const Point& center, double radius, std::vector<std::uint32_t>& out) const {
    tree_.search(std::back_inserter(out), Sphere(center, radius, 0., tree_.traits()));
  }

  std::size_t count_in_ball(const Point& center, double radius) const {
    std::size_t count = 0;
    tree_.search(Counter{&count}, Sphere(center, radius, 0., tree_.traits()));
    return count;
  }

  /// The k nearest points to `center` as (index, squared distance), nearest first.
  void nearest(const Point& center, unsigned k, std::vector<std::pair<std::uint32_t, double>>& out) const {
    Knn search(tree_, center, k, 0., true, Distance(map_));
    for (const auto& r : search) out.emplace_back(r.first, r.second);
  }

 private:
  Point_pmap map_;
  Index_array ids_;
  Tree tree_{Splitter(24), Traits(map_)};  // buckets of 24: faster build and radius search than 10
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_POINT_TREE_H
