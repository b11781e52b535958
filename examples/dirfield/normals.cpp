// dirfield normals IN OUT.ply: estimates oriented normals (jet fitting, then spanning-tree orientation).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands.h"

#include <dirfield/IO/write_PLY.h>
#include <dirfield/estimate_normals.h>

#include <iostream>

namespace cli {
namespace {

int run_normals(const Arguments& args) {
  const Thread_limit threads(args.integer("threads", 0, 0, 1024));
  const long k = args.integer("k", dirfield::default_normal_neighbors, 3, 1000);
  const bool ascii = args.has("ascii");
  Report report;
  report.stage("read");
  Point_cloud cloud = read_point_cloud(args.positional[0]);
  report.stage("normals");
  const auto np = dirfield::parameters::point_map(cloud.point_map()).normal_map(cloud.normal_map());
  const dirfield::Normal_estimation_result result = about_input(cloud, [&] {
    return dirfield::estimate_normals(cloud.indices, np.normal_neighbors(unsigned(k)));
  });
  report.stage("write");
  dirfield::IO::write_PLY(args.positional[1], cloud.indices, np.use_binary_mode(!ascii));
  report.end_stage();

  std::cout << "normals: " << result.estimated << " estimated (k = " << k << "), " << result.oriented_by_mst
            << " oriented from the highest point";
  if (result.extra_components)
    std::cout << ", " << result.points_in_extra_components << " in " << result.extra_components
              << " further components oriented separately";
  if (result.fallbacks) std::cout << ", " << result.fallbacks << " degenerate fits set to +z";
  std::cout << "\n";
  report.count("k", double(k));
  report.count("oriented_by_mst", double(result.oriented_by_mst));
  report.count("extra_components", double(result.extra_components));
  report.count("points_in_extra_components", double(result.points_in_extra_components));
  report.count("fallbacks", double(result.fallbacks));
  finish(report, args, threads, cloud.points.size());
  return 0;
}

}  // namespace

const Command& normals_command() {
  static const Command command{
      "normals",
      {"IN", "OUT.ply"},
      "Estimates an oriented unit normal per point (CGAL's jet fitting over the K nearest points, oriented by\n"
      "a minimum spanning tree; outward on closed surfaces) and writes x y z nx ny nz. Normals in IN are ignored.",
      {{"k", "K", "neighbors for fitting and orientation (default 18)"},
       {"ascii", "", "write ASCII PLY instead of binary"}},
      run_normals};
  return command;
}

}  // namespace cli
