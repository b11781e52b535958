// dirfield: the whole pipeline in one call, for users who do not care about the steps.
//
//   auto result = dirfield::compute_direction_field(points,
//       dirfield::parameters::point_map(pm).normal_map(nm).direction_map(dm)
//           .discontinuities({dirfield::Discontinuity::source(top, 0.1), dirfield::Discontinuity::sink(bottom, 0.1)}));
//
// Steps: the neighborhood graph, the normals (`prepare_normals`, or `estimate_normals` if no normal map is
// given), the guide asked for by `guidance` (`Guidance::none` by default; `harmonic` from the sources and sinks,
// `curvature` the principal directions), the initial directions, the wavefront, then `number_of_iterations`
// relaxation passes (default 10; Gauss-Seidel ones run in the wavefront's conquest order) following the guide.
// `field_method` picks the last two steps: `Field_method::wavefront_relaxation` (the paper's, default),
// `multiresolution` (no wavefront on the given points: multiresolution relaxation from the initial
// directions, see relax_directions.h) or `smoothest` (the exact smoothest field, see smoothest_field.h, with
// the guide as its soft term; no wavefront, no relaxation). The directions are written through
// `direction_map` if given; the result keeps the graph and the field for further algorithms. The named
// parameters of the steps are passed on to them (without a normal map, only `normal_neighbors` reaches the
// normal estimation).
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

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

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
  Propagation_result propagation;  ///< the wavefront's; with another method only `dist` (Eq. 1's distance)
  Relaxation_result relaxation;    ///< empty with Field_method::smoothest
  std::optional<Smoothest_field_result> smoothest;  ///< with Field_method::smoothest
  /// The steps in the order they ran, each with its wall-clock time in seconds: "graph", "normals",
  /// "harmonic_guidance" or "principal_curvatures" (with a `guidance`), "initial_directions", then
  /// "wavefront" and "relaxation", "multiresolution_relaxation" or "smoothest_field".
  std::vector<std::pair<std::string, double>> stage_seconds;
};

namespace internal {
/// Times the steps of `compute_direction_field` and tells the user's `stage_callback` as each starts.
class Stage_clock {
 public:
  Stage_clock(std::function<void(const std::string&)> announce, std::vector<std::pair<std::string, double>>& out)
      : announce_(std::move(announce)), out_(out) {}
  ~Stage_clock() { stop(); }
  /// Ends the running step and starts `name`.
  void start(const std::string& name) {
    stop();
    if (announce_) announce_(name);
    out_.emplace_back(name, 0.);
    begin_ = std::chrono::steady_clock::now();
    running_ = true;
  }
  /// Ends the running step.
  void stop() {
    if (!running_) return;
    out_.back().second = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin_).count();
    running_ = false;
  }

 private:
  std::function<void(const std::string&)> announce_;
  std::vector<std::pair<std::string, double>>& out_;
  std::chrono::steady_clock::time_point begin_;
  bool running_ = false;
};

/// The graph `compute_direction_field` works on: a copy of the `neighborhood_graph` given, checked against
/// `points`, or one built by `build_neighborhood_graph`.
template <class ConcurrencyTag, class PointRange, class NamedParameters>
Neighborhood_graph graph_for(const PointRange& points, const NamedParameters& np) {
  if constexpr (parameters::is_default_parameter<NamedParameters, internal_np::neighborhood_graph_t>::value) {
    return build_neighborhood_graph<ConcurrencyTag>(points, np);
  } else {
    const Neighborhood_graph& graph = CGAL::parameters::get_parameter_reference(np, internal_np::neighborhood_graph);
    const auto point_map = Np_helper<PointRange, NamedParameters>::get_const_point_map(points, np);
    const std::vector<Neighborhood_graph::Vertex> vertex = graph.vertex_of_input();
    std::size_t i = 0;
    for (const auto& element : points) {
      if (i >= vertex.size() || graph.points()[vertex[i]] != to_work_point(get(point_map, element)))
        throw Invalid_input("compute_direction_field: the neighborhood_graph was built from other points (point " +
                            std::to_string(i) + " differs)");
      ++i;
    }
    if (i != vertex.size())
      throw Invalid_input("compute_direction_field: the neighborhood_graph has " + std::to_string(vertex.size()) +
                          " vertices for " + std::to_string(i) + " points");
    return graph;
  }
}

}  // namespace internal

/// Computes a direction field on `points` in one call: the neighborhood graph (`build_neighborhood_graph`),
/// the normals (`prepare_normals`, or `estimate_normals` without a `normal_map`), the guide asked for by
/// `guidance`, the initial directions (`initialize_directions`), then the field by `field_method`: the
/// wavefront (`propagate_directions`) and relaxation (`relax_directions`), multiresolution relaxation, or
/// the smoothest field (`smoothest_field`). Writes the directions through `direction_map` if given. The
/// named parameters are passed on to the steps; the table lists them, see each step for the details.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam PointRange a model of \ref PointRange
/// \tparam NamedParameters a sequence of named parameters
/// \param points the input points; their normals and directions are written if maps are given
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{point_map}
///     \cgalParamDescription{the points of the elements of `points`}
///     \cgalParamType{a readable \ref PointMap}
///     \cgalParamDefault{`CGAL::Identity_property_map` of the range's value type}
///   \cgalParamNEnd
///   \cgalParamNBegin{neighbor_radius, spacing_factor, neighbor_count, minimum_neighbors, maximum_graph_bytes}
///     \cgalParamDescription{the graph's, as in `build_neighborhood_graph`}
///     \cgalParamType{as there}
///     \cgalParamDefault{as there: the radius of 4 average spacings, at least 6 neighbors per point, 4 GiB}
///   \cgalParamNEnd
///   \cgalParamNBegin{neighborhood_graph}
///     \cgalParamDescription{a graph `build_neighborhood_graph` built from the same points in the same order,
///       to be used (copied into the result) instead of building one: fields with other options on the same
///       points skip the graph's construction; the graph's named parameters are then not read}
///     \cgalParamType{`std::reference_wrapper<const Neighborhood_graph>`}
///     \cgalParamDefault{none: the graph is built}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_map}
///     \cgalParamDescription{the given normals, prepared by `prepare_normals` and written back; without it
///       normals are estimated by `estimate_normals` into storage of the function's own}
///     \cgalParamType{a readable and writable \ref NormalMap}
///     \cgalParamDefault{none: normals are estimated}
///   \cgalParamNEnd
///   \cgalParamNBegin{input_normals, normal_estimator, degree_fitting, normal_orientation}
///     \cgalParamDescription{as in `prepare_normals`; read only with a `normal_map` (without one the
///       normals are estimated with the defaults of `estimate_normals`); `degree_fitting` is also the
///       degree of the curvature jets with `Guidance::curvature`}
///     \cgalParamType{as there}
///     \cgalParamDefault{`Input_normals::use`, `Normal_estimator::jet`, 2, `Normal_orientation::global`}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_neighbors}
///     \cgalParamDescription{as in `estimate_normals`, with or without a `normal_map`}
///     \cgalParamType{`unsigned int`}
///     \cgalParamDefault{`default_normal_neighbors` (18)}
///   \cgalParamNEnd
///   \cgalParamNBegin{symmetry_order}
///     \cgalParamDescription{N, the field's symmetry, as in `make_direction_field`}
///     \cgalParamType{`int`: 1, 2 or 4}
///     \cgalParamDefault{1}
///   \cgalParamNEnd
///   \cgalParamNBegin{guidance}
///     \cgalParamDescription{the guide to build and follow: none, the principal curvature directions
///       (`principal_curvatures`) or the gradient of the harmonic potential (`harmonic_guidance`)}
///     \cgalParamType{`Guidance`}
///     \cgalParamDefault{`Guidance::none`}
///   \cgalParamNEnd
///   \cgalParamNBegin{guide}
///     \cgalParamDescription{a guide of the user's, as in `initialize_directions` and `relax_directions`;
///       not together with a `guidance`}
///     \cgalParamType{`Guide`, passed by `std::cref`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
///   \cgalParamNBegin{discontinuities}
///     \cgalParamDescription{the sources and sinks, as in `initialize_directions`; with `Guidance::harmonic`
///       also the potential's boundary (at least one source and one sink)}
///     \cgalParamType{`std::vector<Discontinuity>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
///   \cgalParamNBegin{harmonic_solver}
///     \cgalParamDescription{with `Guidance::harmonic`, as in `harmonic_guidance`}
///     \cgalParamType{`Harmonic_solver`}
///     \cgalParamDefault{`Harmonic_solver::automatic`}
///   \cgalParamNEnd
///   \cgalParamNBegin{curvature_neighbors}
///     \cgalParamDescription{with `Guidance::curvature`, as in `principal_curvatures`}
///     \cgalParamType{`unsigned int`}
///     \cgalParamDefault{`default_curvature_neighbors` (40)}
///   \cgalParamNEnd
///   \cgalParamNBegin{direction_map}
///     \cgalParamDescription{the user's initial directions (as in `initialize_directions`), and where the
///       result is written (as in `write_directions`)}
///     \cgalParamType{a readable and writable \ref DirectionMap}
///     \cgalParamDefault{none: no initial directions of the user's, nothing written}
///   \cgalParamNEnd
///   \cgalParamNBegin{point_is_constrained_map, random_seed}
///     \cgalParamDescription{as in `initialize_directions`}
///     \cgalParamType{a \ref ConstraintMap; `unsigned int`}
///     \cgalParamDefault{every given direction constrained; 0}
///   \cgalParamNEnd
///   \cgalParamNBegin{field_method}
///     \cgalParamDescription{how the field is computed from the initial directions}
///     \cgalParamType{`Field_method`}
///     \cgalParamDefault{`Field_method::wavefront_relaxation`}
///   \cgalParamNEnd
///   \cgalParamNBegin{wavefront_order, direction_estimator}
///     \cgalParamDescription{the wavefront's, as in `propagate_directions` (also the coarsest level's with
///       multiresolution relaxation)}
///     \cgalParamType{`Wavefront_order`; `Direction_estimator`}
///     \cgalParamDefault{`Wavefront_order::geodesic`; `Direction_estimator::linear_fit`}
///   \cgalParamNEnd
///   \cgalParamNBegin{transport_directions, normal_agreement_angle}
///     \cgalParamDescription{as in every step that reads them}
///     \cgalParamType{`bool`; `double`, in (0, 180]}
///     \cgalParamDefault{`true`; 60}
///   \cgalParamNEnd
///   \cgalParamNBegin{number_of_iterations}
///     \cgalParamDescription{the relaxation passes, as in `relax_directions` (not read with
///       `Field_method::smoothest`)}
///     \cgalParamType{`int`}
///     \cgalParamDefault{10}
///   \cgalParamNEnd
///   \cgalParamNBegin{relaxation_order, relaxation_radii, energy_tolerance}
///     \cgalParamDescription{as in `relax_directions`}
///     \cgalParamType{as there}
///     \cgalParamDefault{`Relaxation_order::jacobi` (`Relaxation_order::block_gauss_seidel` with
///       multiresolution relaxation); the graph's radius for every pass; 0}
///   \cgalParamNEnd
///   \cgalParamNBegin{update_order}
///     \cgalParamDescription{the order of the Gauss-Seidel passes, as in `relax_directions`}
///     \cgalParamType{as there}
///     \cgalParamDefault{with `Field_method::wavefront_relaxation`, the wavefront's order of conquest;
///       otherwise the vertex order}
///   \cgalParamNEnd
///   \cgalParamNBegin{guide_weight}
///     \cgalParamDescription{the weight of the guide (the user's or the one `guidance` builds), as in
///       `relax_directions` and `smoothest_field`}
///     \cgalParamType{`double`, nonnegative}
///     \cgalParamDefault{`default_guide_weight` (1)}
///   \cgalParamNEnd
///   \cgalParamNBegin{multiresolution, coarsest_level_points}
///     \cgalParamDescription{with `Field_method::wavefront_relaxation`, as in `relax_directions`; with
///       `Field_method::smoothest`, as in `smoothest_field`; `Field_method::multiresolution` sets
///       `multiresolution` to true}
///     \cgalParamType{`bool`; `std::size_t`}
///     \cgalParamDefault{false and 10,000 for relaxation; true and 2,000 for the smoothest field}
///   \cgalParamNEnd
///   \cgalParamNBegin{solver_tolerance, maximum_solver_iterations}
///     \cgalParamDescription{with `Field_method::smoothest`, as in `smoothest_field`}
///     \cgalParamType{`double`; `std::size_t`}
///     \cgalParamDefault{`default_solver_tolerance` (1e-6); 10,000}
///   \cgalParamNEnd
///   \cgalParamNBegin{callback}
///     \cgalParamDescription{passed to the wavefront, the relaxation and the smoothest field's solve, each
///       reporting its own progress from 0 to 1; returning false stops that step}
///     \cgalParamType{`std::function<bool(double)>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
///   \cgalParamNBegin{stage_callback}
///     \cgalParamDescription{called with each step's name as it starts (the names of
///       `Direction_field_result::stage_seconds`), for instance to label the `callback`'s progress}
///     \cgalParamType{`std::function<void(const std::string&)>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the graph, the field and what each step reported
/// \throws Invalid_input if both a `guide` and a `guidance` are given, if a `neighborhood_graph` given was
///   built from other points, and what the steps throw
/// \throws Resource_error if the graph would not fit (`build_neighborhood_graph`)
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class PointRange,
          class NamedParameters = parameters::Default_named_parameters>
Direction_field_result compute_direction_field(PointRange& points,
                                               const NamedParameters& np = parameters::default_values()) {
  using Helper = internal::Np_helper<PointRange, NamedParameters>;
  Direction_field_result result;
  internal::Stage_clock clock(parameters::value_or(np, internal_np::stage_callback,
                                                   std::function<void(const std::string&)>()),
                              result.stage_seconds);
  clock.start("graph");
  result.graph = internal::graph_for<ConcurrencyTag>(points, np);
  clock.start("normals");
  if constexpr (Helper::has_normal_map()) {
    result.normals = prepare_normals<ConcurrencyTag>(points, np);
    result.field = make_direction_field<ConcurrencyTag>(points, result.graph, np);
  } else {
    // No normal map: estimate the normals into a map of our own.
    std::vector<Vector> normals(points.size(), Vector(0, 0, 0));
    std::vector<std::size_t> indices(points.size());
    std::iota(indices.begin(), indices.end(), std::size_t(0));
    const auto point_map = Helper::get_const_point_map(points, np);
    std::vector<Point> copies;
    copies.reserve(points.size());
    for (const auto& element : points) copies.push_back(internal::to_work_point(get(point_map, element)));
    const auto own = parameters::point_map(CGAL::make_property_map(std::as_const(copies)))
                         .normal_map(CGAL::make_property_map(normals))
                         .normal_neighbors(parameters::value_or(np, internal_np::normal_neighbors, default_normal_neighbors))
                         .symmetry_order(parameters::value_or(np, internal_np::symmetry_order, 1));
    result.normals = estimate_normals<ConcurrencyTag>(indices, own);
    result.field = make_direction_field<ConcurrencyTag>(indices, result.graph, own);
  }
  const Guidance guidance = parameters::value_or(np, internal_np::guidance, Guidance::none);
  const Guide* guide = nullptr;
  if (guidance != Guidance::none && !parameters::is_default_parameter<NamedParameters, internal_np::guide_t>::value)
    throw Invalid_input("compute_direction_field: give either a guide or a guidance, not both");
  if (guidance == Guidance::harmonic) {
    clock.start("harmonic_guidance");
    result.harmonic = harmonic_guidance<ConcurrencyTag>(result.graph, result.field, np);
    guide = &result.harmonic->guide;
  } else if (guidance == Guidance::curvature) {
    clock.start("principal_curvatures");
    result.curvatures = principal_curvatures<ConcurrencyTag>(result.graph, result.field, np);
    result.curvature_guide = result.curvatures->guide();
    guide = &result.curvature_guide;
  }
  const Field_method method = parameters::value_or(np, internal_np::field_method, Field_method::wavefront_relaxation);
  const auto steps = [&](const auto& steps_np) {
    clock.start("initial_directions");
    result.initialization = initialize_directions<ConcurrencyTag>(points, result.graph, result.field, steps_np);
    if (method != Field_method::wavefront_relaxation) {
      // No wavefront: dist is still Eq. 1's, the graph distance from the initially directed points.
      result.propagation.dist = internal::seed_distances(result.graph, internal::directed_vertices(result.field));
    }
    if (method == Field_method::smoothest) {
      clock.start("smoothest_field");
      result.smoothest = smoothest_field<ConcurrencyTag>(result.graph, result.field, steps_np);
    } else if (method == Field_method::multiresolution) {
      clock.start("multiresolution_relaxation");
      result.relaxation = relax_directions<ConcurrencyTag>(result.graph, result.field,
                                                           parameters::extend(steps_np).multiresolution(true));
    } else {
      clock.start("wavefront");
      internal::Edge_weights weights;  // the wavefront's, for the relaxation too
      result.propagation = internal::propagate_directions<ConcurrencyTag>(result.graph, result.field, steps_np, weights);
      clock.start("relaxation");
      if constexpr (parameters::is_default_parameter<NamedParameters, internal_np::update_order_t>::value) {
        std::vector<Neighborhood_graph::Vertex> conquest(result.graph.number_of_vertices());
        for (Neighborhood_graph::Vertex v = 0; v != conquest.size(); ++v) conquest[result.propagation.order[v]] = v;
        result.relaxation = internal::relax_directions<ConcurrencyTag>(
            result.graph, result.field, parameters::extend(steps_np).update_order(std::cref(conquest)), std::move(weights));
      } else {
        result.relaxation = internal::relax_directions<ConcurrencyTag>(result.graph, result.field, steps_np, std::move(weights));
      }
    }
  };
  if (guide)
    steps(parameters::extend(np).guide(std::cref(*guide)));
  else
    steps(np);
  clock.stop();
  if constexpr (!parameters::is_default_parameter<NamedParameters, internal_np::direction_map_t>::value)
    write_directions(points, result.graph, result.field, np);
  return result;
}

}  // namespace dirfield

#endif  // DIRFIELD_COMPUTE_DIRECTION_FIELD_H
