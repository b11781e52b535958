// dirfield field IN OUT.ply: the paper's direction field (sources and sinks, wavefront, relaxation), with
// a symmetry and a guide.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands.h"
#include "field_options.h"

#include <iostream>

namespace cli {
namespace {

int run_field_command(const Arguments& args) {
  const Thread_limit threads(args.integer("threads", 0, 0, 1024));
  Report report;
  report.stage("read");
  Point_cloud cloud = read_point_cloud(args.positional[0]);
  const Field_setup setup = parse_field_options(args, cloud.points.size());
  const Field_run run = run_field(cloud, setup, report);
  const Field_columns columns = field_columns(run);

  report.stage("write");
  write_field(args.positional[1], cloud, columns);
  report.end_stage();

  std::cout << "field: " << cloud.points.size() << " points, h = " << run.graph.radius() << "; energy ";
  if (setup.method == dirfield::Field_method::wavefront_relaxation)
    std::cout << run.relaxation.energy.front() << " after the wavefront (" << run.propagation.seeds
              << " initially directed, " << run.propagation.fallbacks << " fallbacks), ";
  std::cout << run.relaxation.energy.back()
            << (setup.method == dirfield::Field_method::smoothest ? " (exact smoothest field)"
                                                                   : " after " + std::to_string(run.relaxation.passes) + " passes")
            << "; " << run.singularities.size() << " singularities (index sum " << dirfield::index_sum(run.singularities)
            << ", " << run.spurious << " not at a discontinuity)\n";
  finish(report, args, threads, cloud.points.size());
  return 0;
}

}  // namespace

const Command& field_command() {
  static const Command command{
      "field",
      {"IN", "OUT.ply"},
      "Computes the direction field of the paper: directions from sources and sinks (and --directions),\n"
      "grown by the wavefront, then relaxed (or, with --method, by multiresolution relaxation or the exact\n"
      "smoothest field). Writes x y z nx ny nz dx dy dz constrained dist per input point,\n"
      "and k1 k2 with --guide curvature, potential with --guide harmonic. With a guide, every point starts\n"
      "from the guide's direction and relaxation follows it. With no option, each connected part grows from\n"
      "one random direction. With --symmetry 2 or 4, dx dy dz is one of the 2 or 4 directions.",
      field_options(),
      run_field_command};
  return command;
}

}  // namespace cli
