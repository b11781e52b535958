// dirfield: one surface made ready to be mapped (see Surface_map.h), for users who do not care about the
// steps.
//
//   dirfield::Map_surface bunny = dirfield::prepare_map_surface(points, np.discontinuities(ds));
//   dirfield::Map_surface sphere = dirfield::prepare_map_surface(sphere_points, np.discontinuities(poles));
//   dirfield::Surface_map map(*bunny.fan, *sphere.fan);
//
// Runs `compute_direction_field` (with `Guidance::harmonic` unless `guidance` says otherwise: a map needs
// a field with no singularity but the user's; and with `guide_weight` 10 unless given, so that the field
// stays as close to the potential's gradient as that is to the truth: with a weaker guide relaxation pulls
// the field off the meridians near the poles, and the map's round trips suffer), looks for singularities,
// and builds the field sampler, the MLS projection and the streamline fan over the result (every named
// parameter is passed on). With harmonic guidance the fan's progress along its streamlines is the harmonic
// potential relabeled toward the share of the area below each level (`area_balanced_potential`, sampled by
// a Scalar_sampler; `line_progress` overrides it): one scalar for every streamline, so that neighbors
// compare at the potential's level sets, labeled so that two samplings agree on them (the potential itself
// labels them differently on two samplings, see area_balanced_potential.h). With the length fraction instead
// (the paper's t), streamlines that run into a protrusion are much longer than their neighbors and the map
// folds there. The singularities outside the discontinuities (beyond the graph's radius from their spheres)
// are kept in `spurious`: a map is bijective only if there are none, so callers should report them.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PREPARE_MAP_SURFACE_H
#define DIRFIELD_PREPARE_MAP_SURFACE_H

#include <dirfield/Field_sampler.h>
#include <dirfield/MLS_projection.h>
#include <dirfield/Scalar_sampler.h>
#include <dirfield/Streamline_fan.h>
#include <dirfield/area_balanced_potential.h>
#include <dirfield/compute_direction_field.h>
#include <dirfield/field_analysis.h>

#include <memory>
#include <vector>

namespace dirfield {

/// The streamline fan over one computed field, what a `Surface_map` is built from, with what it stands on.
struct Map_fan {
  using Fan = Streamline_fan<Field_sampler, MLS_projection>;  ///< the type of `fan`

  // Held by pointer: each refers to the ones before it, and a move must not change their addresses.
  std::unique_ptr<Field_sampler> sample;    ///< the field sampler over the field
  std::unique_ptr<MLS_projection> project;  ///< the MLS projection onto the points' surface
  /// with a harmonic potential: that potential balanced by area (area_balanced_potential.h), per graph vertex
  std::unique_ptr<Large_vector<double>> progress;
  std::unique_ptr<Scalar_sampler<Large_vector<double>>> progress_sampler;  ///< `progress` anywhere
  std::unique_ptr<Fan> fan;  ///< the streamline fan from the sources
};

/// The computed field a `Map_surface` stands on: its first base, so that it is built before the fan's parts
/// that refer to it and destroyed after them.
struct Map_surface_field {
  std::unique_ptr<Direction_field_result> field;  ///< the graph, the field and what computing them reported
};

/// One surface made ready to be mapped by a `Surface_map`: its direction field (`field`), the `Map_fan` over
/// it (`sample`, `project`, `progress`, `progress_sampler`, `fan`), and the singularities found in the field.
struct Map_surface : Map_surface_field, Map_fan {
  std::vector<Singularity> singularities;  ///< all that were found, the user's discontinuities included
  std::vector<Singularity> spurious;       ///< those away from every discontinuity
};

/// The guide weight `prepare_map_surface` relaxes with unless `guide_weight` is given.
constexpr double map_guide_weight = 10;

/// Builds the streamline fan over a computed field and what it stands on: the field sampler and the MLS
/// projection over `graph` and `field` (which must outlive the result), then the fan, whose progress along
/// its streamlines is `harmonic`'s potential balanced by area (`area_balanced_potential`, smoothing 0.02,
/// sampled by a `Scalar_sampler`) where `harmonic` is given and `line_progress` is not. Every named
/// parameter is passed on to each step.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`
/// \tparam NamedParameters a sequence of named parameters
/// \param graph, field the computed field and its graph
/// \param harmonic the harmonic guidance that guided the field, or null
/// \param np the named parameters of `Field_sampler`, `MLS_projection`, `area_balanced_potential`,
///   `Scalar_sampler` and `Streamline_fan` (`discontinuities`, `callback`, ...)
/// \returns the sampler, the projection, the progress (with `harmonic`) and the fan
/// \throws Invalid_input what those steps throw
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class NamedParameters = parameters::Default_named_parameters>
Map_fan build_map_fan(const Neighborhood_graph& graph, const Direction_field& field, const Harmonic_guidance* harmonic,
                      const NamedParameters& np = parameters::default_values()) {
  Map_fan out;
  out.sample = std::make_unique<Field_sampler>(graph, field, np);
  out.project = std::make_unique<MLS_projection>(graph, field.normals(), np);
  if constexpr (parameters::is_default_parameter<NamedParameters, internal_np::line_progress_t>::value) {
    if (harmonic) {
      out.progress = std::make_unique<Large_vector<double>>(
          area_balanced_potential<ConcurrencyTag>(graph, field, harmonic->potential, 0.02, np));
      out.progress_sampler =
          std::make_unique<Scalar_sampler<Large_vector<double>>>(graph, field.normals(), *out.progress, np);
      out.fan = std::make_unique<Map_fan::Fan>(*out.sample, *out.project,
                                               parameters::extend(np).line_progress(std::cref(*out.progress_sampler)));
      return out;
    }
  }
  out.fan = std::make_unique<Map_fan::Fan>(*out.sample, *out.project, np);
  return out;
}

/// Makes `points` ready to be mapped: `compute_direction_field` (with `Guidance::harmonic` unless `guidance`
/// is given, and `guide_weight` map_guide_weight unless given), `find_singularities`, then the field sampler,
/// the MLS projection and the streamline fan over the result, whose progress along the streamlines is the
/// area-balanced harmonic potential unless `line_progress` is given (or there is no harmonic
/// guidance). Every named parameter is passed on: one that several steps read (`neighbor_radius`,
/// `degree_fitting`, `normal_agreement_angle`, `callback`, ...) holds for each of them.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam PointRange a model of \ref PointRange
/// \tparam NamedParameters a sequence of named parameters
/// \param points the surface's points; their normals and directions are written if maps are given
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{guidance}
///     \cgalParamDescription{as in `compute_direction_field` (a `guide` and a `guidance` cannot be combined)}
///     \cgalParamType{`Guidance`}
///     \cgalParamDefault{`Guidance::harmonic`, or `Guidance::none` if a `guide` is given}
///   \cgalParamNEnd
///   \cgalParamNBegin{guide_weight}
///     \cgalParamDescription{as in `compute_direction_field`}
///     \cgalParamType{`double`, nonnegative}
///     \cgalParamDefault{`map_guide_weight` (10)}
///   \cgalParamNEnd
///   \cgalParamNBegin{discontinuities}
///     \cgalParamDescription{the sources and sinks: as in `compute_direction_field`, and the fan's; the
///       singularities within the graph's radius of their spheres are the user's}
///     \cgalParamType{`std::vector<Discontinuity>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
///   \cgalParamNBegin{point_map, normal_map, direction_map, point_is_constrained_map, guide}
///     \cgalParamDescription{as in `compute_direction_field`}
///     \cgalParamType{as there}
///     \cgalParamDefault{as there}
///   \cgalParamNEnd
///   \cgalParamNBegin{neighbor_radius}
///     \cgalParamDescription{the graph's radius (as in `build_neighborhood_graph`), and the support radius of
///       the field sampler, the MLS projection and the progress sampler}
///     \cgalParamType{`double`, positive and finite}
///     \cgalParamDefault{the graph's: `spacing_factor` average spacings; the others follow the graph's
///       radius}
///   \cgalParamNEnd
///   \cgalParamNBegin{spacing_factor, neighbor_count, minimum_neighbors, maximum_graph_bytes}
///     \cgalParamDescription{as in `build_neighborhood_graph`}
///     \cgalParamType{as there}
///     \cgalParamDefault{as there}
///   \cgalParamNEnd
///   \cgalParamNBegin{input_normals, normal_estimator, normal_neighbors, normal_orientation, symmetry_order}
///     \cgalParamDescription{as in `compute_direction_field`}
///     \cgalParamType{as there}
///     \cgalParamDefault{as there}
///   \cgalParamNEnd
///   \cgalParamNBegin{degree_fitting}
///     \cgalParamDescription{as in `compute_direction_field`, and the degree of the MLS projection's
///       polynomial}
///     \cgalParamType{`int`}
///     \cgalParamDefault{2}
///   \cgalParamNEnd
///   \cgalParamNBegin{harmonic_solver, curvature_neighbors, random_seed, field_method, wavefront_order,
///     direction_estimator, number_of_iterations, relaxation_order, update_order, relaxation_radii,
///     energy_tolerance, multiresolution, coarsest_level_points, solver_tolerance, maximum_solver_iterations}
///     \cgalParamDescription{as in `compute_direction_field`}
///     \cgalParamType{as there}
///     \cgalParamDefault{as there}
///   \cgalParamNEnd
///   \cgalParamNBegin{transport_directions, normal_agreement_angle}
///     \cgalParamDescription{as in every step that reads them: the field's computation,
///       `find_singularities`, the `Field_sampler` and (the angle) `area_balanced_potential`}
///     \cgalParamType{`bool`; `double`, in (0, 180]}
///     \cgalParamDefault{`true`; 60}
///   \cgalParamNEnd
///   \cgalParamNBegin{vanishing_fraction, field_interpolation}
///     \cgalParamDescription{the field sampler's, as in `Field_sampler`}
///     \cgalParamType{`double`, in [0, 1); `Field_interpolation`}
///     \cgalParamDefault{0.05; `Field_interpolation::linear`}
///   \cgalParamNEnd
///   \cgalParamNBegin{fan_angles, fan_spacing, maximum_fan_lines, integrator, step_length, maximum_length}
///     \cgalParamDescription{the fan's, as in `Streamline_fan`}
///     \cgalParamType{as there}
///     \cgalParamDefault{64; a quarter of the sampler's radius; `default_maximum_fan_lines` (20,000);
///       `Integrator::rk4`; a quarter of the sampler's radius; 10,000 steps}
///   \cgalParamNEnd
///   \cgalParamNBegin{line_progress}
///     \cgalParamDescription{the fan's progress scalar, as in `Streamline_fan`}
///     \cgalParamType{a callable `double(const dirfield::Point&)`}
///     \cgalParamDefault{with harmonic guidance, the area-balanced potential (smoothing 0.02) sampled by a
///       `Scalar_sampler`; otherwise none (the fraction of each streamline's length)}
///   \cgalParamNEnd
///   \cgalParamNBegin{callback}
///     \cgalParamDescription{passed to the steps of `compute_direction_field` and to the fan, each reporting
///       its own progress from 0 to 1}
///     \cgalParamType{`std::function<bool(double)>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the field with what computing it reported, the sampler, the projection and the fan, and the
///   singularities found
/// \throws Invalid_input what the steps throw (`compute_direction_field`, `Field_sampler`,
///   `MLS_projection`, `area_balanced_potential`, `Scalar_sampler`, `Streamline_fan`)
/// \throws Resource_error if the graph would not fit
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class PointRange,
          class NamedParameters = parameters::Default_named_parameters>
Map_surface prepare_map_surface(PointRange& points, const NamedParameters& np = parameters::default_values()) {
  Map_surface s;
  const auto weighted = [&] {  // np with the map's guide weight unless it has one
    if constexpr (parameters::is_default_parameter<NamedParameters, internal_np::guide_weight_t>::value)
      return parameters::extend(np).guide_weight(map_guide_weight);
    else
      return parameters::extend(np);
  }();
  // Harmonic guidance by default, unless the user gives a guidance or a guide of their own.
  if constexpr (parameters::is_default_parameter<NamedParameters, internal_np::guidance_t>::value &&
                parameters::is_default_parameter<NamedParameters, internal_np::guide_t>::value)
    s.field = std::make_unique<Direction_field_result>(
        compute_direction_field<ConcurrencyTag>(points, weighted.guidance(Guidance::harmonic)));
  else
    s.field = std::make_unique<Direction_field_result>(compute_direction_field<ConcurrencyTag>(points, weighted));
  const std::vector<Discontinuity> discontinuities =
      parameters::value_or(np, internal_np::discontinuities, std::vector<Discontinuity>());
  s.singularities = find_singularities<ConcurrencyTag>(s.field->graph, s.field->field, np);
  for (const Singularity& x : s.singularities)
    if (!at_discontinuity(x, discontinuities, s.field->graph.radius())) s.spurious.push_back(x);
  static_cast<Map_fan&>(s) = build_map_fan<ConcurrencyTag>(s.field->graph, s.field->field,
                                                           s.field->harmonic ? &*s.field->harmonic : nullptr, np);
  return s;
}

}  // namespace dirfield

#endif  // DIRFIELD_PREPARE_MAP_SURFACE_H
