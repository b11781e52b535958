// Benchmark: the direction field's stages (initial directions, the wavefront, 10 relaxation passes, harmonic
// guidance, principal curvatures), with the graph build and CGAL's plain k-nearest queries over the same
// points for scale.
//
//   field [--quick]     one JSON object per line: one per input and radius
//
// Inputs: 1M uniform random unit-sphere samples with exact normals, a source and a sink at the poles (radius
// 0.1), at radius 8/sqrt(n) (16 neighbors) and at the default radius; the bunny's vertices with estimated
// normals, a source on the head and a sink under the feet. --quick: 100k sphere samples and the bunny.
#include "bench_common.h"

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/estimate_normals.h>
#include <dirfield/initial_directions.h>
#include <dirfield/harmonic_guidance.h>
#include <dirfield/principal_curvatures.h>
#include <dirfield/propagate_directions.h>
#include <dirfield/relax_directions.h>

#include <dirfield_data.h>

#include <CGAL/property_map.h>

#include <cstring>
#include <optional>

namespace {

namespace params = dirfield::parameters;
using bench::Point;
using Vector = dirfield::internal::Vector;

void run(const std::string& name, const std::vector<Point>& points, const std::vector<Vector>& normals,
         const std::vector<dirfield::Discontinuity>& discontinuities, double radius) {
  std::vector<std::size_t> ids(points.size());
  std::iota(ids.begin(), ids.end(), std::size_t(0));
  auto normal_copy = normals;
  const auto np = params::point_map(CGAL::make_property_map(points)).normal_map(CGAL::make_property_map(normal_copy));
  std::optional<dirfield::Neighborhood_graph> graph;
  const auto graph_time = bench::measure(1, [&] {
    graph = radius > 0 ? dirfield::build_neighborhood_graph(ids, np.neighbor_radius(radius))
                       : dirfield::build_neighborhood_graph(ids, np);
  });
  std::optional<dirfield::Direction_field> field;
  const auto setup = bench::measure(1, [&] {
    field = dirfield::make_direction_field(ids, *graph, np);
    dirfield::initialize_directions(ids, *graph, *field, params::discontinuities(discontinuities));
  });
  dirfield::Propagation_result wave;
  const auto wavefront = bench::measure(1, [&] { wave = dirfield::propagate_directions(*graph, *field); });
  dirfield::Relaxation_result relaxed;
  const auto relaxation = bench::measure(1, [&] { relaxed = dirfield::relax_directions(*graph, *field); });
  std::optional<dirfield::Harmonic_guidance> harmonic;
  const auto harmonic_time = bench::measure(1, [&] {
    harmonic = dirfield::harmonic_guidance(*graph, *field, params::discontinuities(discontinuities));
  });
  std::optional<dirfield::Principal_curvatures> curvatures;
  const auto curvature_time = bench::measure(1, [&] { curvatures = dirfield::principal_curvatures(*graph, *field); });
  const double knn = bench::plain_knn_seconds(points, unsigned(std::lround(graph->mean_degree())));
  const double n = double(points.size());
  std::cout << bench::Json()
                   .field("benchmark", "field")
                   .field("input", name)
                   .field("points", n)
                   .field("mean_neighbors", graph->mean_degree())
                   .field("graph_seconds", graph_time.seconds)
                   .field("setup_seconds", setup.seconds)
                   .field("wavefront_seconds", wavefront.seconds)
                   .field("relaxation_10_passes_seconds", relaxation.seconds)
                   .field("wavefront_plus_relaxation_seconds", wavefront.seconds + relaxation.seconds)
                   .field("wavefront_peak_rise_bytes_per_point", wavefront.peak_rise_bytes / n)
                   .field("relaxation_peak_rise_bytes_per_point", relaxation.peak_rise_bytes / n)
                   .field("field_bytes_per_point", double(field->size()) * (2 * sizeof(Vector) + 1) / n)
                   .field("harmonic_guidance_seconds", harmonic_time.seconds)
                   .field("harmonic_solver", harmonic->direct ? "cholesky" : "multigrid conjugate gradients")
                   .field("harmonic_iterations", double(harmonic->iterations))
                   .field("harmonic_peak_rise_bytes_per_point", harmonic_time.peak_rise_bytes / n)
                   .field("principal_curvatures_seconds", curvature_time.seconds)
                   .field("energy_after_wavefront", relaxed.energy.front())
                   .field("energy_after_relaxation", relaxed.energy.back())
                   .field("cgal_knn_seconds", knn)
                   .field("wavefront_plus_relaxation_over_knn", (wavefront.seconds + relaxation.seconds) / knn)
                   .field("machine", bench::machine())
                   .str()
            << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const std::size_t n = quick ? 100000 : 1000000;
  const auto sphere = bench::sphere(n);
  std::vector<Vector> normals;
  for (const Point& p : sphere) normals.push_back(p - CGAL::ORIGIN);
  const std::vector<dirfield::Discontinuity> poles = {dirfield::Discontinuity::source(Point(0, 0, 1), 0.1),
                                                      dirfield::Discontinuity::sink(Point(0, 0, -1), 0.1)};
  run("sphere_" + std::to_string(n / 1000) + "k_16_neighbors", sphere, normals, poles, 8 / std::sqrt(double(n)));
  run("sphere_" + std::to_string(n / 1000) + "k_default_radius", sphere, normals, poles, 0);
  if (dirfield_data::available("meshes/bunny00.off")) {
    const auto bunny = bench::read(dirfield_data::file("meshes/bunny00.off"));
    std::vector<Vector> bunny_normals(bunny.size(), Vector(0, 0, 0));
    std::vector<std::size_t> ids(bunny.size());
    std::iota(ids.begin(), ids.end(), std::size_t(0));
    dirfield::estimate_normals(ids, params::point_map(CGAL::make_property_map(bunny)).normal_map(CGAL::make_property_map(bunny_normals)));
    run("bunny", bunny, bunny_normals,
        {dirfield::Discontinuity::source(Point(-0.33, 0.296, 0.13), 0.05),
         dirfield::Discontinuity::sink(Point(-0.26, -0.49, 0.0), 0.05)},
        0);
  }
}
