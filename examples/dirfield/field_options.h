// The dirfield program: the field options every field-based command shares (--source, --sink, --directions,
// --random-seed, --radius, --passes, --method, --normals, --symmetry, --guide, --guide-weight), and running the field
// pipeline on a point cloud.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_CLI_FIELD_OPTIONS_H
#define DIRFIELD_CLI_FIELD_OPTIONS_H

#include "cli.h"

#include <optional>

#include <dirfield/Direction_field.h>
#include <dirfield/Discontinuity.h>
#include <dirfield/IO/write_PLY.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/field_analysis.h>
#include <dirfield/Jet_projection.h>
#include <dirfield/MLS_projection.h>
#include <dirfield/harmonic_guidance.h>
#include <dirfield/principal_curvatures.h>
#include <dirfield/propagate_directions.h>
#include <dirfield/relax_directions.h>
#include <dirfield/compute_direction_field.h>
#include <dirfield/estimate_normals.h>
#include <dirfield/smoothest_field.h>
#include <dirfield/trace_streamline.h>

namespace cli {

/// The options, to append to a command's own.
std::vector<Option> field_options();

/// The --orientation option of every command that estimates normals, and its value.
Option orientation_option();
dirfield::Normal_orientation normal_orientation(const Arguments& args);

/// What the field options ask for.
struct Field_setup {
  std::vector<dirfield::Discontinuity> discontinuities;
  std::vector<std::pair<std::size_t, Vector>> directions;  ///< from --directions: (input index, direction)
  std::vector<std::uint8_t> free_direction;                ///< per entry of `directions`
  unsigned random_seed = 0;
  double radius = 0;  ///< 0: the default
  long passes = 10;
  bool estimate_normals = false;
  dirfield::Normal_orientation orientation = dirfield::Normal_orientation::global;
  int symmetry = 1;
  enum class Guide { none, curvature, harmonic } guide = Guide::none;
  double guide_weight = dirfield::default_guide_weight;
  dirfield::Field_method method = dirfield::Field_method::wavefront_relaxation;
};

/// Parses the field options (Usage_error for malformed values; IO_error for an unreadable --directions file).
/// The sources and sinks are --PREFIXsource and --PREFIXsink.
Field_setup parse_field_options(const Arguments& args, std::size_t points, const std::string& prefix = "");

/// A computed field with what the report needs.
struct Field_run {
  dirfield::Neighborhood_graph graph;
  dirfield::Direction_field field;
  dirfield::Propagation_result propagation;  ///< without the wavefront (--method): only dist, Eq. 1's
  dirfield::Relaxation_result relaxation;    ///< --method smoothest: only the energy
  std::optional<dirfield::Harmonic_guidance> harmonic;      ///< with --guide harmonic
  std::optional<dirfield::Principal_curvatures> curvatures;  ///< with --guide curvature
  dirfield::Guide curvature_guide;
  std::vector<dirfield::Singularity> singularities;
  std::size_t spurious = 0;  ///< singularities not at a discontinuity (within its radius plus h)
};

/// Normals (estimated, or the input's), graph, and a field with no direction yet: what every command starts
/// from; reported as stages.
Field_run prepare_samples(Point_cloud& cloud, const Field_setup& setup, Report& report);

/// Normals (estimated, or the input's), graph, guide, initial directions, wavefront, relaxation, singularities;
/// timings and counts go to `report`. The cloud's normals are updated.
Field_run run_field(Point_cloud& cloud, const Field_setup& setup, Report& report);

/// Whether a command with a harmonic method and a field-based one (`other`) uses the harmonic one: `--<option>`
/// if given, else harmonic where the discontinuities are one source and one sink and none of `shaping` (options
/// that only the field-based method reads) is given. Usage errors: an unknown method name, harmonic without
/// one source and one sink, harmonic with an option of `shaping`.
bool harmonic_method(const Arguments& args, const std::string& option, const std::string& other,
                     const std::vector<dirfield::Discontinuity>& discontinuities, const std::vector<std::string>& shaping);

/// The options that shape a direction field (the harmonic methods use none).
const std::vector<std::string>& field_shaping_options();

/// The field's directions, dist and constrained flags, per input point in input order.
struct Field_columns {
  std::vector<Vector> direction;
  std::vector<float> dist;
  std::vector<unsigned char> constrained;
  std::vector<float> k1, k2, potential;  ///< with --guide curvature, --guide harmonic
};
Field_columns field_columns(const Field_run& run);

/// How the tracing commands (polar, streamlines) trace: --step, --integrator, --projection.
struct Tracing_setup {
  dirfield::Integrator integrator = dirfield::Integrator::euler;
  bool jet = false;  ///< --projection jet (else mls)
  double step = 0;   ///< 0: a quarter of the graph's radius
};

/// The tracing options, to append to a command's own; `integrator` is the default one's name.
std::vector<Option> tracing_options(const std::string& integrator);
Tracing_setup parse_tracing_options(const Arguments& args, const std::string& integrator);

/// Calls f with the projection the setup asks for, built on the run's graph and normals.
template <class F>
void with_projection(const Field_run& run, const Tracing_setup& setup, F&& f) {
  if (setup.jet)
    f(dirfield::Jet_projection(run.graph, run.field.normals()));
  else
    f(dirfield::MLS_projection(run.graph, run.field.normals()));
}

/// The named parameters of tracing: the discontinuities, the step and the integrator.
inline auto tracing_parameters(const Field_setup& field, const Tracing_setup& setup, const Field_run& run) {
  return dirfield::parameters::discontinuities(field.discontinuities)
      .step_length(setup.step > 0 ? setup.step : run.graph.radius() / 4)
      .integrator(setup.integrator);
}

/// Writes the cloud as binary PLY with the field's columns (and its guide's: k1 k2, or potential), then
/// `extra` properties (`dirfield::IO::scalar_property` and the like).
template <class... Extra>
void write_field(const std::string& file, Point_cloud& cloud, const Field_columns& c, const Extra&... extra) {
  namespace params = dirfield::parameters;
  const auto write = [&](const auto&... guide) {
    dirfield::IO::write_PLY(
        file, cloud.indices, params::point_map(cloud.point_map()).normal_map(cloud.normal_map()),
        dirfield::IO::vector_property<float>({"dx", "dy", "dz"}, CGAL::make_property_map(c.direction)),
        dirfield::IO::scalar_property<unsigned char>("constrained", CGAL::make_property_map(c.constrained)),
        dirfield::IO::scalar_property<float>("dist", CGAL::make_property_map(c.dist)), guide..., extra...);
  };
  if (!c.k1.empty())
    write(dirfield::IO::scalar_property<float>("k1", CGAL::make_property_map(c.k1)),
          dirfield::IO::scalar_property<float>("k2", CGAL::make_property_map(c.k2)));
  else if (!c.potential.empty())
    write(dirfield::IO::scalar_property<float>("potential", CGAL::make_property_map(c.potential)));
  else
    write();
}

}  // namespace cli

#endif  // DIRFIELD_CLI_FIELD_OPTIONS_H
