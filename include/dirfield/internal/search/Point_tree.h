// Internal: a CGAL kd-tree over points held in a vector, addressed by 32-bit index (the idiom of
// CGAL's Point_set_processing_3/internal/Neighbor_query.h, without copying the points).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_POINT_TREE_H
#define DIRFIELD_INTERNAL_POINT_TREE_H

#include <dirfield/internal/search/equal_items.h>
#include <dirfield/internal/kernel.h>
#include <dirfield/internal/parallel.h>

#include <CGAL/Fuzzy_sphere.h>
#include <CGAL/Kd_tree.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/property_map.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <unordered_map>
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
  /// build on the first query is not thread-safe.
  template <class ConcurrencyTag>
  Point_tree(const Point_array& points, ConcurrencyTag) : map_(points.data()) {
    leave_out_copies(points);
    tree_.insert(ids_.begin(), ids_.end());
    build_kd_tree<ConcurrencyTag>(tree_);
  }
  Point_tree(const Point_tree&) = delete;
  Point_tree& operator=(const Point_tree&) = delete;

  /// Appends to `out` the indices of all points within `radius` of `center` (and perhaps a few just outside:
  /// callers filter with their own exact test).
  void points_in_ball(const Point& center, double radius, std::vector<std::uint32_t>& out) const {
    const std::size_t begin = out.size();
    tree_.search(std::back_inserter(out), Sphere(center, radius, 0., tree_.traits()));
    for (std::size_t i = begin, end = out.size(); i != end; ++i)
      if (const auto* copies = left_out(out[i])) out.insert(out.end(), copies->begin(), copies->end());
  }

  std::size_t count_in_ball(const Point& center, double radius) const {
    std::size_t count = 0;
    if (copies_.empty()) {
      tree_.search(Counter{&count}, Sphere(center, radius, 0., tree_.traits()));
    } else {
      std::vector<std::uint32_t> found;
      points_in_ball(center, radius, found);
      count = found.size();
    }
    return count;
  }

  /// The k nearest points to `center` as (index, squared distance), nearest first.
  void nearest(const Point& center, unsigned k, std::vector<std::pair<std::uint32_t, double>>& out) const {
    const std::size_t begin = out.size();
    Knn search(tree_, center, k, 0., true, Distance(map_));
    for (const auto& r : search) {
      out.emplace_back(r.first, r.second);
      if (const auto* copies = left_out(r.first))  // at the same distance
        for (const std::uint32_t c : *copies) out.emplace_back(c, r.second);
    }
    if (out.size() > begin + k) out.resize(begin + k);
  }

 private:
  /// At most this many points of one position go into the tree (its bucket size): CGAL's sliding midpoint
  /// cannot split equal points and peels them off one at a time, a recursion as deep as their number, so
  /// many copies of one point would overflow the stack (scanners write invalid returns as (0, 0, 0)). The
  /// others are reported with the first.
  static constexpr std::size_t max_copies = 24;

  // A position's bits: equal positions, equal bits (and NaN equals itself).
  static std::array<std::uint64_t, 3> bits(const Point& p) {
    std::array<std::uint64_t, 3> out;
    for (int a = 0; a != 3; ++a) {
      const double c = p[a];
      std::memcpy(&out[std::size_t(a)], &c, sizeof c);
    }
    return out;
  }
  static std::uint64_t position_hash(const Point& p) {
    const auto b = bits(p);
    return hash_words<std::uint64_t>(b.data(), b.size());
  }

  // ids_: the points of the tree, all but the copies beyond max_copies of a position (copies_).
  void leave_out_copies(const Point_array& points) {
    const std::size_t n = points.size();
    ids_.resize(n);
    std::iota(ids_.begin(), ids_.end(), std::uint32_t(0));
    // First a cheap test, one pass: saturating counts of the positions' hashes in about n slots. Where no
    // slot holds more than max_copies, no position does.
    int log_slots = 10;
    while ((std::size_t(1) << log_slots) < n) ++log_slots;
    std::vector<std::uint8_t> counts(std::size_t(1) << log_slots, 0);
    bool crowded = false;
    for (const Point& p : points) {
      std::uint8_t& c = counts[hash_slot(position_hash(p), log_slots)];
      c = std::uint8_t(c + (c != 255));
      crowded = crowded || c > max_copies;
    }
    if (!crowded) return;
    const std::vector<std::uint32_t> first = first_equal_items(
        n, [&](std::uint32_t i) { return position_hash(points[i]); }, [&](std::uint32_t a, std::uint32_t b) { return bits(points[a]) == bits(points[b]); });
    std::vector<std::uint32_t> seen(n, 0);  // per position (its first point): its points so far
    ids_.clear();
    for (std::uint32_t i = 0; i != n; ++i) {
      if (++seen[first[i]] <= max_copies)
        ids_.push_back(i);
      else
        copies_[first[i]].push_back(i);
    }
  }

  const std::vector<std::uint32_t>* left_out(std::uint32_t id) const {
    if (copies_.empty()) return nullptr;
    const auto it = copies_.find(id);
    return it == copies_.end() ? nullptr : &it->second;
  }

  Point_pmap map_;
  Index_array ids_;
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> copies_;  // per tree point: the equal ones left out
  Tree tree_{Splitter(24), Traits(map_)};  // buckets of 24: shallower, faster to build and search than CGAL's 10
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_POINT_TREE_H
