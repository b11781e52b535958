// Internal: what texture synthesis knows of the points' neighborhoods: the visiting order with its seed
// patches, the grids' axes (the field combed along that order), each vertex's grid of cells, the
// neighbor closest to each cell's center once flattened onto the tangent plane, and from the order and
// the grids the first pass's levels (which vertices can choose at once).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_TEXTURE_GRIDS_H
#define DIRFIELD_INTERNAL_TEXTURE_GRIDS_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/search/Cell_grid.h>
#include <dirfield/internal/search/Point_tree.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/internal/fitting/tangent.h>
#include <dirfield/propagate_directions.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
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

/// One thread's builder of grids: flattens a vertex's candidate neighbors (as `Flattening` does, in float
/// and in vector operations), puts them in buckets by their rounded position, and gives each cell the
/// closest; in float what `Flattening` computes in double, point by point.
class Grid_builder {
 public:
  explicit Grid_builder(int size)
      : size_(size), r_(size / 2), reach_cells_(r_ + 2), buckets_(2 * reach_cells_ + 1), start_(std::size_t(buckets_ * buckets_ + 2)) {
    for (int j = -r_; j <= r_; ++j)
      for (int i = -r_; i <= r_; ++i) cell_distance_.push_back(std::sqrt(double(i * i + j * j)));
  }

  /// The grid of vertex v at p (its normal, its grid's x axis) from `candidates`, which must hold every
  /// vertex within `reach` spacings of p; false (the grid not final) where a cell's closest neighbor might
  /// lie beyond: a cell within 2 spacings of no candidate, or whose closest is farther than reach minus the
  /// cell's distance from p.
  bool build(const Neighborhood_graph& graph, const Direction_field& field, Neighborhood_graph::Vertex v, const Vector& axis,
             double spacing, const std::vector<std::uint32_t>& candidates, double reach, std::uint32_t* grid) {
    flatten(graph, field, v, axis, spacing, candidates);
    sort_into_buckets(candidates);
    bool final = true;
    for (int j = -r_; j <= r_; ++j)
      for (int i = -r_; i <= r_; ++i) {
        if (i == 0 && j == 0) continue;
        float best = 4;  // squared, in spacings: within 2
        grid[(j + r_) * size_ + i + r_] = closest(i, j, best);
        // Every vertex beyond the reach lies farther than reach - |(i, j)| from the cell (the flattened
        // distance from p is the true one), with a margin for rounding.
        const double margin = reach - cell_distance_[std::size_t((j + r_) * size_ + i + r_)];
        final = final && margin > 0 && double(best) < margin * margin * (1 - 1e-5);
      }
    return final;
  }

 private:
  struct Flat {
    std::uint32_t vertex;
    float x, y;
  };

  void flatten(const Neighborhood_graph& graph, const Direction_field& field, Neighborhood_graph::Vertex v, const Vector& axis,
               double spacing, const std::vector<std::uint32_t>& candidates) {
    const Point& p = graph.point(v);
    const Vector& normal = field.normal(v);
    const Vector side = CGAL::cross_product(normal, axis);
    const auto m = Eigen::Index(candidates.size());
    for (auto* a : {&ox_, &oy_, &oz_}) a->resize(m);
    keep_.resize(m);
    const double inverse = 1 / spacing;
    for (Eigen::Index k = 0; k != m; ++k) {
      const std::uint32_t q = candidates[std::size_t(k)];
      const Vector o = (graph.point(q) - p) * inverse;
      ox_[k] = float(o.x()), oy_[k] = float(o.y()), oz_[k] = float(o.z());
      // Points facing away (the other side of a thin part, an ear) are not this side's neighbors.
      keep_[k] = q != v && field.normal(q) * normal > 0;
    }
    // In Eigen's vector operations (a loop with std::sqrt does not vectorize where sqrt may set errno). A
    // point straight above p (no tangent part) gets an infinite or NaN position and fails the bucket test.
    const auto dot = [&](const Vector& d) { return ox_ * float(d.x()) + oy_ * float(d.y()) + oz_ * float(d.z()); };
    length2_ = ox_.square() + oy_.square() + oz_.square();
    scale_ = (length2_ / (length2_ - dot(normal).square())).sqrt();  // true distance / tangent length
    x_ = dot(axis) * scale_;
    y_ = dot(side) * scale_;
    const float shift = float(reach_cells_) + 0.5f, limit = float(buckets_);  // bucket coordinates (truncated: >= 0)
    keep_ = keep_ && (x_ + shift >= 0.f) && (y_ + shift >= 0.f) && (x_ + shift < limit) && (y_ + shift < limit);
    // The points not kept go to an extra bucket after the others, which no cell looks at (their positions,
    // maybe NaN, replaced before the cast to int).
    bucket_ = keep_.select(keep_.select(y_ + shift, 0.f).cast<std::int32_t>() * buckets_ + keep_.select(x_ + shift, 0.f).cast<std::int32_t>(),
                           buckets_ * buckets_);
  }

  // A counting sort of the kept points by bucket: bucket b's points are sorted_[start_[b], start_[b + 1]).
  void sort_into_buckets(const std::vector<std::uint32_t>& candidates) {
    std::fill(start_.begin(), start_.end(), 0);
    for (Eigen::Index k = 0; k != bucket_.size(); ++k) ++start_[std::size_t(bucket_[k] + 1)];
    for (std::size_t b = 1; b != start_.size(); ++b) start_[b] += start_[b - 1];
    sorted_.resize(std::size_t(start_.back()));
    next_.assign(start_.begin(), start_.end() - 1);
    for (Eigen::Index k = 0; k != bucket_.size(); ++k)
      sorted_[std::size_t(next_[std::size_t(bucket_[k])]++)] = {candidates[std::size_t(k)], x_[k], y_[k]};
  }

  // The closest kept point to cell (i, j) with squared distance below `best` (ties: the lower vertex), or
  // no_cell: the buckets ring by ring around the cell's own, until no farther ring can hold a closer one.
  // Each ring scans the square of buckets it closes, one run of the sorted points per row (the inner
  // rings again: the least key stays the least).
  std::uint32_t closest(int i, int j, float& best) const {
    // (squared distance, vertex) as one key: nonnegative floats order as their bits, so the least key is
    // the closest point, ties to the lower vertex.
    const auto key = [](float d2, std::uint32_t vertex) {
      std::uint32_t bits;
      std::memcpy(&bits, &d2, sizeof bits);
      return std::uint64_t(bits) << 32 | vertex;
    };
    std::uint64_t least = key(best, no_cell);
    for (int ring = 0; ring <= 2; ++ring) {
      if (ring > 0 && std::uint32_t(least) != no_cell && best <= (ring - 0.5f) * (ring - 0.5f)) break;
      for (int bj = j - ring; bj <= j + ring; ++bj) {
        const int row = (bj + reach_cells_) * buckets_ + reach_cells_;
        for (int k = start_[std::size_t(row + i - ring)], end = start_[std::size_t(row + i + ring + 1)]; k != end; ++k) {
          const Flat& f = sorted_[std::size_t(k)];
          least = std::min(least, key((f.x - float(i)) * (f.x - float(i)) + (f.y - float(j)) * (f.y - float(j)), f.vertex));
        }
      }
      const std::uint32_t bits = std::uint32_t(least >> 32);
      std::memcpy(&best, &bits, sizeof best);
    }
    return std::uint32_t(least);
  }

  int size_, r_, reach_cells_, buckets_;
  Eigen::ArrayXf ox_, oy_, oz_, length2_, scale_, x_, y_;  // per candidate (offsets in spacings)
  Eigen::Array<bool, Eigen::Dynamic, 1> keep_;
  Eigen::Array<std::int32_t, Eigen::Dynamic, 1> bucket_;
  std::vector<std::int32_t> start_, next_;
  std::vector<double> cell_distance_;  // per cell: its distance from the grid's center, in spacings
  std::vector<Flat> sorted_;
};

template <class ConcurrencyTag>
Texture_grids texture_grids(const Neighborhood_graph& graph, const Point_tree& tree, const Direction_field& field,
                            const Vector_array& axis, int size, double spacing) {
  const std::size_t n = graph.number_of_vertices(), cells = std::size_t(size * size);
  const int r = size / 2;
  Texture_grids grids;
  grids.size = size;
  grids.cells.assign(n * cells, no_cell);
  // In spacings: every vertex within 2 of a cell (`full`), or within 1 (`first`, tried first: it flattens
  // fewer points, and a cell's closest is nearly always within 1; grids near holes in the sampling need the
  // full reach).
  const double full = r * std::sqrt(2.) + 2, first = full - 1;
  std::optional<Cell_grid> first_cells, full_cells;  // faster than the kd-tree for these searches of one radius
  if (Cell_grid::usable(graph.points(), first * spacing))  // then also at the full reach
    first_cells.emplace(graph.points(), first * spacing), full_cells.emplace(graph.points(), full * spacing);
  for_each_block<ConcurrencyTag>(n, 256, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<std::uint32_t> found;
    Cell_grid::Runs first_runs, full_runs;
    Grid_builder builder(size);
    for (std::size_t v = begin; v != end; ++v) {
      const auto vertex = Neighborhood_graph::Vertex(v);
      const Point& p = graph.point(vertex);
      std::uint32_t* grid = grids.cells.data() + v * cells;
      found.clear();
      if (first_cells) {
        first_cells->points_in_ball(p, first * spacing, first_runs, found);
        if (builder.build(graph, field, vertex, axis[v], spacing, found, first, grid)) continue;
        found.clear();
        full_cells->points_in_ball(p, full * spacing, full_runs, found);
      } else {
        tree.points_in_ball(p, full * spacing, found);
      }
      builder.build(graph, field, vertex, axis[v], spacing, found, full, grid);
    }
  });
  return grids;
}

/// The first pass's levels: a vertex's level is one more than the highest among the vertices it sees
/// (its cells' vertices that come before it in the order; a seed patch's vertices see its center, the
/// center none). A level's vertices see only lower levels: they choose in parallel, each seeing what the
/// order alone would show it. Level l is vertices[start[l], start[l + 1]), in the order.
struct Texture_levels {
  std::vector<std::uint32_t> vertices;
  std::vector<std::size_t> start;
};

/// Whether the first pass shows vertex v the vertex `cell` of one of its cells: one that is there and comes
/// before v in the order.
inline bool sees(const Texture_order& order, std::uint32_t v, std::uint32_t cell) {
  return cell != no_cell && order.rank[cell] < order.rank[v];
}

inline Texture_levels texture_levels(const Texture_order& order, const Texture_grids& grids) {
  const std::size_t n = order.order.size(), cells = std::size_t(grids.size * grids.size);
  std::vector<std::uint32_t> level(n, 0);
  std::uint32_t top = 0;
  for (const auto v : order.order) {
    std::uint32_t l = 0;
    if (order.patch_center[v] != no_cell) {
      l = order.patch_center[v] == v ? 0 : 1;
    } else {
      const std::uint32_t* grid = grids.of(v);
      for (std::size_t c = 0; c != cells; ++c)
        if (sees(order, std::uint32_t(v), grid[c])) l = std::max(l, level[grid[c]] + 1);
    }
    level[v] = l, top = std::max(top, l);
  }
  Texture_levels out;
  out.start.assign(std::size_t(top) + 2, 0);
  for (const std::uint32_t l : level) ++out.start[l + 1];
  for (std::size_t l = 1; l != out.start.size(); ++l) out.start[l] += out.start[l - 1];
  out.vertices.resize(n);
  std::vector<std::size_t> next(out.start.begin(), out.start.end() - 1);
  for (const auto v : order.order) out.vertices[next[level[v]]++] = std::uint32_t(v);
  return out;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_TEXTURE_GRIDS_H
