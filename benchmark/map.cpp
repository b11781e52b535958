// Benchmark: maps between surfaces (Surface_map.h): the bunny's points onto the unit sphere, and 1M
// uniform samples of the unit sphere onto the bunny, with the time per point; and, once per surface, the
// cost of making it ready (field with harmonic guidance, fan of streamlines). Then the harmonic map
// (harmonic_map.h) of the bunny onto 25,000 random samples of a sphere of radius 3: each chart's time, the
// map's, their sum (what `dirfield map` spends past reading its files), and the map's quality.
//
//   map [--quick]     one JSON object per line (--quick: 100k sphere samples instead of 1M)
//
// Inputs as examples/bunny_to_sphere (examples/common/bunny_and_sphere.h).
#include "bench_common.h"

#include <dirfield/Surface_map.h>
#include <dirfield/harmonic_map.h>
#include <dirfield/prepare_map_surface.h>

#include <bunny_and_sphere.h>
#include <map_quality.h>
#include <sphere_samples.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cstring>
#include <optional>

namespace {

using Setup = dirfield_programs::Bunny_and_sphere<CGAL::Exact_predicates_inexact_constructions_kernel>;

// The chart of points with normals: graph, field (the normals only), chart.
dirfield::Harmonic_chart chart(std::vector<Setup::Point_with_normal>& points, const std::vector<dirfield::Discontinuity>& ds) {
  const dirfield::Neighborhood_graph graph = dirfield::build_neighborhood_graph(points, Setup::np());
  const dirfield::Direction_field field = dirfield::make_direction_field(points, graph, Setup::np());
  return dirfield::harmonic_chart(graph, field, dirfield::parameters::discontinuities(ds));
}

// The bunny onto a sphere of radius 3 sampled at random, by the harmonic map; one JSON line.
void harmonic_map(Setup& data) {
  const double radius = 3;
  auto sphere = dirfield_programs::sphere_samples<Setup::Point, Setup::Vector>(25000, 7, radius, CGAL::ORIGIN);
  const std::vector<dirfield::Discontinuity> on_sphere = {
      dirfield::Discontinuity::source(Setup::Point(0, radius, 0), 0.1 * radius).with_reference(Setup::Vector(0, 0, 1)),
      dirfield::Discontinuity::sink(Setup::Point(0, -radius, 0), 0.1 * radius)};
  std::optional<dirfield::Harmonic_chart> a, b;
  dirfield::Mapped_points m;
  const auto bunny_chart = bench::measure(1, [&] { a.emplace(chart(data.bunny, Setup::on_bunny())); });
  const auto sphere_chart = bench::measure(1, [&] { b.emplace(chart(sphere, on_sphere)); });
  const auto map = bench::measure(1, [&] { m = dirfield::map_points(*a, *b, data.bunny, Setup::np()); });
  const auto cover = dirfield_programs::sphere_cover(data.vertices, data.faces, m, Setup::on_bunny());
  std::cout << bench::Json()
                   .field("benchmark", "map")
                   .field("machine", bench::machine())
                   .field("method", "harmonic")
                   .field("from", "bunny00.off")
                   .field("to", "25000 random samples of a sphere of radius 3")
                   .field("points", double(data.bunny.size()))
                   .field("bunny_chart_seconds", bunny_chart.seconds)
                   .field("sphere_chart_seconds", sphere_chart.seconds)
                   .field("map_seconds", map.seconds)
                   .field("whole_seconds", bunny_chart.seconds + sphere_chart.seconds + map.seconds)
                   .field("unmapped", double(m.unmapped))
                   .field("flipped_triangles", double(cover.flipped))
                   .field("flipped_outside_discs", double(cover.flipped_outside))
                   .field("signed_area", cover.signed_area)
                   .field("unsigned_area", cover.unsigned_area)
                   .str()
            << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  try {
    Setup data;
    std::optional<dirfield::Map_surface> bunny, sphere;
    const auto prepare_bunny = bench::measure(1, [&] {
      bunny = dirfield::prepare_map_surface(data.bunny, Setup::np().discontinuities(Setup::on_bunny()));
    });
    const auto prepare_sphere = bench::measure(1, [&] {
      sphere = dirfield::prepare_map_surface(data.sphere, Setup::np().discontinuities(Setup::on_sphere()));
    });
    const dirfield::Surface_map to_sphere(*bunny->fan, *sphere->fan), to_bunny(*sphere->fan, *bunny->fan);

    dirfield::Mapped_points m;
    const auto bunny_map = bench::measure(3, [&] { m = dirfield::map_points(to_sphere, data.bunny, Setup::np()); });
    const auto cover = dirfield_programs::sphere_cover(data.vertices, data.faces, m, Setup::on_bunny());
    std::cout << bench::Json()
                     .field("benchmark", "map")
                     .field("machine", bench::machine())
                     .field("from", "bunny00.off")
                     .field("to", "sphere_20k_normal.xyz")
                     .field("points", double(data.bunny.size()))
                     .field("prepare_bunny_seconds", prepare_bunny.seconds)
                     .field("prepare_sphere_seconds", prepare_sphere.seconds)
                     .field("fan_streamlines", double(bunny->fan->number_of_lines() + sphere->fan->number_of_lines()))
                     .field("map_seconds", bunny_map.seconds)
                     .field("microseconds_per_point", 1e6 * bunny_map.seconds / double(data.bunny.size()))
                     .field("unmapped", double(m.unmapped))
                     .field("flipped_triangles", double(cover.flipped))
                     .field("signed_area", cover.signed_area)
                     .field("unsigned_area", cover.unsigned_area)
                     .str()
              << std::endl;

    const std::size_t n = quick ? 100000 : 1000000;
    const std::vector<bench::Point> samples = bench::sphere(n, 7);
    dirfield::Mapped_points back;
    const auto sphere_map = bench::measure(1, [&] { back = dirfield::map_points(to_bunny, samples); });
    std::cout << bench::Json()
                     .field("benchmark", "map")
                     .field("machine", bench::machine())
                     .field("from", "unit sphere samples")
                     .field("to", "bunny00.off")
                     .field("points", double(n))
                     .field("map_seconds", sphere_map.seconds)
                     .field("microseconds_per_point", 1e6 * sphere_map.seconds / double(n))
                     .field("peak_rise_bytes_per_point", sphere_map.peak_rise_bytes / double(n))
                     .field("unmapped", double(back.unmapped))
                     .str()
              << std::endl;
    harmonic_map(data);
  } catch (const std::exception& e) {
    std::cerr << "map: " << e.what() << "\n";
    return 1;
  }
}
