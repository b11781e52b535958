// Internal: the cotangent Laplacian of a point cloud, from its points' umbrellas (the Delaunay triangulation of
// each point's neighbors projected onto its tangent plane, internal/surface/local_triangulation.h). An edge takes the
// smaller of its two ends' weights, clamped at 0: every weight is nonnegative, so the discrete maximum
// principle holds (a harmonic function has no interior extremum). Where a sampling gap brings an umbrella to
// the edge of its neighborhood, one end can see a sliver triangle the other does not; the mean of the two
// would let such an edge dominate its row and leave a bump in the solution, the smaller does not. Where the
// smaller would cut the cloud apart, the mean joins the pieces (see `umbrella_weights`).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_UMBRELLA_LAPLACIAN_H
#define DIRFIELD_INTERNAL_UMBRELLA_LAPLACIAN_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/surface/local_triangulation.h>
#include <dirfield/internal/parallel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace dirfield {
namespace internal {

/// The components of the graph's edges of positive weight (CSR order, symmetric): a label per vertex, in
/// 0, 1, ..., numbered by their first vertex.
template <class ConcurrencyTag>
std::vector<std::uint32_t> positive_components(const Neighborhood_graph& graph, const Large_vector<double>& weight) {
  const auto positive = [&](Neighborhood_graph::Vertex, Neighborhood_graph::Vertex, std::size_t e) { return weight[e] > 0; };
  std::vector<std::uint32_t> label;
  std::vector<std::size_t> size;
  components_over<ConcurrencyTag>(graph, positive, label, size);
  return label;
}

/// The position of w in v's neighbor list (the lists are sorted). \pre w is a neighbor of v
inline std::size_t neighbor_position(const Neighborhood_graph& graph, Neighborhood_graph::Vertex v, Neighborhood_graph::Vertex w) {
  const auto list = graph.neighbors(v);
  return std::size_t(std::lower_bound(list.begin(), list.end(), w) - list.begin());
}

/// The largest cotangent an umbrella angle contributes (that of about half a degree).
constexpr double maximum_cotangent = 100;

/// A point's share of the surface's area: a third of its umbrella's area.
inline double umbrella_area(const std::vector<Umbrella_triangle>& umbrella) {
  double area = 0;
  for (const Umbrella_triangle& t : umbrella) area += std::abs(t.pa.x * t.pb.y - t.pa.y * t.pb.x) / 6;
  return area;
}

/// Every point's umbrella, kept by `umbrella_weights` for a second use (the potential's piecewise-linear
/// gradient) instead of a second triangulation: each triangle (v, a, b) as the positions of a and b in v's
/// neighbor list. `umbrella` recomputes their tangent-frame coordinates by the builder's arithmetic, to the
/// same values.
class Umbrella_store {
 public:
  using Vertex = Neighborhood_graph::Vertex;

  /// Whether v's umbrella is kept (its neighbor list is short enough for the positions).
  bool kept(Vertex v) const { return !first_.empty() && kept_[v] != 0; }

  /// v's umbrella, as `Umbrella_builder::build` gave it, into `out`. \pre `kept(v)`
  void umbrella(const Neighborhood_graph& graph, const Frame& frame, Vertex v, std::vector<Umbrella_triangle>& out) const {
    out.clear();
    const auto list = graph.neighbors(v);
    for (std::uint32_t k = first_[v]; k != first_[v + 1]; ++k) {
      const Vertex a = list[corners_[k][0]], b = list[corners_[k][1]];
      out.push_back({a, b, frame.coordinates(graph.point(a) - graph.point(v)), frame.coordinates(graph.point(b) - graph.point(v))});
    }
  }

  /// Keeps the umbrellas recorded by blocks of consecutive vertices (`Recorder`s, in vertex order).
  struct Recorder {
    std::vector<std::uint32_t> count;                   // per vertex of the block; 0xFFFFFFFF: not kept
    std::vector<std::array<std::uint16_t, 2>> corners;  // the block's triangles, in vertex order
    void add(const Neighborhood_graph& graph, Vertex v, const std::vector<Umbrella_triangle>& umbrella) {
      const std::size_t before = corners.size();
      for (const Umbrella_triangle& t : umbrella) {
        const std::size_t a = neighbor_position(graph, v, t.a), b = neighbor_position(graph, v, t.b);
        if (a > 0xFFFF || b > 0xFFFF) {
          corners.resize(before);
          count.push_back(0xFFFFFFFF);
          return;
        }
        corners.push_back({std::uint16_t(a), std::uint16_t(b)});
      }
      count.push_back(std::uint32_t(corners.size() - before));
    }
  };
  void assign(std::size_t n, const std::vector<Recorder>& blocks) {
    std::size_t total = 0;
    for (const Recorder& r : blocks) total += r.corners.size();
    if (total >= 0xFFFFFFFF) return;  // (not kept: the gradient builds its umbrellas again)
    first_.assign(n + 1, 0);
    kept_.assign(n, 1);
    corners_.reserve(total);
    std::size_t v = 0;
    for (const Recorder& r : blocks) {
      corners_.insert(corners_.end(), r.corners.begin(), r.corners.end());
      for (const std::uint32_t c : r.count) {
        kept_[v] = c != 0xFFFFFFFF;
        first_[v + 1] = first_[v] + (kept_[v] ? c : 0);
        ++v;
      }
    }
  }

 private:
  Large_vector<std::uint32_t> first_;
  Large_vector<std::array<std::uint16_t, 2>> corners_;
  std::vector<std::uint8_t> kept_;
};

/// The symmetric cotangent weights of the graph's edges (CSR order), from the points' umbrellas: the smaller of
/// the two ends' weights (their mean between pieces the smaller would cut apart), clamped at 0. With `area`,
/// also each point's `umbrella_area`, and with `store` the umbrellas themselves (the same umbrellas, built
/// once).
template <class ConcurrencyTag>
Large_vector<double> umbrella_weights(const Neighborhood_graph& graph, const Direction_field& field, double min_cos,
                                      std::size_t& open_umbrellas, std::vector<double>* area = nullptr,
                                      Umbrella_store* store = nullptr) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  // Per edge: first the weight in its first end's umbrella, then, in place, the symmetric weight.
  Large_vector<double> weight(graph.number_of_edges(), 0.);
  std::vector<std::uint8_t> open(n, 0);
  if (area) area->assign(n, 0.);
  auto edge = [&](Vertex v, Vertex w) { return graph.first_edge(v) + neighbor_position(graph, v, w); };
  std::vector<Umbrella_store::Recorder> recorders(store ? (n + 1023) / 1024 : 0);
  for_each_block<ConcurrencyTag>(n, 1024, [&](std::size_t block, std::size_t begin, std::size_t end) {
    Umbrella_builder builder(min_cos);
    for (std::size_t i = begin; i != end; ++i) {
      const auto v = Vertex(i);
      bool closed;
      const std::vector<Umbrella_triangle>& umbrella = builder.build(graph, field, v, closed);
      if (area) (*area)[v] = umbrella_area(umbrella);
      if (store) recorders[block].add(graph, v, umbrella);
      for (const Umbrella_triangle& t : umbrella) {
        const Planar origin{0, 0};
        // Capped: an angle under half a degree comes from collinear samples (a ring, a straight crease),
        // and its cotangent would swamp the row and the factorization's precision.
        weight[edge(v, t.a)] += 0.5 * std::min(cotangent(origin, t.pa, t.pb), maximum_cotangent);  // angle at b
        weight[edge(v, t.b)] += 0.5 * std::min(cotangent(origin, t.pb, t.pa), maximum_cotangent);  // angle at a
      }
      open[v] = !closed;
    }
  });
  open_umbrellas = std::size_t(std::count(open.begin(), open.end(), std::uint8_t(1)));
  if (store) store->assign(n, recorders);
  recorders = {};
  // In place, each edge once from its smaller end: the smaller of its two umbrella weights (never
  // negative). An edge whose smaller weight is nothing but whose mean is positive is kept aside with that
  // mean, per block in order, for the bridging below.
  struct Bridge {
    Vertex v, w;
    double mean;
  };
  std::vector<std::vector<Bridge>> bridges((n + 1023) / 1024);
  for_each_block<ConcurrencyTag>(n, 1024, [&](std::size_t b, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) {
      const auto v = Vertex(i);
      std::size_t e = graph.first_edge(v);
      for (const auto w : graph.neighbors(v)) {
        if (w > v) {
          const std::size_t back = edge(w, v);
          const double smaller = std::max(0., std::min(weight[e], weight[back]));
          const double mean = 0.5 * (weight[e] + weight[back]);
          if (smaller == 0 && mean > 0) bridges[b].push_back({v, w, mean});
          weight[e] = weight[back] = smaller;
        }
        ++e;
      }
    }
  });
  // Where the sampling's density jumps, the points on one side may see none of the other's in their
  // umbrellas, and the smaller weights would cut a cluster off the rest (or a point that almost coincides
  // with another off everything). Every edge between two such pieces takes the mean of its two ends'
  // weights instead, so the Laplacian is as connected as the umbrellas are.
  const std::vector<std::uint32_t> piece = positive_components<ConcurrencyTag>(graph, weight);
  for (const std::vector<Bridge>& block : bridges)
    for (const Bridge& bridge : block)
      if (piece[bridge.v] != piece[bridge.w])
        weight[edge(bridge.v, bridge.w)] = weight[edge(bridge.w, bridge.v)] = bridge.mean;
  // A piece still apart (no umbrella around it has positive weight toward it: points on a crease sampled
  // by rings, duplicates) joins its neighbors whose normals agree by a fixed weight, small against the
  // cotangent weights of a regular umbrella (about 0.5 to 1).
  if (n == 0) return weight;
  const std::vector<std::uint32_t> still = positive_components<ConcurrencyTag>(graph, weight);
  std::vector<std::size_t> piece_size(n, 0);
  for (const auto p : still) ++piece_size[p];
  const std::size_t largest = *std::max_element(piece_size.begin(), piece_size.end());
  for (Vertex v = 0; v != n; ++v) {
    std::size_t e = graph.first_edge(v);
    for (const auto w : graph.neighbors(v)) {
      if (still[v] != still[w] && (piece_size[still[v]] < largest || piece_size[still[w]] < largest) &&
          field.normal(v) * field.normal(w) >= min_cos)
        weight[e] = weight[edge(w, v)] = 0.1;
      ++e;
    }
  }
  return weight;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_UMBRELLA_LAPLACIAN_H
