// Benchmark: polar coordinates for every point (`polar_parameterization`), reusing streamlines (the
// default) and tracing every point, against the time to compute the field they come from; and harmonic
// polar coordinates (`harmonic_polar_field`, what `dirfield polar` computes with one source and one sink)
// against CGAL's plain kNN query over the same points (k = 16, one thread) in the same run, the cost unit,
// with the peak memory they add per point.
//
//   polar [--quick | --large | --harmonic]   one JSON object per line: one per input and method
//          (--quick: no 1M sphere; --large: the 1M sphere only; --harmonic: harmonic coordinates only)
//
// Inputs: the bunny's vertices with estimated normals, a source on the head and a sink under the feet; unit
// sphere samples with exact normals, a source and a sink at the poles (radius 0.1), 100k (both methods) and
// 1M (reusing streamlines only: tracing every point would take about half an hour). The field: harmonic
// guidance, then 10 guided passes. Tracing: Euler, e = h/4, the MLS projection.
#include "bench_common.h"

#include <dirfield/Field_sampler.h>
#include <dirfield/MLS_projection.h>
#include <dirfield/estimate_normals.h>
#include <dirfield/harmonic_guidance.h>
#include <dirfield/harmonic_polar.h>
#include <dirfield/initial_directions.h>
#include <dirfield/polar_parameterization.h>
#include <dirfield/relax_directions.h>

#include <dirfield_data.h>

#include <CGAL/property_map.h>

#include <cstring>
#include <optional>

namespace {

namespace params = dirfield::parameters;
using bench::Point;
using Vector = dirfield::internal::Vector;

/// Harmonic polar coordinates on `graph` from a fresh field: seconds, kNN units, peak rise per point.
template <class NamedParameters>
void harmonic(const std::string& name, const std::vector<Point>& points, const std::vector<std::size_t>& ids,
              const dirfield::Neighborhood_graph& graph, const std::vector<dirfield::Discontinuity>& discontinuities,
              const NamedParameters& np) {
  const double knn = bench::plain_knn_seconds(points, 16);
  dirfield::Direction_field field = dirfield::make_direction_field(ids, graph, np);
  std::optional<dirfield::Harmonic_polar_field> polar;
  bench::reset_peak();
  const double before = bench::current_bytes();
  const auto time = bench::measure(1, [&] {
    polar = dirfield::harmonic_polar_field(ids, graph, field, np.discontinuities(discontinuities));
  });
  const double n = double(points.size());
  std::cout << bench::Json()
                   .field("benchmark", "polar_harmonic")
                   .field("input", name)
                   .field("points", n)
                   .field("seconds", time.seconds)
                   .field("knn_unit_seconds", knn)
                   .field("knn_units", time.seconds / knn)
                   .field("peak_rise_bytes_per_point", (bench::peak_bytes() - before) / n)
                   .field("direct", polar->polar.potential.direct ? 1. : 0.)
                   .field("machine", bench::machine())
                   .str()
            << std::endl;
}

void run(const std::string& name, const std::vector<Point>& points, std::vector<Vector> normals,
         const std::vector<dirfield::Discontinuity>& discontinuities, bool trace_every_point, bool harmonic_only) {
  std::vector<std::size_t> ids(points.size());
  std::iota(ids.begin(), ids.end(), std::size_t(0));
  const auto np = params::point_map(CGAL::make_property_map(points)).normal_map(CGAL::make_property_map(normals));
  const auto graph = dirfield::build_neighborhood_graph(ids, np);
  harmonic(name, points, ids, graph, discontinuities, np);
  if (harmonic_only) return;
  std::optional<dirfield::Direction_field> field;
  const auto field_time = bench::measure(1, [&] {
    field = dirfield::make_direction_field(ids, graph, np);
    const auto harmonic = dirfield::harmonic_guidance(graph, *field, params::discontinuities(discontinuities));
    dirfield::initialize_directions(ids, graph, *field, params::discontinuities(discontinuities).guide(std::cref(harmonic.guide)));
    dirfield::relax_directions(graph, *field, params::guide(std::cref(harmonic.guide)));
  });
  const dirfield::Field_sampler sample(graph, *field);
  const dirfield::MLS_projection project(graph, field->normals());
  const double n = double(points.size());
  for (const auto method : {dirfield::Polar_method::reuse_streamlines, dirfield::Polar_method::trace_every_point}) {
    if (method == dirfield::Polar_method::trace_every_point && !trace_every_point) continue;
    std::optional<dirfield::Polar_coordinates> polar;
    const auto polar_time = bench::measure(1, [&] {
      polar = dirfield::polar_parameterization(graph, sample, project,
                                               params::discontinuities(discontinuities).polar_method(method));
    });
    std::cout << bench::Json()
                     .field("benchmark", "polar")
                     .field("input", name)
                     .field("method", method == dirfield::Polar_method::reuse_streamlines ? "reuse streamlines" : "trace every point")
                     .field("points", n)
                     .field("field_seconds", field_time.seconds)
                     .field("polar_seconds", polar_time.seconds)
                     .field("polar_microseconds_per_point", 1e6 * polar_time.seconds / n)
                     .field("polar_over_field", polar_time.seconds / field_time.seconds)
                     .field("traced_points", double(polar->traced_points))
                     .field("without_source", double(polar->without_source))
                     .field("without_sink", double(polar->without_sink))
                     .field("machine", bench::machine())
                     .str()
              << std::endl;
  }
}

std::vector<dirfield::Discontinuity> poles() {
  return {dirfield::Discontinuity::source(Point(0, 0, 1), 0.1).with_reference(Vector(1, 0, 0)),
          dirfield::Discontinuity::sink(Point(0, 0, -1), 0.1)};
}

void sphere(std::size_t n, bool trace_every_point, bool harmonic_only) {
  const auto points = bench::sphere(n);
  std::vector<Vector> normals;
  for (const Point& p : points) normals.push_back(p - CGAL::ORIGIN);
  run("sphere_" + std::to_string(n / 1000) + "k", points, normals, poles(), trace_every_point, harmonic_only);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const bool large = argc > 1 && std::strcmp(argv[1], "--large") == 0;
  const bool harmonic_only = argc > 1 && std::strcmp(argv[1], "--harmonic") == 0;
  if (large) {
    sphere(1000000, false, false);
    return 0;
  }
  if (dirfield_data::available("meshes/bunny00.off")) {
    const auto bunny = bench::read(dirfield_data::file("meshes/bunny00.off"));
    std::vector<Vector> normals(bunny.size(), Vector(0, 0, 0));
    std::vector<std::size_t> ids(bunny.size());
    std::iota(ids.begin(), ids.end(), std::size_t(0));
    dirfield::estimate_normals(ids, params::point_map(CGAL::make_property_map(bunny)).normal_map(CGAL::make_property_map(normals)));
    run("bunny", bunny, normals,
        {dirfield::Discontinuity::source(Point(-0.33, 0.296, 0.13), 0.05),
         dirfield::Discontinuity::sink(Point(-0.26, -0.49, 0), 0.05)},
        true, harmonic_only);
  }
  sphere(100000, true, harmonic_only);
  if (!quick) sphere(1000000, false, harmonic_only);
}
