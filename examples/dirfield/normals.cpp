// dirfield normals IN OUT.ply: estimates oriented normals (jet fitting, then a global orientation).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands.h"
#include "field_options.h"

#include <dirfield/IO/write_PLY.h>
#include <dirfield/estimate_normals.h>

#include <iostream>

namespace cli {
namespace {

int run_normals(const Arguments& args) {
  const Thread_limit threads(args.integer("threads", 0, 0, 1024));
  const long k = args.integer("k", dirfield::default_normal_neighbors, 3, 1000);
  const bool ascii = args.has("ascii");
  const dirfield::Normal_orientation orientation = normal_orientation(args);
  Report report;
  report.stage("read");
  Point_cloud cloud = read_point_cloud(args.positional[0]);
  report.stage("normals");
  const auto np = dirfield::parameters::point_map(cloud.point_map()).normal_map(cloud.normal_map());
  const dirfield::Normal_estimation_result result = about_input(cloud, [&] {
    return dirfield::estimate_normals(cloud.indices, np.normal_neighbors(unsigned(k)).normal_orientation(orientation));
  });
  report.stage("write");
  dirfield::IO::write_PLY(args.positional[1], cloud.indices, np.use_binary_mode(!ascii));
  report.end_stage();

  std::cout << "normals: " << result.estimated << " estimated (k = " << k << "), " << result.components
            << " part(s) oriented";
  if (orientation == dirfield::Normal_orientation::global)
    std::cout << ", " << result.closed_components << " closed, " << result.turned_inside_out
              << " region(s) turned by their winding number";
  if (result.fallbacks) std::cout << ", " << result.fallbacks << " degenerate fits set to +z";
  std::cout << "\n";
  if (result.fallbacks > 0)
    warn(std::to_string(result.fallbacks) + " of " + std::to_string(cloud.points.size()) +
         " points got the normal +z: their neighbors are equal or on a line, with no tangent plane to fit");
  report.count("k", double(k));
  report.count("components", double(result.components));
  report.count("closed_components", double(result.closed_components));
  report.count("turned_inside_out", double(result.turned_inside_out));
  report.count("oriented_by_mst", double(result.oriented_by_mst));
  report.count("fallbacks", double(result.fallbacks));
  finish(report, args, threads, cloud.points.size());
  return 0;
}

}  // namespace

const Command& normals_command() {
  static const Command command{
      "normals",
      {"IN", "OUT.ply"},
      "Estimates an oriented unit normal per point (CGAL's jet fitting over the K nearest points, all oriented\n"
      "at once; outward on closed surfaces) and writes x y z nx ny nz. Normals in IN are ignored.",
      {{"k", "K", "neighbors for fitting and orientation (default 18)"},
       orientation_option(),
       {"ascii", "", "write ASCII PLY instead of binary"}},
      run_normals};
  return command;
}

}  // namespace cli
