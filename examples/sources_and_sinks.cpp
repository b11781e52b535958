// Example: the direction field of the Stanford bunny from a source on top of its head and a sink under its
// front feet, step by step: normals, graph, initial directions, wavefront, relaxation, singularities. Then
// the same with harmonic guidance, which leaves no singularity but the source and the sink. Writes the
// paper's field as PLY and renders both with their singularities (bunny_field.png, bunny_field_guided.png).
//
//   sources_and_sinks [OUT_FOLDER]      (default: the current folder)
//
// The source is at (-0.33, 0.296, 0.13), the sink at (-0.26, -0.49, 0), both with radius 0.05, in the
// coordinates of bunny00.off (y is up, the head at -x).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include <dirfield/Direction_field.h>
#include <dirfield/IO/PNG.h>
#include <dirfield/IO/read_points.h>
#include <dirfield/IO/write_PLY.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/estimate_normals.h>
#include <dirfield/field_analysis.h>
#include <dirfield/harmonic_guidance.h>
#include <dirfield/initial_directions.h>
#include <dirfield/propagate_directions.h>
#include <dirfield/relax_directions.h>
#include <dirfield/render_points.h>

#include <dirfield_data.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/property_map.h>

#include <iostream>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
namespace params = dirfield::parameters;

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? std::string(argv[1]) + "/" : "";
  try {
    // The points, each with a normal, a direction and the wavefront's distance, reached through maps.
    using Sample = std::tuple<Point, Vector, Vector, float>;
    std::vector<Sample> bunny;
    const auto np = params::point_map(CGAL::Nth_of_tuple_property_map<0, Sample>())
                        .normal_map(CGAL::Nth_of_tuple_property_map<1, Sample>())
                        .direction_map(CGAL::Nth_of_tuple_property_map<2, Sample>());
    dirfield::IO::read_points(dirfield_data::file("meshes/bunny00.off"), std::back_inserter(bunny), np);
    for (Sample& s : bunny) std::get<2>(s) = CGAL::NULL_VECTOR;  // no user direction: a zero vector
    dirfield::estimate_normals(bunny, np);

    // The graph every step shares, and an empty field on it.
    const dirfield::Neighborhood_graph graph = dirfield::build_neighborhood_graph(bunny, np);
    dirfield::Direction_field field = dirfield::make_direction_field(bunny, graph, np);

    const std::vector<dirfield::Discontinuity> discontinuities = {
        dirfield::Discontinuity::source(Point(-0.33, 0.296, 0.13), 0.05),
        dirfield::Discontinuity::sink(Point(-0.26, -0.49, 0.0), 0.05)};
    const auto init = dirfield::initialize_directions(bunny, graph, field, np.discontinuities(discontinuities));
    std::cout << "source: " << init.inside_discontinuity[0] << " points, sink: " << init.inside_discontinuity[1]
              << " points\n";

    const auto wave = dirfield::propagate_directions(graph, field);
    auto report = [&](const char* stage, const dirfield::Direction_field& f) {
      const auto singularities = dirfield::find_singularities(graph, f);
      std::cout << stage << ": energy " << dirfield::smoothness_energy(graph, f) << ", " << singularities.size()
                << " singularities (index sum " << dirfield::index_sum(singularities) << "), "
                << dirfield::count_spurious(singularities, discontinuities, graph.radius())
                << " not at the source or the sink\n";
    };
    std::cout << "wavefront: " << wave.resolved << " points directed, " << wave.fallbacks << " fallbacks\n";
    report("after the wavefront", field);
    dirfield::relax_directions(graph, field, params::number_of_iterations(10));
    report("after 10 relaxation passes", field);

    // With harmonic guidance: every point starts from the gradient of the potential that is 0 at the source
    // and 1 at the sink, and relaxation keeps following it.
    dirfield::Direction_field guided = dirfield::make_direction_field(bunny, graph, np);
    const auto harmonic = dirfield::harmonic_guidance(graph, guided, np.discontinuities(discontinuities));
    dirfield::initialize_directions(bunny, graph, guided, np.discontinuities(discontinuities).guide(std::cref(harmonic.guide)));
    report("harmonic gradient", guided);
    dirfield::relax_directions(graph, guided, params::guide(std::cref(harmonic.guide)));
    report("with harmonic guidance, after 10 passes", guided);

    // Write the field back in input order, then as PLY with the wavefront's distance, and render it.
    dirfield::write_directions(bunny, graph, field, np);
    for (dirfield::Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v)
      std::get<3>(bunny[graph.input_index(v)]) = float(wave.dist[v]);
    dirfield::IO::write_PLY(
        out + "bunny_field.ply", bunny, np,
        dirfield::IO::vector_property<float>({"dx", "dy", "dz"}, CGAL::Nth_of_tuple_property_map<2, Sample>()),
        dirfield::IO::scalar_property<float>("dist", CGAL::Nth_of_tuple_property_map<3, Sample>()));

    dirfield::Render_options view;
    view.azimuth = 30;
    view.elevation = 15;
    const std::vector<double> dist(wave.dist.begin(), wave.dist.end());
    view.markers = dirfield::singularity_markers(dirfield::find_singularities(graph, field));
    dirfield::IO::write_PNG(out + "bunny_field.png", dirfield::render_field(graph, field, view, &dist));
    view.markers = dirfield::singularity_markers(dirfield::find_singularities(graph, guided));
    const std::vector<double> potential(harmonic.potential.begin(), harmonic.potential.end());
    dirfield::IO::write_PNG(out + "bunny_field_guided.png", dirfield::render_field(graph, guided, view, &potential));
    std::cout << "wrote " << out << "bunny_field.ply, " << out << "bunny_field.png and " << out
              << "bunny_field_guided.png\n";
  } catch (const std::exception& e) {
    std::cerr << "sources_and_sinks: " << e.what() << "\n";
    return 1;
  }
}
