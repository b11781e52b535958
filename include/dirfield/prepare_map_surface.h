// dirfield: one surface made ready to be mapped (see Surface_map.h), for users who do not care about the
// steps.
//
//   dirfield::Map_surface bunny = dirfield::prepare_map_surface(points, np.discontinuities(ds));
//   dirfield::Map_surface sphere = dirfield::prepare_map_surface(sphere_points, np.discontinuities(poles));
//   dirfield::Surface_map map(*bunny.fan, *sphere.fan);
//
// Runs `compute_direction_field` (with `Guidance::harmonic` unless `guidance` says otherwise: a map needs
// a field with no singularity but the user's; and with `guide_weight` 10 unless given, so that the field
// stays as close to the potential's gradient as that is to the truth: on 20k unit-sphere samples 0.24
// degrees from the meridians within 30 degrees of the poles, against 0.56 with weight 1, and with weight 1
// the bunny's round trip fell to 99.55%), looks for singularities, and builds the field sampler, the
// MLS projection and the streamline fan over the result (every named parameter is passed on). With
// harmonic guidance the fan's progress along its streamlines is the harmonic potential relabeled toward
// the share of the area below each level (`area_balanced_potential`, sampled by a Scalar_sampler;
// `line_progress` overrides it): one scalar for every streamline, so that neighbors compare at the
// potential's level sets, labeled so that two samplings agree on them (sphere onto sphere: the largest
// error 0.85% of the radius against 1.05% with the potential itself, and 1.4% against 9.6% with two sources
// and two sinks; 0.73% and 0.76% now, with the reading circle in source radii and the saddles' discs, see
// Streamline_fan.h and Surface_map.h). With the length fraction instead (the paper's t), streamlines that
// run into a protrusion, such as the bunny's ears, are much longer than their neighbors and the map folds
// there: on the bunny it flipped 1.1% of the triangles against 0.02% (none now, with the smooth weights of
// Scalar_sampler.h). The singularities outside the discontinuities (beyond the
// graph's radius from their spheres) are kept in `spurious`: a map is bijective only if there are none, so
// callers should report them.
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

/// One surface made ready to be mapped by a `Surface_map`: its direction field, with the field sampler, the
/// MLS projection and the streamline fan over it, and the singularities found in the field.
struct Map_surface {
  using Fan = Streamline_fan<Field_sampler, MLS_projection>;  ///< the type of `fan`

  // Held by pointer: each refers to the ones before it, and a move must not change their addresses.
  std::unique_ptr<Direction_field_result> field;  ///< the graph, the field and what computing them reported
  std::unique_ptr<Field_sampler> sample;    ///< the field sampler over the field
  std::unique_ptr<MLS_projection> project;  ///< the MLS projection onto the points' surface
  /// with harmonic guidance: the area-balanced potential (area_balanced_potential.h), per point
  std::unique_ptr<internal::Large_vector<double>> progress;
  std::unique_ptr<Scalar_sampler<internal::Large_vector<double>>> progress_sampler;  ///< `progress` anywhere
  std::unique_ptr<Fan> fan;  ///< the streamline fan from the sources, what a `Surface_map` is built from
  std::vector<Singularity> singularities;  ///< all that were found, the user's discontinuities included
  std::vector<Singularity> spurious;       ///< those away from every discontinuity
};

/// The guide weight `prepare_map_surface` relaxes with unless `guide_weight` is given.
constexpr double map_guide_weight = 10;

/// Makes `points` ready to be mapped: `compute_direction_field` (with `Guidance::harmonic` unless `guidance`
/// is given, and `guide_weight` map_guide_weight unless given), `find_singularities`, then the field sampler,
/// the MLS projection and the streamline fan over the result, whose progress along the streamlines is the
/// area-balanced harmonic potential unless `line_progress` is given (or there is no harmonic
/// guidance). Every named parameter is passed on.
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
  if constexpr (parameters::is_default_parameter<NamedParameters, internal_np::guidance_t>::value)
    s.field = std::make_unique<Direction_field_result>(
        compute_direction_field<ConcurrencyTag>(points, weighted.guidance(Guidance::harmonic)));
  else
    s.field = std::make_unique<Direction_field_result>(compute_direction_field<ConcurrencyTag>(points, weighted));
  const std::vector<Discontinuity> discontinuities =
      parameters::value_or(np, internal_np::discontinuities, std::vector<Discontinuity>());
  s.singularities = find_singularities<ConcurrencyTag>(s.field->graph, s.field->field, np);
  for (const Singularity& x : s.singularities)
    if (!at_discontinuity(x, discontinuities, s.field->graph.radius())) s.spurious.push_back(x);
  s.sample = std::make_unique<Field_sampler>(s.field->graph, s.field->field, np);
  s.project = std::make_unique<MLS_projection>(s.field->graph, s.field->field.normals(), np);
  if constexpr (parameters::is_default_parameter<NamedParameters, internal_np::line_progress_t>::value) {
    if (s.field->harmonic) {
      s.progress = std::make_unique<internal::Large_vector<double>>(
          area_balanced_potential<ConcurrencyTag>(s.field->graph, s.field->field, s.field->harmonic->potential, 0.02, np));
      s.progress_sampler = std::make_unique<Scalar_sampler<internal::Large_vector<double>>>(
          s.field->graph, s.field->field.normals(), *s.progress, np);
      s.fan = std::make_unique<Map_surface::Fan>(*s.sample, *s.project,
                                                 parameters::extend(np).line_progress(std::cref(*s.progress_sampler)));
      return s;
    }
  }
  s.fan = std::make_unique<Map_surface::Fan>(*s.sample, *s.project, np);
  return s;
}

}  // namespace dirfield

#endif  // DIRFIELD_PREPARE_MAP_SURFACE_H
