// Internal: a hierarchy of coarser point sets for multiresolution relaxation and the multilevel exact solve.
//
// Each coarser level is a subset of the finer level's points, chosen greedily in vertex (Hilbert) order so that
// no two chosen points are closer than half the finer radius h (only neighbors whose normals agree exclude
// each other, so both sheets of a thin part keep points): a Poisson-disk subsample, about one point in five
// on uniform samples. Constrained points are chosen first and directed ones next, so every constraint region
// keeps points at every level, with their directions and constraints. Each level has its own graph with the
// radius grown by sqrt(n_fine / n_coarse), which keeps the mean degree, and its own field (the chosen points'
// normals and directions) and guide (the chosen points'). Levels are added until one has at most
// `coarsest_points` points or a level would shrink by less than a third.
//
// Prolongation from a coarser level to its finer one works on per-vertex values in the N-th power
// representation (`Planar`, in each vertex's tangent frame): a chosen point takes its coarse value; any other
// point the Gaussian-weighted mean of its chosen neighbors' values, each transported into its frame. By the
// choice every unchosen point has a chosen neighbor within h/2 whose normal agrees.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_FIELD_HIERARCHY_H
#define DIRFIELD_INTERNAL_FIELD_HIERARCHY_H

#include <dirfield/Direction_field.h>
#include <dirfield/Guide.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/field/Edge_weights.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/internal/fitting/tangent.h>

#include <CGAL/property_map.h>

#include <cmath>
#include <limits>
#include <vector>

namespace dirfield {

/// The default size of the coarsest level (named parameter `coarsest_level_points`): of multiresolution
/// relaxation (see relax_directions.h for why), and of the exact solve's multigrid.
constexpr std::size_t default_multiresolution_coarsest_points = 10000;
constexpr std::size_t default_multigrid_coarsest_points = 2000;

namespace internal {

constexpr std::uint32_t not_chosen = std::numeric_limits<std::uint32_t>::max();

struct Coarse_level {
  Neighborhood_graph graph;
  Direction_field field;
  Guide guide;               ///< the chosen points' guide directions (empty without a guide)
  Index_array finer_vertex;  ///< per vertex of this level: the vertex of the finer level it is
  Index_array coarse_of;     ///< per vertex of the finer level: its vertex here, or `not_chosen`
};

/// levels[0] is the first level coarser than the given graph, levels.back() the coarsest.
struct Field_hierarchy {
  std::vector<Coarse_level> levels;
};

/// The greedy Poisson-disk choice on one level (see the file comment); returns the chosen vertices in order.
inline std::vector<std::uint32_t> choose_coarse_points(const Neighborhood_graph& graph, const Direction_field& field,
                                                       double min_cos) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  const double exclusion2 = graph.radius() * graph.radius() / 4;
  std::vector<std::uint8_t> blocked(n, 0);
  std::vector<std::uint32_t> chosen;
  auto visit = [&](Vertex v) {
    if (blocked[v]) return;
    blocked[v] = 1;
    chosen.push_back(v);
    for (Vertex w : graph.neighbors(v))
      if (CGAL::squared_distance(graph.point(v), graph.point(w)) < exclusion2 &&
          field.normal(v) * field.normal(w) >= min_cos)
        blocked[w] = 1;
  };
  for (Vertex v = 0; v != n; ++v)
    if (field.is_constrained(v)) visit(v);
  for (Vertex v = 0; v != n; ++v)
    if (field.is_directed(v) && !field.is_constrained(v)) visit(v);
  for (Vertex v = 0; v != n; ++v) visit(v);
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

template <class ConcurrencyTag>
Coarse_level coarsen(const Neighborhood_graph& graph, const Direction_field& field, const Guide* guide,
                     const std::vector<std::uint32_t>& chosen) {
  Coarse_level level;
  Point_array points(chosen.size());
  for (std::size_t i = 0; i != chosen.size(); ++i) points[i] = graph.point(chosen[i]);
  const double radius = graph.radius() * std::sqrt(double(graph.number_of_vertices()) / double(chosen.size()));
  level.graph = build_neighborhood_graph<ConcurrencyTag>(
      points, parameters::point_map(CGAL::Identity_property_map<Point>()).neighbor_radius(radius));
  const std::size_t m = level.graph.number_of_vertices();
  level.finer_vertex.resize(m);
  level.coarse_of.assign(graph.number_of_vertices(), not_chosen);
  Vector_array normals(m);
  for (std::uint32_t c = 0; c != m; ++c) {
    const std::uint32_t v = chosen[level.graph.input_index(c)];
    level.finer_vertex[c] = v;
    level.coarse_of[v] = c;
    normals[c] = field.normal(v);
  }
  level.field = Direction_field(std::move(normals), field.symmetry());
  for (std::uint32_t c = 0; c != m; ++c) {
    const std::uint32_t v = level.finer_vertex[c];
    if (field.is_directed(v)) level.field.directions()[c] = field.direction(v);
    level.field.set_constrained(c, field.is_constrained(v));
  }
  if (guide) {
    level.guide.symmetry = guide->symmetry;
    level.guide.direction.resize(m);
    if (!guide->confidence.empty()) level.guide.confidence.resize(m);
    for (std::uint32_t c = 0; c != m; ++c) {
      level.guide.direction[c] = guide->direction[level.finer_vertex[c]];
      if (!guide->confidence.empty()) level.guide.confidence[c] = guide->confidence[level.finer_vertex[c]];
    }
  }
  return level;
}

template <class ConcurrencyTag>
Field_hierarchy build_field_hierarchy(const Neighborhood_graph& graph, const Direction_field& field, const Guide* guide,
                                      double min_cos, std::size_t coarsest_points) {
  Field_hierarchy h;
  const Neighborhood_graph* g = &graph;
  const Direction_field* f = &field;
  const Guide* gd = guide;
  while (g->number_of_vertices() > coarsest_points) {
    const std::vector<std::uint32_t> chosen = choose_coarse_points(*g, *f, min_cos);
    if (chosen.size() < 2 || 3 * chosen.size() > 2 * g->number_of_vertices()) break;
    h.levels.push_back(coarsen<ConcurrencyTag>(*g, *f, gd, chosen));
    g = &h.levels.back().graph;
    f = &h.levels.back().field;
    gd = guide ? &h.levels.back().guide : nullptr;
  }
  return h;
}

/// The rotation (a unit complex number, raised to the power N) that transports tangent vectors from w's frame
/// into v's (`fv`, the frame of v's normal).
inline Planar transport_rotation(const Frame& fv, const Vector& nw, int symmetry) {
  const Frame fw(nw);
  Planar r = fv.coordinates(transport(fw.e1, nw, fv.n));
  const double l = std::sqrt(r.squared_length());
  if (!(l > 0)) return {};
  return power(r * (1 / l), symmetry);
}

/// Per vertex: its direction's N-th power in its frame (zero if undirected).
template <class ConcurrencyTag>
std::vector<Planar> field_powers(const Direction_field& field) {
  std::vector<Planar> z(field.size());
  for_each_index<ConcurrencyTag>(field.size(), [&](std::size_t v) {
    const auto u = Neighborhood_graph::Vertex(v);
    if (field.is_directed(u)) z[v] = power(Frame(field.normal(u)).coordinates(field.direction(u)), field.symmetry());
  });
  return z;
}

/// Sets v's direction from an N-th power, unless v is constrained or the value vanishes (v keeps its own).
inline void set_from_power(Direction_field& field, Neighborhood_graph::Vertex v, const Planar& z) {
  if (field.is_constrained(v) || !(z.squared_length() > 1e-30)) return;
  field.directions()[v] = Frame(field.normal(v)).vector(unit_root(z, field.symmetry()));
}

/// Sets the unconstrained vertices' directions from N-th powers (those with a vanishing value keep theirs).
template <class ConcurrencyTag>
void set_from_powers(Direction_field& field, const std::vector<Planar>& z) {
  for_each_index<ConcurrencyTag>(field.size(), [&](std::size_t v) { set_from_power(field, Neighborhood_graph::Vertex(v), z[v]); });
}

/// Sets the fine level's directions from the coarse level's N-th powers (see the file comment); a vertex
/// where no chosen neighbor counts keeps its direction. (Only the fine normals are read, so each vertex can be
/// set at once.)
template <class ConcurrencyTag>
void prolong(const Neighborhood_graph& fine_graph, Direction_field& fine_field, const Edge_weights& fine_weights,
             const Coarse_level& coarse, const std::vector<Planar>& coarse_values) {
  using Vertex = Neighborhood_graph::Vertex;
  const int N = fine_field.symmetry();
  for_each_index<ConcurrencyTag>(fine_graph.number_of_vertices(), [&](std::size_t i) {
    const auto v = Vertex(i);
    if (coarse.coarse_of[v] != not_chosen) {
      set_from_power(fine_field, v, coarse_values[coarse.coarse_of[v]]);
      return;
    }
    const Frame frame(fine_field.normal(v));
    Planar sum;
    double sw = 0;
    std::size_t e = fine_graph.first_edge(v);
    for (const Vertex w : fine_graph.neighbors(v)) {
      const double weight = fine_weights.weight[e++];
      if (weight == 0 || coarse.coarse_of[w] == not_chosen) continue;
      const Planar r = transport_rotation(frame, fine_field.normal(w), N);
      sum += complex_product(r, coarse_values[coarse.coarse_of[w]]) * weight;
      sw += weight;
    }
    if (sw > 0) set_from_power(fine_field, v, sum * (1 / sw));
  });
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_FIELD_HIERARCHY_H
