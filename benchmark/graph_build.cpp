// Benchmark: building the neighborhood graph, beside CGAL's plain k-nearest-neighbor queries over the same
// points in the same run (the cost unit that stays comparable across machines).
//
//   graph_build [--quick]     prints one JSON object per line: one per input and thread count
//
// Inputs: 100k and 1M uniform random unit-sphere samples (radius 8/sqrt(n): about 16 neighbors) and the
// bunny's 37,706 vertices (default radius). --quick runs 100k and the bunny only.
#include "bench_common.h"

#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/search/Point_tree.h>

#include <dirfield_data.h>


#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <cstring>
#include <memory>

namespace {

void run(const std::string& name, const std::vector<bench::Point>& points, double radius, int threads) {
#ifdef CGAL_LINKED_WITH_TBB
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
#endif
  namespace params = dirfield::parameters;
  std::unique_ptr<dirfield::Neighborhood_graph> graph;
  const bench::Measure build = bench::measure(3, [&] {
    graph.reset();
    graph = std::make_unique<dirfield::Neighborhood_graph>(
        radius > 0 ? dirfield::build_neighborhood_graph(points, params::neighbor_radius(radius))
                   : dirfield::build_neighborhood_graph(points));
  });
  const bench::Measure with_default_radius =
      bench::measure(1, [&] { dirfield::build_neighborhood_graph(points).number_of_edges(); });
  const unsigned k = unsigned(std::lround(graph->mean_degree()));
  const double knn = bench::plain_knn_seconds(points, k);
  const double n = double(points.size());
  std::cout << bench::Json()
                   .field("benchmark", "graph_build")
                   .field("input", name)
                   .field("points", n)
                   .field("threads", threads)
                   .field("radius", graph->radius())
                   .field("mean_neighbors", graph->mean_degree())
                   .field("build_seconds", build.seconds)
                   .field("build_seconds_min", build.min_seconds)
                   .field("build_seconds_default_radius", with_default_radius.seconds)
                   .field("graph_bytes_per_point", double(graph->memory_bytes()) / n)
                   .field("peak_rise_bytes_per_point", build.peak_rise_bytes / n)
                   .field("cgal_knn_k", k)
                   .field("cgal_knn_seconds", knn)
                   .field("build_over_knn", build.seconds / knn)
                   .field("machine", bench::machine())
                   .str()
            << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  std::vector<std::pair<std::string, std::vector<bench::Point>>> inputs;
  inputs.emplace_back("sphere_100k", bench::sphere(100000));
  if (!quick) inputs.emplace_back("sphere_1M", bench::sphere(1000000));
  for (const auto& [name, points] : inputs)
    for (int threads : {1, 2}) run(name, points, 8 / std::sqrt(double(points.size())), threads);
  if (dirfield_data::available("meshes/bunny00.off")) {
    const auto bunny = bench::read(dirfield_data::file("meshes/bunny00.off"));
    for (int threads : {1, 2}) run("bunny", bunny, 0, threads);
  } else {
    std::cerr << "graph_build: bunny skipped (run scripts/get-data.sh)\n";
  }
}
