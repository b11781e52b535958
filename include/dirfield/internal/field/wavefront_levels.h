// Internal: the wavefront in the geodesic order, by levels. With the border's keys known in advance (the
// smoothed distances), the front takes the vertices in the order of (key, index); a vertex's estimate reads
// the neighbors taken before it. That order is a dependency order: a vertex's level is one more than the
// highest level among its earlier neighbors (seeds: level 0), so two vertices of one level are never
// neighbors and every vertex of a level can be estimated at once, from the same neighbors as in order.
// A vertex whose estimate vanishes is taken again once a neighbor has been directed (after that level,
// in order). The result does not depend on the thread count.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_FIELD_WAVEFRONT_LEVELS_H
#define DIRFIELD_INTERNAL_FIELD_WAVEFRONT_LEVELS_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/field/direction_estimate.h>
#include <dirfield/internal/parallel.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numeric>
#include <vector>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/parallel_sort.h>
#endif

namespace dirfield {
namespace internal {

/// The vertices the front reaches (a finite distance from a seed, not a seed), sorted by (key, index); those
/// whose key is not finite (a fit that failed) last, by index.
template <class ConcurrencyTag>
std::vector<std::uint32_t> front_order(const Large_vector<double>& key, const Large_vector<double>& dist,
                                       const std::vector<std::uint8_t>& is_seed) {
  std::vector<std::uint32_t> order;
  for (std::uint32_t v = 0; v != key.size(); ++v)
    if (!is_seed[v] && std::isfinite(dist[v])) order.push_back(v);
  const auto before = [&](std::uint32_t a, std::uint32_t b) {
    const bool fa = std::isfinite(key[a]), fb = std::isfinite(key[b]);
    if (fa != fb) return fa;
    return (fa && key[a] != key[b]) ? key[a] < key[b] : a < b;
  };
#ifdef CGAL_LINKED_WITH_TBB
  if constexpr (is_parallel<ConcurrencyTag>()) {
    tbb::parallel_sort(order.begin(), order.end(), before);
    return order;
  }
#endif
  std::sort(order.begin(), order.end(), before);
  return order;
}

/// The vertices of `order` grouped by level (each level in the order's sequence): level l (from 1) is
/// [first[l], first[l + 1]) of the returned list.
inline std::vector<std::uint32_t> front_levels(const Neighborhood_graph& graph, const std::vector<std::uint32_t>& order,
                                               std::vector<std::size_t>& first) {
  // In the order's sequence the earlier neighbors are those with a level already; every other vertex (a
  // seed, one not reached, one later in the order) has level 0 so far, and 0 + 1 never raises l.
  std::vector<std::uint32_t> level(graph.number_of_vertices(), 0);
  std::uint32_t levels = 0;
  for (const std::uint32_t v : order) {
    std::uint32_t l = 1;
    for (const std::uint32_t w : graph.neighbors(v)) l = std::max(l, level[w] + 1);
    level[v] = l;
    levels = std::max(levels, l);
  }
  first.assign(std::size_t(levels) + 2, 0);
  for (const std::uint32_t v : order) ++first[level[v] + 1];
  std::partial_sum(first.begin(), first.end(), first.begin());
  std::vector<std::uint32_t> grouped(order.size());
  std::vector<std::size_t> fill(first.begin(), first.end() - 1);
  for (const std::uint32_t v : order) grouped[fill[level[v]]++] = v;
  return grouped;
}

/// What the levels did.
struct Level_front_report {
  std::size_t resolved = 0, deferrals = 0;
  bool cancelled = false;
};

/// Directs the front's vertices level by level (see the file comment), numbering them in `order` from
/// `next_order`; `callback` is called after the level that passes each hundredth of the vertices.
template <class ConcurrencyTag>
Level_front_report direct_by_levels(const Neighborhood_graph& graph, Direction_field& field, const Edge_weights& weights,
                                    const Estimate_options& options, const Large_vector<double>& key,
                                    const Large_vector<double>& dist, const std::vector<std::uint8_t>& is_seed, Index_array& order,
                                    std::uint32_t& next_order, const std::function<bool(double)>& callback) {
  const std::size_t n = graph.number_of_vertices();
  std::vector<std::size_t> first;
  const std::vector<std::uint32_t> grouped = front_levels(graph, front_order<ConcurrencyTag>(key, dist, is_seed), first);
  std::vector<std::uint8_t> deferred(n, 0);
  std::vector<std::uint32_t> retry, next_retry;
  std::size_t waiting = 0;  // deferred vertices not yet directed
  Level_front_report report;
  const auto estimate_at = [&](std::uint32_t v) {
    return estimate_direction(graph, field, weights, v, options, [](std::uint32_t) { return true; }).direction;
  };
  // Once v is directed: its number, and its deferred neighbors taken again after this level.
  const auto numbered = [&](std::uint32_t v) {
    order[v] = next_order++;
    ++report.resolved;
    if (waiting == 0) return;
    for (const std::uint32_t w : graph.neighbors(v))
      if (deferred[w] == 1) deferred[w] = 2, next_retry.push_back(w);
  };
  const std::size_t report_every = std::max<std::size_t>(1, n / 100);
  for (std::size_t l = 1; l + 1 < first.size(); ++l) {
    const std::size_t begin = first[l], end = first[l + 1];
    // No two vertices of a level are neighbors: each reads only directions set before the level.
    for_each_block<ConcurrencyTag>(end - begin, 64, [&](std::size_t, std::size_t from, std::size_t to) {
      for (std::size_t i = begin + from; i != begin + to; ++i) field.set_direction(grouped[i], estimate_at(grouped[i]));
    });
    // In order: the level's vertices numbered, those left without a direction deferred.
    const std::uint32_t before = next_order;
    for (std::size_t i = begin; i != end; ++i) {
      if (field.is_directed(grouped[i])) {
        numbered(grouped[i]);
      } else {
        deferred[grouped[i]] = 1;
        ++waiting;
        ++report.deferrals;
      }
    }
    // The deferred vertices a neighbor has now directed, in order (rare: sequential).
    while (!next_retry.empty()) {
      retry.swap(next_retry);
      next_retry.clear();
      for (const std::uint32_t w : retry) {
        if (!field.set_direction(w, estimate_at(w))) {  // (a zero estimate sets nothing)
          deferred[w] = 1;
          ++report.deferrals;
          continue;
        }
        deferred[w] = 0;
        --waiting;
        numbered(w);
      }
    }
    if (callback && next_order / report_every != before / report_every && !callback(double(next_order) / double(n))) {
      report.cancelled = true;
      break;
    }
  }
  return report;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_FIELD_WAVEFRONT_LEVELS_H
