// Internal: what texture synthesis knows of the points' neighborhoods: the visiting order with its seed
// patches, the grids' axes (the field combed along that order), and each vertex's grid of cells, the
// neighbor closest to each cell's center once flattened onto the tangent plane.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_TEXTURE_GRIDS_H
#define DIRFIELD_INTERNAL_TEXTURE_GRIDS_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/Cell_grid.h>
#include <dirfield/internal/Point_tree.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/internal/tangent.h>
#include <dirfield/propagate_directions.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace dirfield {
namespace internal {

/// No vertex: an empty cell.
constexpr std::uint32_t no_cell = std::numeric_limits<std::uint32_t>::max();

/// The visiting order: by shortest-path distance from a seed patch in each connected component: the
/// vertices within `patch_radius` of one random vertex (its center).
struct Texture_order {
  std::vector<Neighborhood_graph::Vertex> order;
  std::vector<std::uint32_t> rank;          ///< position of each vertex in `order`
  std::vector<std::uint32_t> patch_center;  ///< per vertex: the center of its seed patch, or no_cell
  std::size_t seeds = 0;
};

inline Texture_order texture_order(const Neighborhood_graph& graph, const Point_tree& tree, double patch_radius,
                                   std::uint64_t seed) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  const Graph_components components = graph.connected_components();
  std::vector<std::vector<Vertex>> members(components.count());
  {
    std::vector<std::uint32_t> dense(n, no_cell);  // components are numbered by their first vertex
    std::uint32_t next = 0;
    for (Vertex v = 0; v != n; ++v) {
      const std::uint32_t c = components.component_of[v];
      if (dense[c] == no_cell) dense[c] = next++;
      members[dense[c]].push_back(v);
    }
  }
  Texture_order out;
  out.seeds = members.size();
  out.patch_center.assign(n, no_cell);
  std::mt19937_64 random(seed);
  std::vector<std::uint8_t> is_seed(n, 0);
  std::vector<std::uint32_t> found;
  for (const auto& m : members) {
    const Vertex center = m[random() % m.size()];
    found.clear();
    tree.points_in_ball(graph.point(center), patch_radius, found);
    found.push_back(center);
    for (const std::uint32_t q : found)
      if (components.component_of[q] == components.component_of[center] &&
          CGAL::squared_distance(graph.point(q), graph.point(center)) <= patch_radius * patch_radius)
        is_seed[q] = 1, out.patch_center[q] = center;
  }
  const auto dist = seed_distances(graph, is_seed);
  out.order.resize(n);
  for (Vertex v = 0; v != n; ++v) out.order[v] = v;
  // The centers first, then the rest of the patches, then the others by distance.
  const auto key = [&](Vertex v) { return out.patch_center[v] == v ? -1. : dist[v]; };
  std::sort(out.order.begin(), out.order.end(), [&](Vertex a, Vertex b) { return key(a) != key(b) ? key(a) < key(b) : a < b; });
  out.rank.resize(n);
  for (std::size_t k = 0; k != n; ++k) out.rank[out.order[k]] = std::uint32_t(k);
  return out;
}

/// The grids' x axes: the field's direction `which` of its N, combed along the order (each vertex takes,
/// of its N directions, the one closest to its earlier neighbors' choices). Returns the number of
/// undirected vertices (they take their earlier neighbors' axis, or any tangent direction).
inline std::size_t texture_axes(const Neighborhood_graph& graph, const Direction_field& field, const Texture_order& order,
                                int which, Vector_array& axis) {
  const std::size_t n = graph.number_of_vertices();
  axis.assign(n, Vector(0, 0, 0));
  std::size_t undirected = 0;
  for (const auto v : order.order) {
    const Vector& normal = field.normal(v);
    Vector reference(0, 0, 0);
    for (const auto w : graph.neighbors(v))
      if (order.rank[w] < order.rank[v] && field.normal(w) * normal > -0.9)
        reference = reference + transport(axis[w], field.normal(w), normal);
    if (field.is_directed(v)) {
      const auto directions = field.all_directions(v);
      Vector best = directions.front();
      for (const Vector& d : directions)
        if (d * reference > best * reference) best = d;
      axis[v] = best;
    } else {
      ++undirected;
      const Vector t = tangent_unit(reference, normal);
      axis[v] = t != CGAL::NULL_VECTOR ? t : Frame(normal).e1;
    }
  }
  // The chosen one of the N: a rotation by which * 2 pi / N, the same for all.
  const double angle = 2 * M_PI * which / field.symmetry();
  if (which != 0)
    for (std::size_t v = 0; v != n; ++v) {
      const Vector side = CGAL::cross_product(field.normal(Neighborhood_graph::Vertex(v)), axis[v]);
      axis[v] = axis[v] * std::cos(angle) + side * std::sin(angle);
    }
  return undirected;
}

/// Points flattened onto the tangent plane at p (its normal and the grid's x axis): the direction to q
/// projected onto the plane and scaled to the true distance, in spacings.
struct Flattening {
  Point p;
  Vector normal, axis, side;  // side = normal x axis, the grid's y axis
  double spacing;

  Flattening(const Point& p, const Vector& normal, const Vector& axis, double spacing)
      : p(p), normal(normal), axis(axis), side(CGAL::cross_product(normal, axis)), spacing(spacing) {}

  /// False where q lies straight above or below p.
  bool operator()(const Point& q, Planar& out) const {
    const Vector offset = q - p, tangent = project(offset, normal);
    const double tangent_length = std::sqrt(tangent.squared_length());
    if (!(tangent_length > 1e-12 * spacing)) return false;
    const double scale = std::sqrt(offset.squared_length()) / (tangent_length * spacing);
    out = {tangent * axis * scale, tangent * side * scale};
    return true;
  }
};

/// Per vertex, N * N cells (row j + r, column i + r; r = (N - 1) / 2): the neighbor (with a normal on the
/// same side) whose flattened position is closest to the cell within 2 spacings, or `no_cell` (and at the
/// center).
struct Texture_grids {
  int size = 0;
  std::vector<std::uint32_t> cells;
  const std::uint32_t* of(std::size_t v) const { return cells.data() + v * std::size_t(size * size); }
};

template <class ConcurrencyTag>
Texture_grids texture_grids(const Neighborhood_graph& graph, const Point_tree& tree, const Direction_field& field,
                            const Vector_array& axis, int size, double spacing) {
  const std::size_t n = graph.number_of_vertices(), cells = std::size_t(size * size);
  const int r = size / 2;
  Texture_grids grids;
  grids.size = size;
  grids.cells.assign(n * cells, no_cell);
  const double reach = spacing * (r * std::sqrt(2.) + 2);
  // The flattened neighbors are put in buckets by their rounded position; a cell then looks at the
  // buckets around it, ring by ring, until no farther ring can hold a closer point.
  const int reach_cells = r + 2, buckets = 2 * reach_cells + 1;
  struct Flat {
    std::uint32_t vertex;
    double x, y;
  };
  std::optional<Cell_grid> cell_grid;  // faster than the kd-tree for these searches of one radius
  if (Cell_grid::usable(graph.points(), reach)) cell_grid.emplace(graph.points(), reach);
  for_each_block<ConcurrencyTag>(n, 256, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<std::uint32_t> found;
    Cell_grid::Runs runs;
    std::vector<int> bucket_of, start(std::size_t(buckets * buckets + 1));
    std::vector<Flat> flat, sorted;
    for (std::size_t v = begin; v != end; ++v) {
      const Point& p = graph.point(Neighborhood_graph::Vertex(v));
      const Vector& normal = field.normal(Neighborhood_graph::Vertex(v));
      found.clear();
      if (cell_grid)
        cell_grid->points_in_ball(p, reach, runs, found);
      else
        tree.points_in_ball(p, reach, found);
      // Without branches (about a tenth of the ball lies outside the buckets, in no predictable order): each
      // point is written, and kept by advancing the count.
      flat.resize(found.size());
      bucket_of.resize(found.size());
      std::size_t kept = 0;
      const Flattening flatten(p, normal, axis[v], spacing);
      for (const std::uint32_t q : found) {
        Planar f{0, 0};
        const bool flat_ok = flatten(graph.point(q), f);
        // Rounded to the nearest bucket (std::lround and std::floor are library calls without SSE4.1; any
        // rounding within 0.5 will do).
        const auto floor_of = [](double t) { const long i = long(t); return i - long(t < double(i)); };
        const long bi = floor_of(f.x + 0.5) + reach_cells, bj = floor_of(f.y + 0.5) + reach_cells;
        flat[kept] = {q, f.x, f.y};
        bucket_of[kept] = int(bj * buckets + bi);
        // Points facing away (the other side of a thin part, an ear) are not this side's neighbors.
        kept += flat_ok & (q != v) & (field.normal(q) * normal > 0) & (bi >= 0) & (bj >= 0) & (bi < buckets) & (bj < buckets);
      }
      flat.resize(kept);
      bucket_of.resize(kept);
      std::fill(start.begin(), start.end(), 0);
      for (const int b : bucket_of) ++start[std::size_t(b + 1)];
      for (std::size_t b = 1; b != start.size(); ++b) start[b] += start[b - 1];
      sorted.resize(flat.size());
      {
        std::vector<int> next(start.begin(), start.end() - 1);
        for (std::size_t k = 0; k != flat.size(); ++k) sorted[std::size_t(next[std::size_t(bucket_of[k])]++)] = flat[k];
      }
      std::uint32_t* grid = grids.cells.data() + v * cells;
      for (int j = -r; j <= r; ++j)
        for (int i = -r; i <= r; ++i) {
          if (i == 0 && j == 0) continue;
          double best = 4;  // squared, in spacings: within 2
          std::uint32_t who = no_cell;
          for (int ring = 0; ring <= 2; ++ring) {
            if (ring > 0 && who != no_cell && best <= (ring - 0.5) * (ring - 0.5)) break;  // the ring is farther
            for (int bj = j - ring; bj <= j + ring; ++bj)
              for (int bi = i - ring; bi <= i + ring; ++bi) {
                if (std::max(std::abs(bi - i), std::abs(bj - j)) != ring) continue;
                const int b = (bj + reach_cells) * buckets + bi + reach_cells;
                for (int k = start[std::size_t(b)]; k != start[std::size_t(b) + 1]; ++k) {
                  const Flat& f = sorted[std::size_t(k)];
                  const double d2 = (f.x - i) * (f.x - i) + (f.y - j) * (f.y - j);
                  if (d2 < best || (d2 == best && f.vertex < who)) best = d2, who = f.vertex;
                }
              }
          }
          grid[(j + r) * size + i + r] = who;
        }
    }
  });
  return grids;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_TEXTURE_GRIDS_H
