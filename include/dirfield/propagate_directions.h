// dirfield: the wavefront, the paper's first pass ("Calculating initial directions").
//
// `propagate_directions(graph, field, np)` gives every undirected vertex a direction, in order of its
// distance from the initially directed ones, so that the field grows at constant speed from all seeds:
//  - the sets of the paper: I (directed), B (the border, in a Boost.Graph `d_ary_heap_indirect`, with
//    decrease-key when a shorter path appears) and O;
//  - the border vertex that the front reaches first is taken: by Eq. 1's graph distance as in the paper
//    (`Wavefront_order::graph_distance`), or, by default, by an arrival time that follows the geodesic
//    distance more closely (`Wavefront_order::geodesic`, see its documentation);
//  - it gets the estimate of its directed neighbors (Eq. 2, or the first-order fit: see
//    direction_estimate.h), over neighbors whose normals agree;
//  - a vertex whose estimate vanishes is deferred, and taken again as soon as one more of its neighbors is
//    directed. A vertex that is never resolved gets, at the end, the direction of its nearest directed
//    neighbor projected onto its tangent plane (or its frame's first axis): the result counts these fallbacks.
// In the geodesic order every arrival time is known before the front moves, so the order of conquest is
// fixed in advance; the front then goes by levels of that order (internal/field/wavefront_levels.h: no two
// vertices of a level are neighbors), each level's estimates in parallel, from the same neighbors as one by
// one. The graph-distance order keeps the heap: its keys settle as the front moves.
// The result gives every vertex its dist, the shortest-path distance through the graph from the nearest
// initially directed vertex (Eq. 1, exactly Dijkstra's), and the order in which it was directed (seeds first).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PROPAGATE_DIRECTIONS_H
#define DIRFIELD_PROPAGATE_DIRECTIONS_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/field/Edge_weights.h>
#include <dirfield/internal/field/wavefront_levels.h>
#include <dirfield/internal/fitting/Planar_fit.h>
#include <dirfield/internal/field/direction_estimate.h>
#include <dirfield/parameters.h>

#include <boost/graph/detail/d_ary_heap.hpp>
#include <boost/property_map/property_map.hpp>

#include <functional>
#include <limits>
#include <vector>

namespace dirfield {

/// What `propagate_directions` (the wavefront) did, with every vertex's distance and order of conquest.
struct Propagation_result {
  std::size_t seeds = 0;      ///< vertices directed before the wavefront
  std::size_t resolved = 0;   ///< vertices the wavefront directed by their neighbors
  std::size_t deferrals = 0;  ///< times a vertex's estimate vanished and it was put back
  std::size_t fallbacks = 0;  ///< vertices never resolved, given their nearest neighbor's direction
  bool cancelled = false;     ///< the callback asked to stop (the remaining vertices got fallbacks)
  Large_vector<double> dist;  ///< per vertex: Eq. 1's distance to the nearest seed
  Index_array order;          ///< per vertex: when it was directed, 0 for the first seed
};

/// The order in which the wavefront takes border points (named parameter `wavefront_order`).
enum class Wavefront_order {
  /// By Eq. 1's distance smoothed by a local first-order fit: it follows the geodesic distance much more
  /// closely, so the front stays close to a geodesic circle and each point sees its directed neighbors evenly.
  /// The default.
  geodesic,
  /// By Eq. 1's graph distance, as in the paper. On random samples the shortest paths zigzag, the front is
  /// ragged, and each point sees its directed neighbors less evenly.
  graph_distance
};

namespace internal {

/// The heap's index of each vertex in 4 bytes. Boost's heap reads and writes std::size_t, with -1 for "not
/// in the heap"; that value comes back from the 32-bit slot as -1 too.
struct Heap_index_map {
  using key_type = std::uint32_t;
  using value_type = std::size_t;
  using reference = std::size_t;
  using category = boost::read_write_property_map_tag;
  std::uint32_t* index;  // per vertex; not owned

  friend std::size_t get(const Heap_index_map& m, std::uint32_t v) {
    const std::uint32_t i = m.index[v];
    return i == std::uint32_t(-1) ? std::size_t(-1) : i;
  }
  friend void put(const Heap_index_map& m, std::uint32_t v, std::size_t i) { m.index[v] = std::uint32_t(i); }
};

/// A min-heap of vertices by `key[v]`. Keys are doubles: it must compare them with std::less<double>, not
/// std::less<Vertex>: with the latter the heap orders by vertex index.
using Vertex_heap = boost::d_ary_heap_indirect<Neighborhood_graph::Vertex, 4, Heap_index_map,
                                               boost::iterator_property_map<Large_vector<double>::iterator,
                                                                            boost::identity_property_map>,
                                               std::less<double>>;
inline Vertex_heap make_vertex_heap(Large_vector<double>& key, Index_array& index_in_heap) {
  index_in_heap.assign(key.size(), std::uint32_t(-1));
  return Vertex_heap(boost::make_iterator_property_map(key.begin(), boost::identity_property_map()),
                     Heap_index_map{index_in_heap.data()});
}

/// The wavefront's seeds: 1 for every vertex that already has a direction.
inline std::vector<std::uint8_t> directed_vertices(const Direction_field& field) {
  std::vector<std::uint8_t> out(field.size(), 0);
  for (Neighborhood_graph::Vertex v = 0; v != out.size(); ++v) out[v] = field.is_directed(v) ? 1 : 0;
  return out;
}

/// Eq. 1: the shortest-path distance through the graph from the nearest seed (Dijkstra).
inline Large_vector<double> seed_distances(const Neighborhood_graph& graph, const std::vector<std::uint8_t>& is_seed) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  Large_vector<double> dist(n, std::numeric_limits<double>::infinity());
  Index_array index_in_heap;
  Vertex_heap heap = make_vertex_heap(dist, index_in_heap);
  for (Vertex v = 0; v != n; ++v)
    if (is_seed[v]) {
      dist[v] = 0;
      heap.push(v);
    }
  std::vector<std::uint8_t> done(n, 0);
  while (!heap.empty()) {
    const Vertex u = heap.top();
    heap.pop();
    done[u] = 1;
    for (const Vertex w : graph.neighbors(u)) {
      if (done[w]) continue;
      const double through_u = dist[u] + graph.edge_length(u, w);
      if (through_u < dist[w]) {
        dist[w] = through_u;
        heap.push_or_update(w);
      }
    }
  }
  return dist;
}

/// The shortest-path distances smoothed: at each vertex, a weighted first-order fit of its neighbors'
/// distances (seeds left out: the distance has a kink at their border) evaluated at the vertex. Shortest paths
/// through random samples zigzag, so Eq. 1's distance is noisy from one vertex to the next; the fit follows
/// the geodesic distance much more closely. Where the fit is not determined the distance is kept.
template <class ConcurrencyTag>
Large_vector<double> smoothed_distances(const Neighborhood_graph& graph, const Direction_field& field,
                                        const Edge_weights& weights, const Large_vector<double>& dist,
                                        const std::vector<std::uint8_t>& is_seed) {
  Large_vector<double> out(dist.begin(), dist.end());
  for_each_index<ConcurrencyTag>(graph.number_of_vertices(), [&](std::size_t i) {
    const auto u = Neighborhood_graph::Vertex(i);
    if (is_seed[u] || !std::isfinite(dist[u])) return;
    const Frame frame(field.normal(u));
    Planar_fit<1> fit;
    std::size_t e = graph.first_edge(u);
    for (const auto w : graph.neighbors(u)) {
      const double weight = weights.weight[e++];
      if (weight == 0 || is_seed[w] || !std::isfinite(dist[w])) continue;
      fit.add(weight, frame.coordinates(graph.point(w) - graph.point(u)), {dist[w]});
    }
    if (fit.count() < 3) return;
    bool determined;
    const Planar g = fit.gradient(0, determined);
    if (!determined) return;  // the neighbors lie close to a line
    const Planar m = fit.mean_position();
    out[u] = fit.mean_value()[0] - (g.x * m.x + g.y * m.y);
  });
  return out;
}

template <class NP>
Estimate_options wavefront_options(const Direction_field& field, const NP& np) {
  return {field.symmetry(), parameters::value_or(np, internal_np::transport_directions, true),
          parameters::value_or(np, internal_np::direction_estimator, Direction_estimator::linear_fit) ==
              Direction_estimator::linear_fit};
}

}  // namespace internal

/// The wavefront: gives every undirected vertex a direction from its directed neighbors, in the order in
/// which the front reaches it from the initially directed ones. A vertex whose estimate vanishes is deferred
/// until one more neighbor is directed; one never resolved gets its nearest directed neighbor's direction
/// (a fallback). With a parallel tag its preparation (weights, Dijkstra's distances and their smoothing)
/// runs in parallel, and in the geodesic order the front's levels too; the graph-distance order's front is
/// sequential.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam NamedParameters a sequence of named parameters
/// \param graph the graph \param field a field on `graph`, with its initial directions; the others are set
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{wavefront_order}
///     \cgalParamDescription{the order in which border vertices are taken: by Eq. 1's graph distance, or by
///       that distance smoothed by a local first-order fit, which follows the geodesic distance more closely}
///     \cgalParamType{`Wavefront_order`}
///     \cgalParamDefault{`Wavefront_order::geodesic`}
///   \cgalParamNEnd
///   \cgalParamNBegin{direction_estimator}
///     \cgalParamDescription{how a vertex's direction is computed from its directed neighbors: Eq. 2's
///       weighted average (`Direction_estimator::average`) or a weighted first-order fit evaluated at the
///       vertex (`Direction_estimator::linear_fit`), which removes the front's lag}
///     \cgalParamType{`Direction_estimator`}
///     \cgalParamDefault{`Direction_estimator::linear_fit`}
///   \cgalParamNEnd
///   \cgalParamNBegin{transport_directions}
///     \cgalParamDescription{how neighbors' directions are brought into the tangent plane: by the smallest
///       rotation between the normals (`true`) or by the paper's projection (`false`)}
///     \cgalParamType{`bool`}
///     \cgalParamDefault{`true`}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_agreement_angle}
///     \cgalParamDescription{neighbors whose normals differ by more than this angle, in degrees, are not
///       averaged}
///     \cgalParamType{`double`, in (0, 180]}
///     \cgalParamDefault{60}
///   \cgalParamNEnd
///   \cgalParamNBegin{callback}
///     \cgalParamDescription{called on this thread after every hundredth of the vertices is directed, with
///       the share directed; returning false stops the front (the remaining vertices get fallbacks)}
///     \cgalParamType{`std::function<bool(double)>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the counts of seeds, resolved vertices, deferrals and fallbacks, and per vertex its distance to
///   the nearest seed and its order of conquest
/// \throws Invalid_input if the graph and the field differ in size or `normal_agreement_angle` is outside
///   (0, 180]
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class NamedParameters = parameters::Default_named_parameters>
Propagation_result propagate_directions(const Neighborhood_graph& graph, Direction_field& field,
                                        const NamedParameters& np = parameters::default_values());

namespace internal {

/// `propagate_directions`, leaving the edge weights it used in `weights`: they depend on the normals, the
/// graph's radius and the agreement angle alone, so the relaxation that follows can start from them.
template <class ConcurrencyTag, class NamedParameters>
Propagation_result propagate_directions(const Neighborhood_graph& graph, Direction_field& field,
                                        const NamedParameters& np, Edge_weights& weights) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  if (field.size() != n) throw Invalid_input("propagate_directions: the graph and the field differ in size");
  const internal::Estimate_options options = internal::wavefront_options(field, np);
  const double min_cos = internal::normal_agreement_cos(np);
  const std::function<bool(double)> callback = parameters::progress_callback(np);

  const double infinity = std::numeric_limits<double>::infinity();
  const std::uint32_t unset = std::numeric_limits<std::uint32_t>::max();
  Propagation_result result;
  result.order.assign(n, unset);
  std::vector<std::uint8_t> settled(n, 0), deferred(n, 0);
  std::uint32_t next_order = 0;
  const bool geodesic_order =
      parameters::value_or(np, internal_np::wavefront_order, Wavefront_order::geodesic) == Wavefront_order::geodesic;

  // Dijkstra's relaxation from a settled vertex (Eq. 1), for every settled vertex, resolved or not. With the
  // graph order the key is that distance (so dist is exact, with decrease-key); with the geodesic order dist
  // is computed first, and the key of a border vertex is its smoothed distance.
  const std::vector<std::uint8_t> is_seed = internal::directed_vertices(field);
  auto compute_weights = [&] {
    weights = internal::edge_weights<ConcurrencyTag>(graph, field, graph.radius(), min_cos);
  };
  Large_vector<double> key;  // the border's: the smoothed distance (geodesic order) or the distance
  if (geodesic_order) {
    // Dijkstra is sequential: the weights are computed beside it.
    internal::run_beside<ConcurrencyTag>([&] { result.dist = internal::seed_distances(graph, is_seed); }, compute_weights);
    key = internal::smoothed_distances<ConcurrencyTag>(graph, field, weights, result.dist, is_seed);
  } else {
    compute_weights();
    result.dist.assign(n, infinity);
    key.assign(n, infinity);
  }
  Index_array index_in_heap;
  internal::Vertex_heap border = internal::make_vertex_heap(key, index_in_heap);
  auto relax = [&](Vertex u) {
    for (const Vertex w : graph.neighbors(u)) {
      if (settled[w]) continue;
      if (geodesic_order) {
        if (!border.contains(w)) border.push(w);
      } else if (result.dist[u] + graph.edge_length(u, w) < result.dist[w]) {
        result.dist[w] = key[w] = result.dist[u] + graph.edge_length(u, w);
        border.push_or_update(w);
      }
    }
  };

  for (Vertex v = 0; v != n; ++v)
    if (is_seed[v]) {
      result.dist[v] = 0;
      key[v] = 0;
      settled[v] = 1;
      result.order[v] = next_order++;
      ++result.seeds;
    }
  if (!geodesic_order)
    for (Vertex v = 0; v != n; ++v)
      if (settled[v]) relax(v);

  if (geodesic_order) {
    // The keys are known: the front goes by levels of its dependency order (internal/field/wavefront_levels.h).
    const internal::Level_front_report levels = internal::direct_by_levels<ConcurrencyTag>(
        graph, field, weights, options, key, result.dist, is_seed, result.order, next_order, callback);
    result.resolved = levels.resolved;
    result.deferrals = levels.deferrals;
    result.cancelled = levels.cancelled;
  } else {
    const std::size_t report_every = std::max<std::size_t>(1, n / 100);
    while (!border.empty()) {
      const Vertex u = border.top();
      border.pop();
      if (!settled[u]) {
        settled[u] = 1;
        relax(u);
      }
      const Vector d =
          internal::estimate_direction(graph, field, weights, u, options, [](Vertex) { return true; }).direction;
      if (d == CGAL::NULL_VECTOR) {
        deferred[u] = 1;
        ++result.deferrals;
        continue;
      }
      field.set_direction(u, d);
      result.order[u] = next_order++;
      ++result.resolved;
      // A deferred neighbor may now have a direction: take it again at the current front.
      for (const Vertex w : graph.neighbors(u))
        if (deferred[w] && !field.is_directed(w)) {
          deferred[w] = 0;
          key[w] = key[u];
          border.push(w);
        }
      if (callback && next_order % report_every == 0 && !callback(double(next_order) / double(n))) {
        result.cancelled = true;
        break;
      }
    }
  }

  // Fallbacks: vertices never resolved take their nearest directed neighbor's direction, projected.
  for (Vertex v = 0; v != n; ++v) {
    if (field.is_directed(v)) continue;
    double best = infinity;
    Vector d(0, 0, 0);
    for (const Vertex w : graph.neighbors(v))
      if (field.is_directed(w) && graph.edge_length(v, w) < best) {
        best = graph.edge_length(v, w);
        d = field.direction(w);
      }
    if (!field.set_direction(v, d)) field.set_direction(v, internal::Frame(field.normal(v)).e1);
    result.order[v] = next_order++;
    ++result.fallbacks;
  }
  return result;
}

}  // namespace internal

template <class ConcurrencyTag, class NamedParameters>
Propagation_result propagate_directions(const Neighborhood_graph& graph, Direction_field& field,
                                        const NamedParameters& np) {
  internal::Edge_weights weights;
  return internal::propagate_directions<ConcurrencyTag>(graph, field, np, weights);
}

}  // namespace dirfield

#endif  // DIRFIELD_PROPAGATE_DIRECTIONS_H
