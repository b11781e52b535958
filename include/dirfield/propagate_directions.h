// dirfield: the wavefront, the paper's first pass ("Calculating initial directions").
//
// `propagate_directions(graph, field, np)` gives every undirected vertex a direction, in order of its
// distance from the initially directed ones, so that the field grows at constant speed from all seeds:
//  - the sets of the paper: I (directed), B (the border, in a Boost.Graph `d_ary_heap_indirect`) and O;
//  - dist of a vertex is its shortest-path distance through the graph from the nearest initially directed
//    vertex (Eq. 1): exactly Dijkstra's, with decrease-key when a shorter path appears;
//  - the border vertex with the smallest key is taken and given the estimate of its directed neighbors
//    (Eq. 2, or the first-order fit: see direction_estimate.h), over neighbors whose normals agree;
//  - a vertex whose estimate vanishes is deferred, and taken again as soon as one more of its neighbors is
//    directed. A vertex that is never resolved gets, at the end, the direction of its nearest directed
//    neighbor projected onto its tangent plane (or its frame's first axis): the result counts these fallbacks.
// The result gives every vertex its dist and the order in which it was directed (seeds first).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PROPAGATE_DIRECTIONS_H
#define DIRFIELD_PROPAGATE_DIRECTIONS_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/Edge_weights.h>
#include <dirfield/internal/direction_estimate.h>
#include <dirfield/parameters.h>

#include <boost/graph/detail/d_ary_heap.hpp>
#include <boost/property_map/property_map.hpp>

#include <functional>
#include <limits>
#include <vector>

namespace dirfield {

struct Propagation_result {
  std::size_t seeds = 0;      ///< vertices directed before the wavefront
  std::size_t resolved = 0;   ///< vertices the wavefront directed by their neighbors
  std::size_t deferrals = 0;  ///< times a vertex's estimate vanished and it was put back
  std::size_t fallbacks = 0;  ///< vertices never resolved, given their nearest neighbor's direction
  bool cancelled = false;     ///< the callback asked to stop (the remaining vertices got fallbacks)
  internal::Large_vector<double> dist;  ///< per vertex: Eq. 1's distance to the nearest seed
  internal::Index_array order;          ///< per vertex: when it was directed, 0 for the first seed
};

namespace internal {

template <class NP>
Estimate_options wavefront_options(const Direction_field& field, const NP& np) {
  return {field.symmetry(), parameters::value_or(np, internal_np::transport_directions, true),
          parameters::value_or(np, internal_np::direction_estimator, Direction_estimator::linear_fit) ==
              Direction_estimator::linear_fit};
}

}  // namespace internal

/// \cgalNamedParamsBegin
///   \cgalParamNBegin{direction_estimator} `Direction_estimator::linear_fit` or `::average` (Eq. 2);
///     default: linear_fit \cgalParamNEnd
///   \cgalParamNBegin{transport_directions} bring neighbors' directions into the tangent plane by the
///     smallest rotation between the normals (true) or by the paper's projection (false); default: true \cgalParamNEnd
///   \cgalParamNBegin{normal_agreement_angle} neighbors whose normals differ by more (degrees) are not
///     averaged; default: 60 \cgalParamNEnd
///   \cgalParamNBegin{callback} `std::function<bool(double)>` called with the progress in [0, 1]; returning
///     false stops (the rest get fallbacks) \cgalParamNEnd
/// \cgalNamedParamsEnd
template <class NamedParameters = parameters::Default_named_parameters>
Propagation_result propagate_directions(const Neighborhood_graph& graph, Direction_field& field,
                                        const NamedParameters& np = parameters::default_values()) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  if (field.size() != n) throw Invalid_input("propagate_directions: the graph and the field differ in size");
  const internal::Estimate_options options = internal::wavefront_options(field, np);
  const internal::Edge_weights weights = internal::edge_weights<CGAL::Parallel_if_available_tag>(
      graph, field, graph.radius(), internal::normal_agreement_cos(np));
  // Read by value: a reference to get_parameter's temporary would dangle (CGAL-NOTES.md section 6).
  const std::function<bool(double)> callback =
      parameters::value_or(np, CGAL::internal_np::callback, std::function<bool(double)>());

  const double infinity = std::numeric_limits<double>::infinity();
  const std::uint32_t unset = std::numeric_limits<std::uint32_t>::max();
  Propagation_result result;
  result.dist.assign(n, infinity);
  result.order.assign(n, unset);
  std::vector<double> key(n, infinity);
  std::vector<std::size_t> index_in_heap(n, std::size_t(-1));
  std::vector<std::uint8_t> settled(n, 0), deferred(n, 0);
  // Keys are doubles: the heap must compare keys with std::less<double>, not std::less<Vertex>
  // (CGAL-NOTES.md section 8).
  auto key_map = boost::make_iterator_property_map(key.begin(), boost::identity_property_map());
  auto index_map = boost::make_iterator_property_map(index_in_heap.begin(), boost::identity_property_map());
  boost::d_ary_heap_indirect<Vertex, 4, decltype(index_map), decltype(key_map), std::less<double>> border(key_map,
                                                                                                       index_map);
  std::uint32_t next_order = 0;

  // Dijkstra's relaxation from a settled vertex (Eq. 1), for every settled vertex, resolved or not, so
  // that dist is exactly the shortest-path distance.
  auto relax = [&](Vertex u) {
    for (const Vertex w : graph.neighbors(u)) {
      if (settled[w]) continue;
      const double through_u = result.dist[u] + graph.edge_length(u, w);
      if (through_u < result.dist[w]) {
        result.dist[w] = through_u;
        key[w] = through_u;
        border.push_or_update(w);
      }
    }
  };

  for (Vertex v = 0; v != n; ++v)
    if (field.is_directed(v)) {
      result.dist[v] = 0;
      settled[v] = 1;
      result.order[v] = next_order++;
      ++result.seeds;
    }
  for (Vertex v = 0; v != n; ++v)
    if (settled[v]) relax(v);

  const std::size_t report_every = std::max<std::size_t>(1, n / 100);
  while (!border.empty()) {
    const Vertex u = border.top();
    border.pop();
    if (!settled[u]) {
      settled[u] = 1;
      relax(u);
    }
    const internal::Vector d =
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

  // Fallbacks: vertices never resolved take their nearest directed neighbor's direction, projected.
  for (Vertex v = 0; v != n; ++v) {
    if (field.is_directed(v)) continue;
    double best = infinity;
    internal::Vector d(0, 0, 0);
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

}  // namespace dirfield

#endif  // DIRFIELD_PROPAGATE_DIRECTIONS_H
