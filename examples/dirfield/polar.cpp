// dirfield polar IN OUT.ply: polar coordinates around the sources and sinks: harmonic ones (harmonic_polar.h)
// with one source and one sink, else (or with --polar-method traced) along the field's streamlines
// (polar_parameterization.h).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands.h"
#include "field_options.h"

#include <dirfield/Field_sampler.h>
#include <dirfield/harmonic_polar.h>
#include <dirfield/initial_directions.h>
#include <dirfield/polar_parameterization.h>

#include <iostream>

namespace cli {
namespace {

/// The options only the traced coordinates read: those shaping the field and the tracing ones.
std::vector<std::string> traced_only_options() {
  std::vector<std::string> names = field_shaping_options();
  for (const Option& o : tracing_options("euler")) names.push_back(o.name);
  return names;
}

/// Harmonic polar coordinates in the shape of traced ones: theta and t of `harmonic_polar`, r the shortest
/// path through the graph from the source's disc (plus its radius; inside it, the distance to the center),
/// every point joining the one source to the one sink. The field: the discs' directions, the potential's gradient elsewhere.
dirfield::Polar_coordinates harmonic_coordinates(Point_cloud& cloud, const Field_setup& setup, Field_run& run, Report& report) {
  namespace params = dirfield::parameters;
  report.stage("harmonic_polar");
  dirfield::Harmonic_polar_field harmonic = about_input(cloud, [&] {
    return dirfield::harmonic_polar_field(cloud.indices, run.graph, run.field,
                                          params::point_map(cloud.point_map()).discontinuities(setup.discontinuities));
  });
  run.propagation.dist = std::move(harmonic.dist);
  run.harmonic = std::move(harmonic.polar.potential);
  return std::move(harmonic.coordinates);
}

/// The paper's polar coordinates: every point's streamline traced back to a source and on to a sink.
dirfield::Polar_coordinates traced_coordinates(Point_cloud& cloud, const Field_setup& setup, const Tracing_setup& tracing,
                                               const Field_run& run, Report& report) {
  report.stage("polar");
  const dirfield::Field_sampler sample(run.graph, run.field);
  dirfield::Polar_coordinates polar;
  about_input(cloud, [&] {
    with_projection(run, tracing, [&](const auto& project) {
      polar = dirfield::polar_parameterization(run.graph, sample, project, tracing_parameters(setup, tracing, run).callback(report.progress()));
    });
  });
  report.count("polar_traced_points", double(polar.traced_points));
  report.count("points_without_source", double(polar.without_source));
  report.count("points_without_sink", double(polar.without_sink));
  return polar;
}

int run_polar_command(const Arguments& args) {
  const Thread_limit threads(args.integer("threads", 0, 0, 1024));
  Report report;
  report.stage("read");
  Point_cloud cloud = read_point_cloud(args.positional[0]);
  const Field_setup setup = parse_field_options(args, cloud.points.size());
  const Tracing_setup tracing = parse_tracing_options(args, "euler");
  if (setup.discontinuities.empty()) throw Usage_error("polar needs at least one --source or --sink");
  const bool harmonic = harmonic_method(args, "polar-method", "traced", setup.discontinuities, traced_only_options());
  Field_run run = harmonic ? prepare_samples(cloud, setup, report) : run_field(cloud, setup, report);
  const dirfield::Polar_coordinates polar =
      harmonic ? harmonic_coordinates(cloud, setup, run, report) : traced_coordinates(cloud, setup, tracing, run, report);

  report.stage("write");
  const std::size_t n = run.graph.number_of_vertices();
  std::vector<float> r(n), theta(n), t(n);
  std::vector<std::int32_t> source(n), sink(n);
  for (dirfield::Neighborhood_graph::Vertex v = 0; v != n; ++v) {
    const std::size_t i = run.graph.input_index(v);
    r[i] = polar.r[v];
    theta[i] = polar.theta[v];
    t[i] = polar.t[v];
    source[i] = polar.source[v];
    sink[i] = polar.sink[v];
  }
  write_field(args.positional[1], cloud, field_columns(run),
              dirfield::IO::scalar_property<float>("r", CGAL::make_property_map(r)),
              dirfield::IO::scalar_property<float>("theta", CGAL::make_property_map(theta)),
              dirfield::IO::scalar_property<float>("t", CGAL::make_property_map(t)),
              dirfield::IO::scalar_property<std::int32_t>("source", CGAL::make_property_map(source)),
              dirfield::IO::scalar_property<std::int32_t>("sink", CGAL::make_property_map(sink)));
  report.end_stage();
  if (harmonic)
    std::cout << "polar: " << n << " points, harmonic coordinates\n";
  else
    std::cout << "polar: " << n << " points, " << polar.traced_points << " traced; " << polar.without_source
              << " reach no source, " << polar.without_sink << " no sink\n";
  finish(report, args, threads, n);
  return 0;
}

}  // namespace

const Command& polar_command() {
  std::vector<Option> options = field_options();
  for (Option& o : tracing_options("euler, the paper's")) options.push_back(o);
  options.push_back({"polar-method", "harmonic|traced",
                     "harmonic coordinates (default with one source and one sink and no option shaping the field or "
                     "its tracing: two sparse solves) or traced streamlines (the paper's; any sources and sinks)"});
  static const Command command{
      "polar",
      {"IN", "OUT.ply"},
      "Polar coordinates around the sources and sinks. With one source and one sink, by default: theta, the\n"
      "angle conjugate to the harmonic potential, and t, that potential balanced by area (harmonic_polar.h);\n"
      "r is the shortest path from the source through the neighborhood graph, and the field written is the\n"
      "potential's gradient. Otherwise (several sources or sinks, --polar-method traced, or an option that\n"
      "shapes the field or its tracing) it computes the field (as 'field' does), then traces every point's\n"
      "streamline back to a source and on to a sink: r its length from the source, theta the angle at the\n"
      "source, t upstream / whole length. Writes the field's properties plus r, theta, t and the source and\n"
      "sink reached (indices in the order given; -1 where none) per input point. Use --guide harmonic for a\n"
      "traced field whose streamlines all run from the sources to the sinks.",
      options,
      run_polar_command};
  return command;
}

}  // namespace cli
