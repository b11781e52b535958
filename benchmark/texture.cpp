// Benchmark: texture synthesis (synthesize_texture.h) on the bunny's 37,706 points, a 64 x 64 exemplar
// (GIMP's wood1.pat, cropped) and a 7 x 7 neighborhood: the accelerated search (k-coherence and two
// refinement passes) against the paper's exhaustive one, in time (whole call, and its setup and search
// parts) and in mean matching error (texture_matching_error: each point's whole grid against its best
// exemplar window).
//
//   texture [--quick]     one JSON object per search (--quick: the accelerated search only)
#include "bench_common.h"

#include <dirfield/IO/read_exemplar.h>
#include <dirfield/compute_direction_field.h>
#include <dirfield/synthesize_texture.h>

#include <bunny_and_sphere.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cstring>
#include <numeric>

using Setup = dirfield_programs::Bunny_and_sphere<CGAL::Exact_predicates_inexact_constructions_kernel>;

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  try {
    auto bunny = Setup::read_bunny();
    const auto field = dirfield::compute_direction_field(bunny, Setup::np().discontinuities(Setup::head_to_feet()).guidance(dirfield::Guidance::harmonic));
    const auto exemplar = dirfield::IO::crop(dirfield::IO::read_exemplar(dirfield_data::file("patterns/wood1.pat")), 0, 0, 64, 64);
    for (const auto search : {dirfield::Texture_search::accelerated, dirfield::Texture_search::exhaustive}) {
      if (quick && search == dirfield::Texture_search::exhaustive) break;
      dirfield::Texture_result texture;
      const auto time = bench::measure(search == dirfield::Texture_search::accelerated ? 3 : 1, [&] {
        texture = dirfield::synthesize_texture(field.graph, field.field, exemplar, dirfield::parameters::texture_search(search));
      });
      const auto matching = dirfield::texture_matching_error(field.graph, field.field, exemplar, texture);
      std::cout << bench::Json()
                       .field("benchmark", "texture")
                       .field("machine", bench::machine())
                       .field("search", search == dirfield::Texture_search::accelerated ? "accelerated" : "exhaustive")
                       .field("points", double(field.graph.number_of_vertices()))
                       .field("exemplar", "wood1.pat, 64 x 64")
                       .field("neighborhood", double(texture.neighborhood))
                       .field("passes", double(texture.passes))
                       .field("seconds", time.seconds)
                       .field("setup_seconds", texture.setup_seconds)
                       .field("search_seconds", texture.search_seconds)
                       .field("windows_compared", double(texture.windows_compared))
                       .field("mean_matching_error", std::accumulate(matching.begin(), matching.end(), 0.) / double(matching.size()))
                       .field("peak_rise_bytes", time.peak_rise_bytes)
                       .str()
                << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << "texture: " << e.what() << "\n";
    return 1;
  }
}
