// dirfield: the initial directions the wavefront grows from.
//
// `initialize_directions(points, graph, field, np)` directs, in this order:
//  1. the points inside the sources and sinks (named parameter `discontinuities`): away from / toward the
//     center, projected onto the tangent plane; constrained unless the discontinuity is free. A point inside
//     several takes the one with the nearest center. A discontinuity that contains no point is an
//     `Invalid_input` naming it.
//  2. the user's directions (named parameter `direction_map`; a zero vector means none), constrained where
//     `point_is_constrained_map` says so (default: all given directions are constrained).
//  3. the guide's direction (named parameter `guide`, see Guide.h) at every point with none yet;
//  4. one random vertex, with a random tangent direction, in every connected component that has no
//     direction yet (seeded by `random_seed`, default 0; components of the graph restricted to neighbors whose
//     normals agree, see Edge_weights.h). These are not constrained.
// After it, every component has at least one directed vertex, so the wavefront reaches every point.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INITIAL_DIRECTIONS_H
#define DIRFIELD_INITIAL_DIRECTIONS_H

#include <dirfield/Direction_field.h>
#include <dirfield/Discontinuity.h>
#include <dirfield/Guide.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/field/Edge_weights.h>
#include <dirfield/parameters.h>

#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace dirfield {

/// What `initialize_directions` did: how many points each source of initial directions directed.
struct Initialization_result {
  std::vector<std::size_t> inside_discontinuity;  ///< per discontinuity: points directed by it
  std::size_t undirectable_in_discontinuities = 0;  ///< inside one, but radial to their normal (left to the wavefront)
  std::size_t from_direction_map = 0;               ///< points given the user's direction (`direction_map`)
  std::size_t from_guide = 0;                       ///< points given the guide's direction
  std::size_t random_seeds = 0;                     ///< components seeded at a random vertex
  std::vector<Neighborhood_graph::Vertex> seeds;    ///< every directed vertex, in vertex order
};

namespace internal {

/// Components of the graph restricted to edges whose normals agree (cos at least `min_normal_cos`),
/// numbered by their first vertex.
template <class ConcurrencyTag>
Graph_components agreeing_components(const Neighborhood_graph& graph, const Direction_field& field, double min_normal_cos) {
  const auto agree = [&](Neighborhood_graph::Vertex u, Neighborhood_graph::Vertex w, std::size_t) {
    return field.normal(u) * field.normal(w) >= min_normal_cos;
  };
  Graph_components c;
  components_over<ConcurrencyTag>(graph, agree, c.component_of, c.size);
  return c;
}

}  // namespace internal

/// Gives `field` the directions the wavefront grows from, in this order: the points inside the
/// `discontinuities` (constrained unless the discontinuity is free), the user's directions (`direction_map`;
/// constrained where `point_is_constrained_map` says so, by default all), the `guide`'s direction at every
/// point with none yet, and a random direction at a random vertex of every component still without one
/// (components over neighbors whose normals agree). Directions given earlier in this order are overwritten
/// by later ones only where a later source gives one; the random ones are not constrained.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam PointRange a model of \ref PointRange
/// \tparam NamedParameters a sequence of named parameters
/// \param points the range `graph` was built from
/// \param graph the neighborhood graph of `points`
/// \param field a field on `graph`; it gets the directions and constraints
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{discontinuities}
///     \cgalParamDescription{the sources and sinks: every point inside one (the one with the nearest center
///       if several) gets the direction away from (toward) its center, projected onto its tangent plane}
///     \cgalParamType{`std::vector<Discontinuity>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
///   \cgalParamNBegin{direction_map}
///     \cgalParamDescription{the user's directions (a zero vector: none), projected onto the tangent planes}
///     \cgalParamType{a readable \ref DirectionMap}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
///   \cgalParamNBegin{point_is_constrained_map}
///     \cgalParamDescription{which of the user's directions are constrained}
///     \cgalParamType{a \ref ConstraintMap}
///     \cgalParamDefault{all of them}
///   \cgalParamNEnd
///   \cgalParamNBegin{guide}
///     \cgalParamDescription{its direction goes to every point with none yet (not for a line guide and a
///       vector field: a line cannot orient a vector)}
///     \cgalParamType{`Guide`, passed by `std::cref`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
///   \cgalParamNBegin{random_seed}
///     \cgalParamDescription{the seed of the random vertices and directions}
///     \cgalParamType{`unsigned int`}
///     \cgalParamDefault{0}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_agreement_angle}
///     \cgalParamDescription{the components are those of the graph restricted to neighbors whose normals
///       differ by at most this angle, in degrees}
///     \cgalParamType{`double`, in (0, 180]}
///     \cgalParamDefault{60}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns how many points each source of directions directed, and every directed vertex
/// \throws Invalid_input if `points`, `graph` and `field` (or the guide) differ in size, a discontinuity
///   contains no point, a user direction is not finite or is parallel to its normal, or
///   `normal_agreement_angle` is outside (0, 180]
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class PointRange,
          class NamedParameters = parameters::Default_named_parameters>
Initialization_result initialize_directions(const PointRange& points, const Neighborhood_graph& graph,
                                            Direction_field& field,
                                            const NamedParameters& np = parameters::default_values()) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  if (points.size() != n || field.size() != n)
    throw Invalid_input("initialize_directions: the points, the graph and the field differ in size");
  Initialization_result result;

  // 1. Sources and sinks.
  const std::vector<Discontinuity> discontinuities =
      parameters::value_or(np, internal_np::discontinuities, std::vector<Discontinuity>());
  result.inside_discontinuity.assign(discontinuities.size(), 0);
  if (!discontinuities.empty()) {
    std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
    std::vector<std::size_t> owner(n, discontinuities.size());
    for (std::size_t i = 0; i != discontinuities.size(); ++i) {
      const Discontinuity& d = discontinuities[i];
      for (Vertex v = 0; v != n; ++v) {
        const double d2 = CGAL::squared_distance(graph.point(v), d.center);
        if (d2 <= d.radius * d.radius && d2 < nearest[v]) {
          nearest[v] = d2;
          owner[v] = i;
        }
      }
    }
    for (Vertex v = 0; v != n; ++v) {
      if (owner[v] == discontinuities.size()) continue;
      const Discontinuity& d = discontinuities[owner[v]];
      ++result.inside_discontinuity[owner[v]];
      if (field.set_direction(v, d.direction_at(graph.point(v)))) field.set_constrained(v, d.constrained);
      else ++result.undirectable_in_discontinuities;
    }
    for (std::size_t i = 0; i != discontinuities.size(); ++i)
      if (result.inside_discontinuity[i] == 0)
        throw Invalid_input(discontinuities[i].describe(i) + " contains no point");
  }

  // 2. The user's directions.
  if constexpr (!parameters::is_default_parameter<NamedParameters, internal_np::direction_map_t>::value) {
    auto direction_map = parameters::get_parameter(np, internal_np::direction_map);
    const auto vertex = graph.vertex_of_input();
    std::size_t i = 0;
    for (const auto& element : points) {
      const Vertex v = vertex[i++];
      const Vector d = internal::to_work_vector(get(direction_map, element));
      if (d == CGAL::NULL_VECTOR) continue;
      if (!internal::is_finite(d))
        throw Invalid_input("direction " + std::to_string(i - 1) + " is not finite");
      if (!field.set_direction(v, d))
        throw Invalid_input("direction " + std::to_string(i - 1) + " is parallel to its normal");
      ++result.from_direction_map;
      bool constrained = true;
      if constexpr (!parameters::is_default_parameter<NamedParameters, CGAL::internal_np::point_is_constrained_t>::value)
        constrained = bool(get(parameters::get_parameter(np, CGAL::internal_np::point_is_constrained), element));
      field.set_constrained(v, constrained);
    }
  }

  // 3. The guide's direction, for every point with none yet (a line guide cannot orient a vector field).
  if constexpr (!parameters::is_default_parameter<NamedParameters, internal_np::guide_t>::value) {
    const Guide& guide = CGAL::parameters::get_parameter_reference(np, internal_np::guide);
    if (guide.direction.size() != n) throw Invalid_input("the guide and the graph differ in size");
    if (guide.symmetry == 1 || field.symmetry() != 1)
      for (Vertex v = 0; v != n; ++v)
        if (!field.is_directed(v) && guide.has_direction(v) && field.set_direction(v, guide.direction[v]))
          ++result.from_guide;
  }

  // 4. A random seed in every component with no direction.
  const Graph_components components =
      internal::agreeing_components<ConcurrencyTag>(graph, field, internal::normal_agreement_cos(np));
  std::vector<std::uint8_t> has_direction(components.count(), 0);
  std::vector<std::vector<Vertex>> members(components.count());
  for (Vertex v = 0; v != n; ++v) {
    has_direction[components.component_of[v]] |= field.is_directed(v) ? 1 : 0;
    members[components.component_of[v]].push_back(v);
  }
  std::mt19937_64 random(parameters::value_or(np, CGAL::internal_np::random_seed, 0u));
  for (std::size_t c = 0; c != components.count(); ++c) {
    if (has_direction[c]) continue;
    const Vertex v = members[c][random() % members[c].size()];
    const double angle = double(random() >> 11) * 0x1.0p-53 * 2 * M_PI;
    const internal::Frame frame(field.normal(v));
    field.set_direction(v, frame.vector({std::cos(angle), std::sin(angle)}));
    ++result.random_seeds;
  }
  for (Vertex v = 0; v != n; ++v)
    if (field.is_directed(v)) result.seeds.push_back(v);
  return result;
}

}  // namespace dirfield

#endif  // DIRFIELD_INITIAL_DIRECTIONS_H
