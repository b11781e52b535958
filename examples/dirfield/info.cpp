// dirfield info IN: what a point set is like (size, extent, spacing, connectivity at the default radius).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands.h"

#include <dirfield/Neighborhood_graph.h>

#include <CGAL/bounding_box.h>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace cli {
namespace {

int run_info(const Arguments& args) {
  const Thread_limit threads(args.integer("threads", 0, 0, 1024));
  const double factor = args.real("spacing-factor", dirfield::default_spacing_factor, 1e-3, 1e3);
  Report report;
  report.stage("read");
  const Point_cloud cloud = read_point_cloud(args.positional[0]);
  report.stage("graph");
  const auto graph = about_input(cloud, [&] {
    return dirfield::build_neighborhood_graph(
        cloud.indices, dirfield::parameters::point_map(cloud.point_map()).spacing_factor(factor));
  });
  report.stage("components");
  const dirfield::Graph_components components = graph.connected_components();
  report.end_stage();

  const auto box = CGAL::bounding_box(cloud.points.begin(), cloud.points.end());
  const double diagonal = std::sqrt(CGAL::squared_distance(box.min(), box.max()));
  const std::size_t largest = *std::max_element(components.size.begin(), components.size.end());
  std::cout << "file: " << cloud.filename << "\npoints: " << cloud.points.size()
            << "\nnormals: " << (cloud.has_normals ? "in the file" : "none") << "\nbounding box: (" << box.min()
            << ") to (" << box.max() << ")\ndiagonal: " << diagonal << "\naverage spacing: " << graph.radius() / factor
            << "\ndefault radius: " << graph.radius() << " (" << factor << " average spacings)"
            << "\nmean neighbors: " << graph.mean_degree() << "\ncomponents: " << components.count()
            << " (largest " << largest << " points)\n";

  report.count("has_normals", cloud.has_normals);
  report.count("diagonal", diagonal);
  report.count("average_spacing", graph.radius() / factor);
  report.count("radius", graph.radius());
  report.count("mean_neighbors", graph.mean_degree());
  report.count("components", double(components.count()));
  report.count("largest_component", double(largest));
  finish(report, args, threads, cloud.points.size());
  return 0;
}

}  // namespace

const Command& info_command() {
  static const Command command{
      "info",
      {"IN"},
      "Prints the point count, bounding box, average spacing, and the connected components of the neighborhood\n"
      "graph at the default radius. IN is a PLY, OFF, XYZ or PWN file.",
      {{"spacing-factor", "F", "the radius in average spacings (default 4)"}},
      run_info};
  return command;
}

}  // namespace cli
