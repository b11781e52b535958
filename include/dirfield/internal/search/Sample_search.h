// Internal: what the projections and the field sampler search: the graph's points, one normal per point,
// and a kd-tree over the points, built once (queries are then thread-safe).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_SAMPLE_SEARCH_H
#define DIRFIELD_INTERNAL_SAMPLE_SEARCH_H

#include <dirfield/Neighborhood_graph.h>
#include <dirfield/errors.h>
#include <dirfield/internal/search/Point_tree.h>

#include <cmath>
#include <string>
#include <vector>

namespace dirfield {
namespace internal {

struct Sample_search {
  const Neighborhood_graph* graph;
  const Vector_array* normals;
  Point_tree tree;

  /// `who` names the user in the error raised when the sizes differ. Both arrays must outlive the search.
  Sample_search(const Neighborhood_graph& g, const Vector_array& n, const std::string& who)
      : graph(&g), normals(&n), tree(g.points(), CGAL::Sequential_tag()) {
    if (n.size() != g.number_of_vertices()) throw Invalid_input(who + ": one normal per graph vertex is needed");
  }
  const Point& point(std::uint32_t i) const { return graph->point(i); }

  /// The samples within `radius` of q, or, where fewer than `minimum` are, the `minimum` nearest as long as
  /// the nearest is within `radius` (sparse parts of a scan, as the graph's `minimum_neighbors`). Returns the
  /// support radius used (0 if no sample is within `radius`).
  double gather(const Point& q, double radius, unsigned minimum, std::vector<std::uint32_t>& out) const {
    out.clear();
    std::vector<std::uint32_t> found;
    tree.points_in_ball(q, radius, found);
    for (const auto i : found)
      if (CGAL::squared_distance(point(i), q) <= radius * radius) out.push_back(i);
    if (out.size() >= minimum) return radius;
    std::vector<std::pair<std::uint32_t, double>> nearest;
    tree.nearest(q, minimum, nearest);
    if (nearest.empty() || nearest.front().second > radius * radius) {
      out.clear();
      return 0;
    }
    out.clear();
    for (const auto& [i, d2] : nearest) out.push_back(i);
    return std::sqrt(nearest.back().second) * (1 + 1e-9);
  }
  const Vector& normal(std::uint32_t i) const { return (*normals)[i]; }
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_SAMPLE_SEARCH_H
