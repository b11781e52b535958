// Internal: the cut that makes the angle around a source single-valued, for harmonic_angle.h.
//
// The cut runs from the source's center to the sink's along the shortest path of graph vertices between the
// nearest samples (on a surface of genus 0 any simple path between them opens the angle's period). The
// vertices of a band along it are labeled by their side, 1 on its right and 0 on its left (the path's own
// vertices), and an edge from a left vertex to a right one carries the angle's offset -2 pi, the reverse
// +2 pi: the angle, counter-clockwise about the normal, is 2 pi more just right of the cut than just left of
// it. Because the offsets are the difference of a labeling they are consistent by construction: they add up
// to zero around every cycle of edges except those around the cut's ends, whatever the labels (a vertex put
// on the wrong side moves the cut around it, by less than an edge). Vertices beyond the ends carry no label.
// The band is two edges wide: a k-nearest graph is not planar, and an edge crossing the cut can join two of
// the path's neighbors as well as pass through a path vertex.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_HARMONIC_CUT_H
#define DIRFIELD_INTERNAL_HARMONIC_CUT_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/surface/local_triangulation.h>
#include <dirfield/internal/fitting/tangent.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>
#include <vector>

namespace dirfield {
namespace internal {

/// The cut and the angle's offsets along the edges (CSR order).
struct Harmonic_cut {
  std::vector<Neighborhood_graph::Vertex> path;  ///< from the source's center vertex to the sink's
  Large_vector<double> jump;                     ///< per edge: a multiple of 2 pi, nonzero across the cut
  std::vector<signed char> side;                 ///< per vertex: 1 right of the cut, 0 left, -1 unlabeled
  std::size_t crossing_edges = 0;                ///< edges that cross the cut
};

/// The shortest path (by length) from `from` to `to` over the edges of positive weight; nothing if none joins them.
inline std::optional<std::vector<Neighborhood_graph::Vertex>> shortest_path(const Neighborhood_graph& graph,
                                                                         const Large_vector<double>& weight,
                                                                         Neighborhood_graph::Vertex from,
                                                                         Neighborhood_graph::Vertex to) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  std::vector<double> distance(n, std::numeric_limits<double>::infinity());
  std::vector<Vertex> previous(n, from);
  using Entry = std::pair<double, Vertex>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  distance[from] = 0;
  queue.emplace(0., from);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (v == to) break;
    if (d > distance[v]) continue;
    std::size_t e = graph.first_edge(v);
    for (const Vertex w : graph.neighbors(v)) {
      if (weight[e++] <= 0) continue;
      const double next = d + std::sqrt(CGAL::squared_distance(graph.point(v), graph.point(w)));
      if (next < distance[w]) {
        distance[w] = next;
        previous[w] = v;
        queue.emplace(next, w);
      }
    }
  }
  if (distance[to] == std::numeric_limits<double>::infinity()) return std::nullopt;
  std::vector<Vertex> path{to};
  while (path.back() != from) path.push_back(previous[path.back()]);
  std::reverse(path.begin(), path.end());
  return path;
}

/// The side of the cut vertex x lies on, near path vertex k: 1 right of it (clockwise about the normal from
/// the path's forward direction), 0 left, -1 beyond its ends (where the nearest point of the cut is one of
/// its ends). The cut runs through the path's vertices, from `ends[0]` instead of the first to `ends[1]`
/// instead of the last; the nearest point is sought on its segments within three steps of vertex k.
inline int side_of_cut(const Neighborhood_graph& graph, const Direction_field& field,
                       const std::vector<Neighborhood_graph::Vertex>& path, const std::array<Point, 2>& ends,
                       std::size_t k, const Point& x) {
  const auto at = [&](std::size_t j) { return j == 0 ? ends[0] : j + 1 == path.size() ? ends[1] : graph.point(path[j]); };
  const std::size_t first = k >= 3 ? k - 3 : 0, last = std::min(path.size() - 1, k + 3);
  double nearest = std::numeric_limits<double>::infinity();
  int side = -1;
  for (std::size_t j = first; j < last; ++j) {
    const Point a = at(j), b = at(j + 1);
    const Vector ab = b - a;
    const double length2 = ab.squared_length();
    const double s = length2 > 0 ? std::clamp((x - a) * ab / length2, 0., 1.) : 0.;
    const Point foot = a + ab * s;
    const double d2 = CGAL::squared_distance(x, foot);
    if (!(d2 < nearest)) continue;
    nearest = d2;
    const bool beyond = (j == 0 && s == 0) || (j + 2 == path.size() && s == 1);
    const Vector normal = field.normal(path[s < 0.5 ? j : j + 1]);
    side = beyond ? -1 : CGAL::cross_product(ab, x - foot) * normal < 0 ? 1 : 0;
  }
  return side;
}

/// The cut along the shortest path of positive weights from the source's center vertex to the sink's, ending
/// at the centers themselves (`ends`: the angle's singular points are there, not at the nearest samples), with
/// each edge's offset; nothing if no such path joins them.
inline std::optional<Harmonic_cut> harmonic_cut(const Neighborhood_graph& graph, const Direction_field& field,
                                                const Large_vector<double>& weight, Neighborhood_graph::Vertex source,
                                                Neighborhood_graph::Vertex sink, const std::array<Point, 2>& ends,
                                                double min_cos) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  auto path = shortest_path(graph, weight, source, sink);
  if (!path || path->size() < 2) return std::nullopt;
  Harmonic_cut cut;
  cut.path = std::move(*path);
  // The band: vertices within two edges of the path, on its sheet, labeled by their side (path vertices left).
  constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> nearest(n, none);
  std::vector<double> distance(n, std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k != cut.path.size(); ++k) {
    const Vertex p = cut.path[k];
    const auto visit = [&](Vertex w) {
      const Vector d = graph.point(w) - graph.point(p);
      const double d2 = d.squared_length();
      if (d2 < distance[w] && same_sheet(field.normal(p), field.normal(w), d, min_cos)) {
        distance[w] = d2;
        nearest[w] = k;
      }
    };
    for (const Vertex w : graph.neighbors(p)) {
      visit(w);
      for (const Vertex x : graph.neighbors(w)) visit(x);
    }
  }
  std::vector<signed char>& side = cut.side;
  side.assign(n, -1);
  for (Vertex v = 0; v != n; ++v)
    if (nearest[v] != none) side[v] = static_cast<signed char>(side_of_cut(graph, field, cut.path, ends, nearest[v], graph.point(v)));
  for (const Vertex p : cut.path) side[p] = 0;
  // The offsets are the coboundary of the side (times -2 pi) within the band: they sum to zero around every
  // cycle of the band, so the angle's only periods are around the cut's two ends.
  cut.jump.assign(weight.size(), 0.);
  for (Vertex v = 0; v != n; ++v) {
    std::size_t e = graph.first_edge(v);
    for (const Vertex w : graph.neighbors(v)) {
      const std::size_t edge = e++;
      if (side[v] < 0 || side[w] < 0 || side[v] == side[w]) continue;
      cut.jump[edge] = -2 * M_PI * (side[w] - side[v]);
      cut.crossing_edges += v < w;
    }
  }
  return cut;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_HARMONIC_CUT_H
