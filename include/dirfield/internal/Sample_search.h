// Internal: what the projections and the field sampler search: the graph's points, one normal per point,
// and a kd-tree over the points, built once (queries are then thread-safe).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_SAMPLE_SEARCH_H
#define DIRFIELD_INTERNAL_SAMPLE_SEARCH_H

#include <dirfield/Neighborhood_graph.h>
#include <dirfield/errors.h>
#include <dirfield/internal/Point_tree.h>

#include <string>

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
  const Vector& normal(std::uint32_t i) const { return (*normals)[i]; }
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_SAMPLE_SEARCH_H
