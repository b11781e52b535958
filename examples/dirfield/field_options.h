// The dirfield program: the field options every field-based command shares (--source, --sink, --directions,
// --random-seed, --radius, --passes, --normals, --symmetry, --guide, --guide-weight), and running the field
// pipeline on a point cloud.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_CLI_FIELD_OPTIONS_H
#define DIRFIELD_CLI_FIELD_OPTIONS_H

#include "cli.h"

#include <optional>

#include <dirfield/Direction_field.h>
#include <dirfield/Discontinuity.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/field_analysis.h>
#include <dirfield/harmonic_guidance.h>
#include <dirfield/principal_curvatures.h>
#include <dirfield/propagate_directions.h>
#include <dirfield/relax_directions.h>

namespace cli {

/// The options, to append to a command's own.
std::vector<Option> field_options();

/// What the field options ask for.
struct Field_setup {
  std::vector<dirfield::Discontinuity> discontinuities;
  std::vector<std::pair<std::size_t, Vector>> directions;  ///< from --directions: (input index, direction)
  std::vector<std::uint8_t> free_direction;                ///< per entry of `directions`
  unsigned random_seed = 0;
  double radius = 0;  ///< 0: the default
  long passes = 10;
  bool estimate_normals = false;
  int symmetry = 1;
  enum class Guide { none, curvature, harmonic } guide = Guide::none;
  double guide_weight = dirfield::default_guide_weight;
};

/// Parses the field options (Usage_error for malformed values; IO_error for an unreadable --directions file).
Field_setup parse_field_options(const Arguments& args, std::size_t points);

/// A computed field with what the report needs.
struct Field_run {
  dirfield::Neighborhood_graph graph;
  dirfield::Direction_field field;
  dirfield::Propagation_result propagation;
  dirfield::Relaxation_result relaxation;
  std::optional<dirfield::Harmonic_guidance> harmonic;      ///< with --guide harmonic
  std::optional<dirfield::Principal_curvatures> curvatures;  ///< with --guide curvature
  dirfield::Guide curvature_guide;
  std::vector<dirfield::Singularity> singularities;
  std::size_t spurious = 0;  ///< singularities not at a discontinuity (within its radius plus h)
};

/// Normals (estimated, or the input's), graph, guide, initial directions, wavefront, relaxation, singularities;
/// timings and counts go to `report`. The cloud's normals are updated.
Field_run run_field(Point_cloud& cloud, const Field_setup& setup, Report& report);

/// The field's directions, dist and constrained flags, per input point in input order.
struct Field_columns {
  std::vector<Vector> direction;
  std::vector<float> dist;
  std::vector<unsigned char> constrained;
  std::vector<float> k1, k2, potential;  ///< with --guide curvature, --guide harmonic
};
Field_columns field_columns(const Field_run& run);

}  // namespace cli

#endif  // DIRFIELD_CLI_FIELD_OPTIONS_H
