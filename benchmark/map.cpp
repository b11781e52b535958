// Benchmark: maps between surfaces (Surface_map.h): the bunny's points onto the unit sphere, and 1M
// uniform samples of the unit sphere onto the bunny, with the time per point; and, once per surface, the
// cost of making it ready (field with harmonic guidance, fan of streamlines).
//
//   map [--quick]     one JSON object per line (--quick: 100k sphere samples instead of 1M)
//
// Inputs as examples/bunny_to_sphere (examples/common/bunny_and_sphere.h).
#include "bench_common.h"

#include <dirfield/Surface_map.h>
#include <dirfield/prepare_map_surface.h>

#include <bunny_and_sphere.h>
#include <map_quality.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cstring>
#include <optional>

namespace {

using Setup = dirfield_programs::Bunny_and_sphere<CGAL::Exact_predicates_inexact_constructions_kernel>;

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
  } catch (const std::exception& e) {
    std::cerr << "map: " << e.what() << "\n";
    return 1;
  }
}
