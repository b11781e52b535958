// The code samples of the user manual (doc/manual.md), compiled and run: each sample lies between
// `//! [name]` markers, and scripts/docs.sh checks that every C++ block of the manual is, line for line,
// one of them. They run on a sphere of 4,000 points made here, so the program needs no data.
//
//   manual_samples [OUT_FOLDER]      (default: a folder in the system's temporary folder)
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include <dirfield/Field_sampler.h>
#include <dirfield/IO/PNG.h>
#include <dirfield/IO/read_exemplar.h>
#include <dirfield/IO/read_points.h>
#include <dirfield/IO/write_PLY.h>
#include <dirfield/MLS_projection.h>
#include <dirfield/Surface_map.h>
#include <dirfield/compute_direction_field.h>
#include <dirfield/estimate_normals.h>
#include <dirfield/field_analysis.h>
#include <dirfield/harmonic_angle.h>
#include <dirfield/harmonic_polar.h>
#include <dirfield/harmonic_guidance.h>
#include <dirfield/harmonic_map.h>
#include <dirfield/initial_directions.h>
#include <dirfield/iso_contours.h>
#include <dirfield/polar_parameterization.h>
#include <dirfield/prepare_map_surface.h>
#include <dirfield/propagate_directions.h>
#include <dirfield/relax_directions.h>
#include <dirfield/render_points.h>
#include <dirfield/smoothest_field.h>
#include <dirfield/synthesize_texture.h>
#include <dirfield/trace_streamline.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/property_map.h>

#include <boost/property_map/function_property_map.hpp>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <iostream>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Point_with_normal = std::pair<Point, Vector>;
namespace params = dirfield::parameters;

namespace {

const auto np = params::point_map(CGAL::First_of_pair_property_map<Point_with_normal>())
                    .normal_map(CGAL::Second_of_pair_property_map<Point_with_normal>());

/// n points spread evenly on the sphere of radius `radius` about the origin (a Fibonacci lattice), with
/// zero normals: the samples estimate them.
std::vector<Point_with_normal> sphere(std::size_t n, double radius) {
  std::vector<Point_with_normal> points;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (std::size_t i = 0; i != n; ++i) {
    const double z = 1 - (2 * double(i) + 1) / double(n), r = std::sqrt(1 - z * z);
    points.push_back({Point(radius * r * std::cos(golden * double(i)), radius * r * std::sin(golden * double(i)), radius * z),
                      CGAL::NULL_VECTOR});
  }
  return points;
}

const std::vector<dirfield::Discontinuity> poles = {dirfield::Discontinuity::source(Point(0, 0, 1), 0.15),
                                                    dirfield::Discontinuity::sink(Point(0, 0, -1), 0.15)};

void graph_sample(std::vector<Point_with_normal>& points) {
  //! [graph]
  const dirfield::Neighborhood_graph graph = dirfield::build_neighborhood_graph(points, np);
  double weight = 0;  // the Gaussian weights around vertex 0
  for (const auto w : graph.neighbors(0)) weight += std::exp(-CGAL::square(graph.edge_length(0, w) / graph.radius()));
  std::cout << "mean degree " << graph.mean_degree() << ", input point of vertex 0: " << graph.input_index(0) << "\n";
  //! [graph]
  std::cout << "graph: radius " << graph.radius() << ", weight around vertex 0: " << weight << "\n";
}

void normals_sample(std::vector<Point_with_normal>& points) {
  //! [normals]
  const dirfield::Normal_estimation_result result = dirfield::estimate_normals(points, np);
  std::cout << result.estimated << " normals, " << result.fallbacks << " fallbacks, "
            << result.components << " components oriented on their own\n";
  //! [normals]
}

void files_sample(const std::vector<Point_with_normal>& points, const std::string& out) {
  //! [files]
  const auto height = boost::make_function_property_map<Point_with_normal>(
      [](const Point_with_normal& s) { return float(s.first.z()); });
  dirfield::IO::write_PLY(out + "/sphere.ply", points, np, dirfield::IO::scalar_property<float>("height", height));
  std::vector<Point_with_normal> again;
  dirfield::IO::read_points(out + "/sphere.ply", std::back_inserter(again), np);
  //! [files]
  std::cout << "files: " << again.size() << " points read back\n";
}

void field_samples(std::vector<Point_with_normal>& points) {
  //! [field in one call]
  const auto field = dirfield::compute_direction_field(points, np.discontinuities(poles));
  const auto v = field.graph.vertex_of_input()[0];  // the vertex of the first point
  std::cout << "energy " << dirfield::smoothness_energy(field.graph, field.field) << "; the first point's direction "
            << field.field.direction(v) << "\n";
  //! [field in one call]

  //! [field step by step]
  const auto graph = dirfield::build_neighborhood_graph(points, np);
  dirfield::Direction_field paper = dirfield::make_direction_field(points, graph, np);
  dirfield::initialize_directions(points, graph, paper, np.discontinuities(poles));
  const auto wave = dirfield::propagate_directions(graph, paper);  // wave.dist: Eq. 1
  const auto relaxed = dirfield::relax_directions(graph, paper, params::number_of_iterations(10));
  //! [field step by step]
  std::cout << "wavefront: " << wave.resolved << " directed; relaxation: energy " << relaxed.energy.front() << " to "
            << relaxed.energy.back() << "\n";

  //! [multiresolution]
  dirfield::Direction_field coarse_to_fine = dirfield::make_direction_field(points, graph, np);
  dirfield::initialize_directions(points, graph, coarse_to_fine, np.discontinuities(poles));
  const auto levels = dirfield::relax_directions(graph, coarse_to_fine, params::multiresolution(true));
  //! [multiresolution]
  std::cout << "multiresolution: " << levels.levels << " levels, energy " << levels.energy.back() << "\n";

  //! [smoothest]
  dirfield::Direction_field smoothest = dirfield::make_direction_field(points, graph, np);
  dirfield::initialize_directions(points, graph, smoothest, np.discontinuities(poles));
  const auto exact = dirfield::smoothest_field(graph, smoothest);
  std::cout << "energy " << exact.energy << ", lower bound " << exact.lower_bound << ", " << exact.iterations
            << " iterations\n";
  //! [smoothest]

  //! [guides]
  dirfield::Direction_field guided = dirfield::make_direction_field(points, graph, np);
  const auto harmonic = dirfield::harmonic_guidance(graph, guided, np.discontinuities(poles));
  dirfield::initialize_directions(points, graph, guided, np.discontinuities(poles).guide(std::cref(harmonic.guide)));
  dirfield::relax_directions(graph, guided, params::guide(std::cref(harmonic.guide)).guide_weight(1.0));
  //! [guides]

  //! [analysis]
  const auto singularities = dirfield::find_singularities(graph, guided);
  std::cout << singularities.size() << " singularities, index sum " << dirfield::index_sum(singularities) << ", "
            << dirfield::count_spurious(singularities, poles, graph.radius()) << " away from the poles\n";
  //! [analysis]
}

void travel_samples(std::vector<Point_with_normal>& points) {
  auto [graph, field] = [&] {
    auto result = dirfield::compute_direction_field(points, np.discontinuities(poles).guidance(dirfield::Guidance::harmonic));
    return std::pair(std::move(result.graph), std::move(result.field));
  }();
  //! [streamline]
  const dirfield::Field_sampler sample(graph, field);
  const dirfield::MLS_projection project(graph, field.normals());
  const dirfield::Streamline line = dirfield::trace_streamline(
      sample, project, Point(1, 0, 0), params::discontinuities(poles).integrator(dirfield::Integrator::rk4));
  std::cout << "a streamline of length " << line.length() << ", ended by " << dirfield::to_string(line.end) << "\n";
  //! [streamline]

  //! [polar]
  const auto polar = dirfield::polar_parameterization(graph, sample, project, params::discontinuities(poles));
  const auto contours = dirfield::iso_contours(sample, project, poles[0], 24, 8, params::discontinuities(poles));
  std::cout << "vertex 0: r " << polar.r[0] << ", theta " << polar.theta[0] << "; " << polar.without_sink
            << " points reach no sink; " << contours.contours.size() << " iso-contours\n";
  //! [polar]

  //! [harmonic angle]
  const auto harmonic = dirfield::harmonic_guidance(graph, field, params::discontinuities(poles));
  const auto angle = dirfield::harmonic_angle(graph, field, params::discontinuities(poles));
  std::cout << "vertex 0: u " << harmonic.potential[0] << ", theta " << angle.theta[0] << "\n";
  //! [harmonic angle]

  //! [harmonic polar]
  const dirfield::Harmonic_polar coordinates = dirfield::harmonic_polar(graph, field, params::discontinuities(poles));
  std::cout << "vertex 0: theta " << coordinates.angle.theta[0] << ", t " << coordinates.t[0] << ", toward the sink "
            << coordinates.potential.guide.direction[0] << "\n";
  //! [harmonic polar]
}

void map_sample(std::vector<Point_with_normal>& a_points, std::vector<Point_with_normal>& b_points) {
  //! [map]
  const std::vector<dirfield::Discontinuity> b_poles = {dirfield::Discontinuity::source(Point(0, 0, 2), 0.3),
                                                        dirfield::Discontinuity::sink(Point(0, 0, -2), 0.3)};
  const dirfield::Map_surface a = dirfield::prepare_map_surface(a_points, np.discontinuities(poles));
  const dirfield::Map_surface b = dirfield::prepare_map_surface(b_points, np.discontinuities(b_poles));
  const dirfield::Surface_map a_to_b(*a.fan, *b.fan);
  const dirfield::Mapped_points m = dirfield::map_points(a_to_b, a_points, np);
  std::vector<double> height_on_b;  // b's values, by the graph's input index
  for (const auto& [p, n] : b_points) height_on_b.push_back(p.z());
  const std::vector<double> height_on_a = dirfield::transfer_attribute(m, b.field->graph, height_on_b, 0.0);
  std::cout << m.unmapped << " unmapped; " << a.spurious.size() + b.spurious.size() << " spurious singularities\n";
  //! [map]
  std::cout << "map: point 0 at height " << a_points[0].first.z() << " gets " << height_on_a[0] << "\n";

  //! [harmonic map]
  const auto chart = [&](std::vector<Point_with_normal>& points, const std::vector<dirfield::Discontinuity>& ds) {
    const dirfield::Neighborhood_graph graph = dirfield::build_neighborhood_graph(points, np);
    const dirfield::Direction_field field = dirfield::make_direction_field(points, graph, np);  // the normals
    return dirfield::harmonic_chart(graph, field, params::discontinuities(ds));
  };
  const dirfield::Harmonic_chart chart_a = chart(a_points, poles), chart_b = chart(b_points, b_poles);
  const dirfield::Mapped_points h = dirfield::map_points(chart_a, chart_b, a_points, np);
  std::cout << "harmonic map: " << h.unmapped << " unmapped, point 0 onto " << h.image[0] << "\n";
  //! [harmonic map]
}

void texture_sample(std::vector<Point_with_normal>& points, const std::string& out) {
  dirfield::IO::Image stripes(32, 32, {240, 220, 160});
  for (int y = 0; y != 32; ++y)
    for (int x = 0; x != 32; ++x)
      if (y % 8 < 3) stripes.rgb[3 * std::size_t(y * 32 + x)] = 90;
  dirfield::IO::write_PNG(out + "/stripes.png", stripes);
  //! [texture]
  auto result = dirfield::compute_direction_field(points, np.discontinuities(poles));
  const dirfield::IO::Image exemplar = dirfield::IO::read_exemplar(out + "/stripes.png");
  const dirfield::Texture_result texture =
      dirfield::synthesize_texture(result.graph, result.field, exemplar, params::random_seed(7));
  std::cout << "texture: " << texture.color.size() << " colors, " << texture.windows_compared << " windows compared\n";
  //! [texture]

  //! [picture]
  dirfield::Render_options view;
  view.azimuth = 30;
  view.elevation = 20;
  view.markers = dirfield::singularity_markers(dirfield::find_singularities(result.graph, result.field));
  dirfield::IO::write_PNG(out + "/sphere_field.png", dirfield::render_field(result.graph, result.field, view));
  //! [picture]
}

void progress_sample(std::vector<Point_with_normal>& points) {
  const auto graph = dirfield::build_neighborhood_graph(points, np);
  dirfield::Direction_field field = dirfield::make_direction_field(points, graph, np);
  dirfield::initialize_directions(points, graph, field, np.discontinuities(poles));
  double shown = 0;
  const auto show = [&](double progress) { shown = progress; };
  //! [progress]
  std::atomic<bool> stop{false};
  const auto relaxed = dirfield::relax_directions(graph, field, dirfield::parameters::number_of_iterations(100)
      .callback([&](double progress) { show(progress); return !stop; }));
  if (relaxed.cancelled) { /* relaxed.passes passes were done */ }
  //! [progress]
  std::cout << "progress: " << relaxed.passes << " passes, the last callback at " << shown << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : (std::filesystem::temp_directory_path() / "dirfield_manual").string();
  try {
    std::filesystem::create_directories(out);
    std::vector<Point_with_normal> points = sphere(4000, 1), larger = sphere(3000, 2);
    normals_sample(points);
    dirfield::estimate_normals(larger, np);
    graph_sample(points);
    files_sample(points, out);
    field_samples(points);
    travel_samples(points);
    map_sample(points, larger);
    texture_sample(points, out);
    progress_sample(points);
    std::cout << "manual_samples: the files are in " << out << "\n";
  } catch (const std::exception& e) {
    std::cerr << "manual_samples: " << e.what() << "\n";
    return 1;
  }
}
