// dirfield: the whole pipeline in one call, for users who do not care about the steps.
//
//   auto result = dirfield::compute_direction_field(points,
//       dirfield::parameters::point_map(pm).normal_map(nm).direction_map(dm)
//           .discontinuities({dirfield::Discontinuity::source(top, 0.1), dirfield::Discontinuity::sink(bottom, 0.1)}));
//
// Steps: normals (`prepare_normals`, or `estimate_normals` if no normal map is given), the neighborhood
// graph, the guide asked for by `guidance` (`Guidance::none` by default; `harmonic` from the sources and sinks,
// `curvature` the principal directions), the initial directions, the wavefront, then `number_of_iterations`
// relaxation passes (default 10; Gauss-Seidel ones run in the wavefront's conquest order) following the guide.
// `field_method` picks the last two steps: `Field_method::wavefront_relaxation` (the paper's, default),
// `multiresolution` (no wavefront on the given points: multiresolution relaxation from the initial
// directions, see relax_directions.h) or `smoothest` (the exact smoothest field, see smoothest_field.h, with
// the guide as its soft term; no wavefront, no relaxation). The directions are written through
// `direction_map` if given; the result keeps the graph and the field for further algorithms. Every named
// parameter of the steps is accepted.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_COMPUTE_DIRECTION_FIELD_H
#define DIRFIELD_COMPUTE_DIRECTION_FIELD_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/estimate_normals.h>
#include <dirfield/field_analysis.h>
#include <dirfield/harmonic_guidance.h>
#include <dirfield/initial_directions.h>
#include <dirfield/principal_curvatures.h>
#include <dirfield/propagate_directions.h>
#include <dirfield/relax_directions.h>
#include <dirfield/smoothest_field.h>

#include <CGAL/property_map.h>

#include <optional>

/// Direction fields over point-sampled geometry: the neighborhood graph, normals, the wavefront and
/// relaxation, guides, analysis, streamlines, polar coordinates, maps between surfaces and texture synthesis.
namespace dirfield {

/// The guide `compute_direction_field` builds (named parameter `guidance`).
enum class Guidance { none, curvature, harmonic };

/// How `compute_direction_field` computes the field from the initial directions (named parameter `field_method`).
enum class Field_method { wavefront_relaxation, multiresolution, smoothest };

/// What `compute_direction_field` returns: the graph and the field, for further algorithms, and what each
/// step reported.
struct Direction_field_result {
  Neighborhood_graph graph;  ///< the neighborhood graph of the points
  Direction_field field;     ///< the computed field, on the graph's vertices
  std::optional<Harmonic_guidance> harmonic;      ///< with Guidance::harmonic: the potential and its gradient
  std::optional<Principal_curvatures> curvatures;  ///< with Guidance::curvature
  Guide curvature_guide;                           ///< with Guidance::curvature: the guide followed
  Normal_estimation_result normals;      ///< what preparing or estimating the normals did
  Initialization_result initialization;  ///< what the initial directions were
  Propagation_result propagation;  ///< empty unless the method is wavefront_relaxation
  Relaxation_result relaxation;    ///< empty with Field_method::smoothest
  std::optional<Smoothest_field_result> smoothest;  ///< with Field_method::smoothest
};

/// Computes a direction field on `points` in one call: the normals (`prepare_normals`, or `estimate_normals`
/// without a `normal_map`), the neighborhood graph, the guide asked for by `guidance` (default
/// `Guidance::none`), the initial directions, then the field by `field_method` (default
/// `Field_method::wavefront_relaxation`: the wavefront, then `number_of_iterations` relaxation passes, 10 by
/// default). Writes the directions through `direction_map` if given. Every named parameter of the steps is
/// accepted. Throws `Invalid_input` if both a `guide` and a `guidance` are given, and what the steps throw.
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class PointRange,
          class NamedParameters = parameters::Default_named_parameters>
Direction_field_result compute_direction_field(PointRange& points,
                                               const NamedParameters& np = parameters::default_values()) {
  using Helper = internal::Np_helper<PointRange, NamedParameters>;
  Direction_field_result result;
  result.graph = build_neighborhood_graph<ConcurrencyTag>(points, np);
  if constexpr (Helper::has_normal_map()) {
    result.normals = prepare_normals<ConcurrencyTag>(points, np);
    result.field = make_direction_field(points, result.graph, np);
  } else {
    // No normal map: estimate the normals into a map of our own.
    std::vector<internal::Vector> normals(points.size(), internal::Vector(0, 0, 0));
    std::vector<std::size_t> indices(points.size());
    std::iota(indices.begin(), indices.end(), std::size_t(0));
    const auto point_map = Helper::get_const_point_map(points, np);
    std::vector<internal::Point> copies;
    copies.reserve(points.size());
    for (const auto& element : points) copies.push_back(internal::to_work_point(get(point_map, element)));
    const auto own = parameters::point_map(CGAL::make_property_map(std::as_const(copies)))
                         .normal_map(CGAL::make_property_map(normals))
                         .normal_neighbors(parameters::value_or(np, internal_np::normal_neighbors, default_normal_neighbors))
                         .symmetry_order(parameters::value_or(np, internal_np::symmetry_order, 1));
    result.normals = estimate_normals<ConcurrencyTag>(indices, own);
    result.field = make_direction_field(indices, result.graph, own);
  }
  const Guidance guidance = parameters::value_or(np, internal_np::guidance, Guidance::none);
  const Guide* guide = nullptr;
  if (guidance != Guidance::none && !parameters::is_default_parameter<NamedParameters, internal_np::guide_t>::value)
    throw Invalid_input("compute_direction_field: give either a guide or a guidance, not both");
  if (guidance == Guidance::harmonic) {
    result.harmonic = harmonic_guidance<ConcurrencyTag>(result.graph, result.field, np);
    guide = &result.harmonic->guide;
  } else if (guidance == Guidance::curvature) {
    result.curvatures = principal_curvatures<ConcurrencyTag>(result.graph, result.field, np);
    result.curvature_guide = result.curvatures->guide();
    guide = &result.curvature_guide;
  }
  const Field_method method = parameters::value_or(np, internal_np::field_method, Field_method::wavefront_relaxation);
  const auto steps = [&](const auto& steps_np) {
    result.initialization = initialize_directions(points, result.graph, result.field, steps_np);
    if (method == Field_method::smoothest) {
      result.smoothest = smoothest_field<ConcurrencyTag>(result.graph, result.field, steps_np);
    } else if (method == Field_method::multiresolution) {
      result.relaxation = relax_directions<ConcurrencyTag>(result.graph, result.field,
                                                           parameters::extend(steps_np).multiresolution(true));
    } else {
      result.propagation = propagate_directions<ConcurrencyTag>(result.graph, result.field, steps_np);
      if constexpr (parameters::is_default_parameter<NamedParameters, internal_np::update_order_t>::value) {
        std::vector<Neighborhood_graph::Vertex> conquest(result.graph.number_of_vertices());
        for (Neighborhood_graph::Vertex v = 0; v != conquest.size(); ++v) conquest[result.propagation.order[v]] = v;
        result.relaxation = relax_directions<ConcurrencyTag>(result.graph, result.field,
                                                             parameters::extend(steps_np).update_order(std::cref(conquest)));
      } else {
        result.relaxation = relax_directions<ConcurrencyTag>(result.graph, result.field, steps_np);
      }
    }
  };
  if (guide)
    steps(parameters::extend(np).guide(std::cref(*guide)));
  else
    steps(np);
  if constexpr (!parameters::is_default_parameter<NamedParameters, internal_np::direction_map_t>::value)
    write_directions(points, result.graph, result.field, np);
  return result;
}

}  // namespace dirfield

#endif  // DIRFIELD_COMPUTE_DIRECTION_FIELD_H
