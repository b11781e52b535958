// Example: the paper's Figure 5 on the Stanford bunny. Polar coordinates around a source on top of its
// head (a sink under its front feet), from a harmonically guided field: streamlines at 24 equal angles from
// the source and 8 iso-contours of equal distance, rendered over the bunny colored by that distance, and
// written as OBJ polylines.
//
//   bunny_polar [OUT_FOLDER]      (default: the current folder): bunny_polar.png, bunny_polar.obj
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include <dirfield/Field_sampler.h>
#include <dirfield/IO/PNG.h>
#include <dirfield/IO/read_points.h>
#include <dirfield/IO/write_OBJ.h>
#include <dirfield/MLS_projection.h>
#include <dirfield/estimate_normals.h>
#include <dirfield/harmonic_guidance.h>
#include <dirfield/initial_directions.h>
#include <dirfield/iso_contours.h>
#include <dirfield/polar_parameterization.h>
#include <dirfield/relax_directions.h>
#include <dirfield/render_points.h>

#include <dirfield_data.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/property_map.h>

#include <iostream>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Point_with_normal = std::pair<Point, Vector>;
namespace params = dirfield::parameters;

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? std::string(argv[1]) + "/" : "";
  try {
    const auto np = params::point_map(CGAL::First_of_pair_property_map<Point_with_normal>())
                        .normal_map(CGAL::Second_of_pair_property_map<Point_with_normal>());
    std::vector<Point_with_normal> bunny;
    dirfield::IO::read_points(dirfield_data::file("meshes/bunny00.off"), std::back_inserter(bunny), np);
    dirfield::estimate_normals(bunny, np);
    const auto graph = dirfield::build_neighborhood_graph(bunny, np);
    auto field = dirfield::make_direction_field(bunny, graph, np);
    const std::vector<dirfield::Discontinuity> discontinuities = {
        dirfield::Discontinuity::source(Point(-0.33, 0.296, 0.13), 0.05).with_reference(Vector(0, 0, 1)),
        dirfield::Discontinuity::sink(Point(-0.26, -0.49, 0.0), 0.05)};
    const auto harmonic = dirfield::harmonic_guidance(graph, field, np.discontinuities(discontinuities));
    dirfield::initialize_directions(bunny, graph, field, np.discontinuities(discontinuities).guide(std::cref(harmonic.guide)));
    dirfield::relax_directions(graph, field, params::guide(std::cref(harmonic.guide)));

    const dirfield::Field_sampler sample(graph, field);
    const dirfield::MLS_projection project(graph, field.normals());
    const auto polar = dirfield::polar_parameterization(graph, sample, project, params::discontinuities(discontinuities));
    std::cout << "polar coordinates: " << polar.traced_points << " of " << graph.number_of_vertices()
              << " points traced; " << polar.without_source << " reach no source, " << polar.without_sink << " no sink\n";
    const auto contours = dirfield::iso_contours(sample, project, discontinuities[0], 24, 8,
                                                 params::discontinuities(discontinuities).integrator(dirfield::Integrator::rk4));
    std::cout << "iso-contours at distances " << contours.distances.front() << " to " << contours.distances.back() << "\n";

    dirfield::Render_options view;
    view.azimuth = -60;
    view.elevation = 30;
    view.streak_length = -1;  // the streamlines show the field
    std::vector<dirfield::IO::OBJ_polyline> obj;
    for (const auto& s : contours.streamlines) {
      view.polylines.push_back({s.points, false, {245, 245, 245}});
      obj.push_back({&s.points, false});
    }
    for (const auto& pieces : contours.contours)
      for (const auto& piece : pieces) {
        view.polylines.push_back({piece.points, piece.closed, {200, 30, 30}});
        obj.push_back({&piece.points, piece.closed});
      }
    const std::vector<double> r(polar.r.begin(), polar.r.end());
    dirfield::IO::write_PNG(out + "bunny_polar.png", dirfield::render_field(graph, field, view, &r));
    dirfield::IO::write_OBJ_polylines(out + "bunny_polar.obj", obj);
    std::cout << "wrote " << out << "bunny_polar.png and " << out << "bunny_polar.obj\n";
  } catch (const std::exception& e) {
    std::cerr << "bunny_polar: " << e.what() << "\n";
    return 1;
  }
}
