// Benchmark: texture synthesis (synthesize_texture.h) on the bunny's 37,706 points, a 64 x 64 exemplar
// (GIMP's wood1.pat, cropped) and a 7 x 7 neighborhood: the accelerated search (k-coherence, a PCA search
// where it finds no fit), with its default two refinement passes and in one pass as the paper's, against
// the paper's exhaustive one, in time (whole call, and its setup and search parts; the exhaustive line gives
// the ratios of each accelerated search: accelerated_* and one_pass_*: _speedup, of the whole calls,
// _search_speedup, of the searches alone: the exhaustive pass against the accelerated passes with their
// exemplar analysis, analysis_seconds; _error_ratio, of the errors) and in mean matching error
// (texture_matching_error: each point's whole grid against its best exemplar window).
//
//   texture [--quick | --patterns | --seeds | --repeats]
//     one JSON object per search, the medians of its runs (accelerated 7, exhaustive 3; --quick: the
//     accelerated searches only; --patterns: all three over the data script's GIMP patterns, eight cropped
//     to at most 64 x 64, and uncut: wood1 (96 x 96), walnut (128 x 128), stone33 (156 x 156); accelerated
//     3 runs, exhaustive 1); --seeds: per exemplar (wood1 64 x 64, pine 64 x 56), the mean matching
//     error of the three at random seeds 0 to 11 (where the synthesis starts, and its draws): the least,
//     mean and largest, and at how many seeds each accelerated one is within 15% of the exhaustive one at
//     the same seed (test_texture checks seed 0 only); --repeats: the accelerated search with 2-pixel
//     stripes of 64 x 64, 256 x 256 and 1024 x 1024, whose windows repeat exactly.
#include "bench_common.h"

#include <dirfield/IO/read_exemplar.h>
#include <dirfield/compute_direction_field.h>
#include <dirfield/synthesize_texture.h>

#include <bunny_and_sphere.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <numeric>
#include <vector>

using Setup = dirfield_programs::Bunny_and_sphere<CGAL::Exact_predicates_inexact_constructions_kernel>;

namespace {

/// The mean of a non-empty list.
template <class T>
double mean(const std::vector<T>& values) {
  return std::accumulate(values.begin(), values.end(), 0.) / double(values.size());
}

/// The median of a non-empty list.
double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

/// The searches compared: the accelerated one with its default refinement passes and in one pass (as the
/// exhaustive one, `refinement_passes(0)`), and the exhaustive one.
struct Configuration {
  const char* name;  // the JSON lines' "search"
  const char* key;   // the prefix of its fields in others' lines
  dirfield::Texture_search search;
  int refinement_passes;  // -1: the default
};
constexpr std::array<Configuration, 3> configurations{{{"accelerated", "accelerated", dirfield::Texture_search::accelerated, -1},
                                                       {"accelerated, one pass", "one_pass", dirfield::Texture_search::accelerated, 0},
                                                       {"exhaustive", "exhaustive", dirfield::Texture_search::exhaustive, -1}}};
static_assert(configurations.back().search == dirfield::Texture_search::exhaustive, "last: its line has the others' ratios");

dirfield::Texture_result synthesize(const dirfield::Direction_field_result& field, const dirfield::IO::Image& exemplar,
                                    const Configuration& c, unsigned seed = 0) {
  const auto np = dirfield::parameters::texture_search(c.search).random_seed(seed);
  return c.refinement_passes < 0 ? dirfield::synthesize_texture(field.graph, field.field, exemplar, np)
                                 : dirfield::synthesize_texture(field.graph, field.field, exemplar, np.refinement_passes(c.refinement_passes));
}

/// The searches (or the accelerated ones alone) on the bunny with one exemplar, the accelerated ones
/// `accelerated_runs` times and the exhaustive one `exhaustive_runs` times: one JSON line each, with the
/// medians of the runs' times (this machine's timings vary by 10% from run to run). The exhaustive line
/// gives the ratios of both accelerated ones (the whole call, and the searches) and of their errors.
void compare(const dirfield::Direction_field_result& field, const std::string& name, const dirfield::IO::Image& exemplar, bool quick,
             int accelerated_runs, int exhaustive_runs) {
  // Per configuration, for the exhaustive line's ratios.
  std::array<double, configurations.size()> accelerated_seconds{}, accelerated_search_seconds{}, accelerated_error{};
  for (std::size_t k = 0; k != configurations.size(); ++k) {
    const Configuration& c = configurations[k];
    const bool exhaustive = c.search == dirfield::Texture_search::exhaustive;
    if (quick && exhaustive) break;
    dirfield::Texture_result texture;
    std::array<std::vector<double>, 3> parts;  // per run: setup, analysis, search seconds
    const auto time = bench::measure(exhaustive ? exhaustive_runs : accelerated_runs, [&] {
      texture = synthesize(field, exemplar, c);
      for (const auto& [part, seconds] : {std::pair{0, texture.setup_seconds}, {1, texture.analysis_seconds}, {2, texture.search_seconds}})
        parts[std::size_t(part)].push_back(seconds);
    });
    const double setup = median(parts[0]), analysis = median(parts[1]), passes = median(parts[2]);
    const double error = mean(dirfield::texture_matching_error(field.graph, field.field, exemplar, texture));
    bench::Json json;
    json.field("benchmark", "texture")
        .field("machine", bench::machine())
        .field("search", c.name)
        .field("points", double(field.graph.number_of_vertices()))
        .field("exemplar", name + ", " + std::to_string(exemplar.width) + " x " + std::to_string(exemplar.height))
        .field("neighborhood", double(texture.neighborhood))
        .field("passes", double(texture.passes))
        .field("seconds", time.seconds)
        .field("runs", double(parts[0].size()))
        .field("setup_seconds", setup)
        .field("analysis_seconds", analysis)
        .field("search_seconds", passes)
        .field("windows_compared", double(texture.windows_compared))
        .field("searched", double(texture.searched))
        .field("mean_matching_error", error)
        .field("peak_rise_bytes", time.peak_rise_bytes);
    if (!exhaustive) {
      accelerated_seconds[k] = time.seconds, accelerated_search_seconds[k] = analysis + passes, accelerated_error[k] = error;
    } else {  // how many times faster each accelerated search was: the whole call, and the search (passes and analysis)
      for (std::size_t a = 0; a != k; ++a) {
        const std::string prefix = configurations[a].key;
        json.field(prefix + "_speedup", time.seconds / accelerated_seconds[a])
            .field(prefix + "_search_speedup", passes / accelerated_search_seconds[a])
            .field(prefix + "_error_ratio", accelerated_error[a] / error);
      }
    }
    std::cout << json.str() << std::endl;
  }
}

/// The matching error of the searches over random seeds: one JSON line.
void compare_seeds(const dirfield::Direction_field_result& field, const std::string& name, const dirfield::IO::Image& exemplar) {
  constexpr int seeds = 12;
  std::array<std::vector<double>, configurations.size()> error;  // per configuration, per seed
  for (int seed = 0; seed != seeds; ++seed)
    for (std::size_t k = 0; k != configurations.size(); ++k)
      error[k].push_back(mean(dirfield::texture_matching_error(field.graph, field.field, exemplar,
                                                               synthesize(field, exemplar, configurations[k], unsigned(seed)))));
  bench::Json json;
  json.field("benchmark", "texture seeds").field("machine", bench::machine()).field("exemplar", name + ", " +
      std::to_string(exemplar.width) + " x " + std::to_string(exemplar.height)).field("seeds", double(seeds));
  const std::vector<double>& exhaustive = error.back();
  for (std::size_t k = 0; k != configurations.size(); ++k) {
    const std::string key = configurations[k].key;
    json.field(key + "_least", *std::min_element(error[k].begin(), error[k].end()))
        .field(key + "_mean", mean(error[k]))
        .field(key + "_largest", *std::max_element(error[k].begin(), error[k].end()));
    if (configurations[k].search == dirfield::Texture_search::exhaustive) continue;
    int within = 0;  // seeds at which it is within 15% of the exhaustive search at the same seed
    for (int seed = 0; seed != seeds; ++seed) within += error[k][std::size_t(seed)] <= 1.15 * exhaustive[std::size_t(seed)];
    json.field(key + "_seeds_within_15_percent", double(within));
  }
  std::cout << json.str() << std::endl;
}

/// The accelerated search with exemplars whose windows repeat exactly, 2-pixel stripes (as GIMP's
/// Stripes2px) of 64 x 64 to 1024 x 1024 pixels (the largest exemplar taken): one JSON line each, its time
/// and the exemplar analysis's (which grew with the square of the repeats before the kd-tree kept only
/// `max_repeats_in_tree` of each window).
void time_repeats(const dirfield::Direction_field_result& field) {
  for (const int size : {64, 256, 1024}) {
    dirfield::IO::Image exemplar(size, size);
    for (int y = 0; y != size; ++y)
      for (int x = 0; x != size; ++x) {
        const std::uint8_t level = (x / 2) % 2 == 0 ? 30 : 220;
        std::fill(exemplar.pixel(x, y), exemplar.pixel(x, y) + 3, level);
      }
    dirfield::Texture_result texture;
    const auto time = bench::measure(1, [&] { texture = dirfield::synthesize_texture(field.graph, field.field, exemplar); });
    bench::Json json;
    json.field("benchmark", "texture repeats")
        .field("machine", bench::machine())
        .field("exemplar", "2-pixel stripes, " + std::to_string(size) + " x " + std::to_string(size))
        .field("seconds", time.seconds)
        .field("analysis_seconds", texture.analysis_seconds)
        .field("search_seconds", texture.search_seconds)
        .field("peak_rise_bytes", time.peak_rise_bytes);
    std::cout << json.str() << std::endl;
  }
}

/// A GIMP pattern of the data script's, cropped to at most 64 x 64.
dirfield::IO::Image pattern(const std::string& name) {
  const auto exemplar = dirfield::IO::read_exemplar(dirfield_data::file("patterns/" + name + ".pat"));
  return dirfield::IO::crop(exemplar, 0, 0, std::min(exemplar.width, 64), std::min(exemplar.height, 64));
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const bool patterns = argc > 1 && std::strcmp(argv[1], "--patterns") == 0;
  const bool seeds = argc > 1 && std::strcmp(argv[1], "--seeds") == 0;
  const bool repeats = argc > 1 && std::strcmp(argv[1], "--repeats") == 0;
  if (argc > 2 || (argc == 2 && !quick && !patterns && !seeds && !repeats)) {
    std::cerr << "usage: texture [--quick | --patterns | --seeds | --repeats]\n";
    return 2;
  }
  try {
    auto bunny = Setup::read_bunny();
    const auto field = dirfield::compute_direction_field(bunny, Setup::np().discontinuities(Setup::head_to_feet()).guidance(dirfield::Guidance::harmonic));
    if (repeats) {
      time_repeats(field);
      return 0;
    }
    if (seeds) {
      for (const std::string name : {"wood1", "pine"}) compare_seeds(field, name + ".pat", pattern(name));
      return 0;
    }
    if (!patterns) {
      compare(field, "wood1.pat", pattern("wood1"), quick, 7, 3);
      return 0;
    }
    for (const std::string name : {"wood1", "pine", "bark", "brick", "burlap", "leaves", "leopard", "Stripes2px"})
      compare(field, name + ".pat", pattern(name), false, 3, 1);
    // The exhaustive search's cost grows with the exemplar, the accelerated one's less: uncut, wood1 (96 x 96),
    // walnut (128 x 128) and stone33 (156 x 156, GIMP's largest).
    for (const std::string name : {"wood1", "walnut", "stone33"})
      compare(field, name + ".pat uncut", dirfield::IO::read_exemplar(dirfield_data::file("patterns/" + name + ".pat")), false, 3, 1);
  } catch (const std::exception& e) {
    std::cerr << "texture: " << e.what() << "\n";
    return 1;
  }
}
