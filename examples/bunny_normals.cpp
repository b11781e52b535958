// Example: the Stanford bunny's vertices as a point set. Reads them into a CGAL::Point_set_3, estimates
// oriented normals, builds the neighborhood graph that every later algorithm shares, and writes a PLY.
//
//   bunny_normals [IN [OUT.ply]]     (default IN: the bunny from scripts/get-data.sh)
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include <dirfield/IO/read_points.h>
#include <dirfield/IO/write_PLY.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/estimate_normals.h>

#include <dirfield_data.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Point_set_3.h>

#include <iostream>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_set = CGAL::Point_set_3<Kernel::Point_3>;
namespace params = dirfield::parameters;

int main(int argc, char** argv) {
  const std::string in = argc > 1 ? argv[1] : dirfield_data::file("meshes/bunny00.off");
  const std::string out = argc > 2 ? argv[2] : "bunny_normals.ply";
  try {
    Point_set points;
    dirfield::IO::read_point_set(in, points);
    std::cout << in << ": " << points.size() << " points\n";

    // The point set's own maps are used directly; a normal map is added for the estimate.
    if (!points.has_normal_map()) points.add_normal_map();
    const auto normals = dirfield::estimate_normals(points, points.parameters());
    std::cout << "normals: " << normals.estimated << " estimated, " << normals.components << " part(s), "
              << normals.closed_components << " closed\n";

    // Built once, used by every later stage: neighbors within 4 average spacings.
    const dirfield::Neighborhood_graph graph = dirfield::build_neighborhood_graph(points, points.parameters());
    std::cout << "graph: radius " << graph.radius() << ", " << graph.mean_degree() << " neighbors per point, "
              << graph.connected_components().count() << " component(s), " << graph.memory_bytes() / 1024
              << " KiB\n";

    dirfield::IO::write_PLY(out, points, points.parameters());
    std::cout << "wrote " << out << "\n";
  } catch (const std::exception& e) {
    std::cerr << "bunny_normals: " << e.what() << "\n";
    return 1;
  }
}
