// dirfield polar IN OUT.ply: polar coordinates around the sources and sinks (see polar_parameterization.h).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands.h"
#include "field_options.h"

#include <dirfield/Field_sampler.h>
#include <dirfield/polar_parameterization.h>

#include <iostream>

namespace cli {
namespace {

int run_polar_command(const Arguments& args) {
  const Thread_limit threads(args.integer("threads", 0, 0, 1024));
  Report report;
  report.stage("read");
  Point_cloud cloud = read_point_cloud(args.positional[0]);
  const Field_setup setup = parse_field_options(args, cloud.points.size());
  const Tracing_setup tracing = parse_tracing_options(args, "euler");
  if (setup.discontinuities.empty()) throw Usage_error("polar needs at least one --source or --sink");
  const Field_run run = run_field(cloud, setup, report);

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
  std::cout << "polar: " << n << " points, " << polar.traced_points << " traced; " << polar.without_source
            << " reach no source, " << polar.without_sink << " no sink\n";
  finish(report, args, threads, n);
  return 0;
}

}  // namespace

const Command& polar_command() {
  std::vector<Option> options = field_options();
  for (Option& o : tracing_options("euler, the paper's")) options.push_back(o);
  static const Command command{
      "polar",
      {"IN", "OUT.ply"},
      "Polar coordinates around the sources and sinks: computes the field (as 'field' does), then traces\n"
      "every point's streamline back to a source and on to a sink. Writes the field's properties plus\n"
      "r (distance from the source), theta (angle at the source), t (upstream / whole length), and the\n"
      "source and sink reached (indices in the order given, sources first; -1 where none) per input point.\n"
      "Use --guide harmonic for a field whose streamlines all run from the sources to the sinks.",
      options,
      run_polar_command};
  return command;
}

}  // namespace cli
