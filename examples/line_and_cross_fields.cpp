// Example: fields with symmetry. A line field (N = 2) on the Stanford bunny that follows its principal
// curvature directions, and a cross field (N = 4) on a sphere grown from one random direction, whose
// 8 singularities of index 1/4 sum to 2. Renders both, singularities marked (red: positive index, blue:
// negative): bunny_lines.png, sphere_cross.png.
//
//   line_and_cross_fields [OUT_FOLDER]      (default: the current folder)
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include <dirfield/IO/PNG.h>
#include <dirfield/IO/read_points.h>
#include <dirfield/estimate_normals.h>
#include <dirfield/field_analysis.h>
#include <dirfield/initial_directions.h>
#include <dirfield/principal_curvatures.h>
#include <dirfield/propagate_directions.h>
#include <dirfield/relax_directions.h>
#include <dirfield/render_points.h>

#include <dirfield_data.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/property_map.h>

#include <iostream>
#include <random>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Point_with_normal = std::pair<Point, Vector>;
namespace params = dirfield::parameters;

namespace {

const auto np = params::point_map(CGAL::First_of_pair_property_map<Point_with_normal>())
                    .normal_map(CGAL::Second_of_pair_property_map<Point_with_normal>());

void print(const char* what, const dirfield::Neighborhood_graph& graph, const dirfield::Direction_field& field) {
  const auto singularities = dirfield::find_singularities(graph, field);
  std::cout << what << ": energy " << dirfield::smoothness_energy(graph, field) << ", " << singularities.size()
            << " singularities, index sum " << dirfield::index_sum(singularities) << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? std::string(argv[1]) + "/" : "";
  try {
    // The bunny's curvature lines: the guide gives every point its direction, relaxation smooths them
    // where the curvature is nearly isotropic (the guide's confidence is low there).
    std::vector<Point_with_normal> bunny;
    dirfield::IO::read_points(dirfield_data::file("meshes/bunny00.off"), std::back_inserter(bunny), np);
    dirfield::estimate_normals(bunny, np);
    const auto graph = dirfield::build_neighborhood_graph(bunny, np);
    auto lines = dirfield::make_direction_field(bunny, graph, np.symmetry_order(2));
    const auto curvatures = dirfield::principal_curvatures(graph, lines);
    const auto guide = curvatures.guide();
    dirfield::initialize_directions(bunny, graph, lines, params::guide(std::cref(guide)));
    dirfield::relax_directions(graph, lines, params::guide(std::cref(guide)).guide_weight(1.));
    print("bunny line field (guide weight 1)", graph, lines);
    std::cout << "  discrepancy to the curvature directions " << dirfield::guide_discrepancy(lines, guide) << "\n";
    dirfield::Render_options view;
    view.azimuth = 30;
    view.elevation = 15;
    view.markers = dirfield::singularity_markers(dirfield::find_singularities(graph, lines));
    dirfield::IO::write_PNG(out + "bunny_lines.png", dirfield::render_field(graph, lines, view));

    // A cross field on 20,000 random points of the unit sphere.
    std::vector<Point_with_normal> sphere;
    std::mt19937_64 rng(3);
    std::normal_distribution<double> gauss;
    while (sphere.size() < 20000) {
      const Vector d(gauss(rng), gauss(rng), gauss(rng));
      const double length = std::sqrt(d.squared_length());
      if (length > 1e-9) sphere.emplace_back(CGAL::ORIGIN + d / length, d / length);
    }
    const auto sphere_graph = dirfield::build_neighborhood_graph(sphere, np);
    auto cross = dirfield::make_direction_field(sphere, sphere_graph, np.symmetry_order(4));
    dirfield::initialize_directions(sphere, sphere_graph, cross, params::random_seed(1u));
    dirfield::propagate_directions(sphere_graph, cross);
    dirfield::relax_directions(sphere_graph, cross, params::number_of_iterations(50));
    print("sphere cross field (50 passes)", sphere_graph, cross);
    const auto singularities = dirfield::find_singularities(sphere_graph, cross);
    for (const auto& s : singularities) std::cout << "  index " << s.index << " at " << s.position << "\n";
    view.markers = dirfield::singularity_markers(singularities);
    view.azimuth = -70;  // toward the singularities, which 50 passes leave on the -x side
    view.elevation = 10;
    dirfield::IO::write_PNG(out + "sphere_cross.png", dirfield::render_field(sphere_graph, cross, view));
    std::cout << "wrote " << out << "bunny_lines.png and " << out << "sphere_cross.png\n";
  } catch (const std::exception& e) {
    std::cerr << "line_and_cross_fields: " << e.what() << "\n";
    return 1;
  }
}
