// Benchmark: every stage at growing sizes, against the optimum and against CGAL's plain kNN query.
//
//   scaling [--quick] [--bunny-only] [--spacing-factor F] [--no-polar] [--table FILE]
//        one JSON object per line, one per input; --table also writes "input points stage seconds" rows for
//        the plot (scripts/bench.sh); --spacing-factor sets the graph's radius in average spacings (default
//        4, the library's: about 35 neighbors; 2.5 gives about 16); --no-polar skips polar coordinates
//
// Inputs: uniform random unit-sphere samples (exact normals; a source and a sink at the poles, radius 0.1) at
// 10k, 100k, 1M and 4M points, and 1M random points on the bunny's triangles (CGAL's
// Random_points_in_triangle_mesh_3, seed 1; estimated normals; a source on the head, a sink under the feet).
// --quick: 10k and 100k spheres only.
//
// Stages, each timed alone on 2 threads: graph build; normal estimation (jet fitting and spanning-tree
// orientation; on the sphere timed last, the exact normals being used); the wavefront; 10 Jacobi relaxation
// passes after it (the paper's); multiresolution relaxation from the initial directions alone (10 passes per
// level), and again with 5 passes per level (`multiresolution_5`); the exact smoothest field; polar
// coordinates (reusing streamlines; on the spheres up to 1M points, about 200 s there; not on the bunny,
// where 1M points took more than 20 minutes).
// Per stage: time, peak memory rise, points per second, the field's energy where it makes one, and the
// ratio to the kNN cost unit: CGAL's Orthogonal_k_neighbor_search for every point, one thread, k the
// graph's mean degree. "pipeline" is graph + wavefront + relaxation, as a user runs it, with its peak memory
// over the points' own (the highest of the three stages'); "multiresolution_pipeline" is graph +
// multiresolution relaxation, "multiresolution_5_pipeline" graph + its 5-pass setting (with its peak memory
// over the points' own: the graph, its field and the stage's).
#include "bench_common.h"

#include <dirfield/Direction_field.h>
#include <dirfield/Field_sampler.h>
#include <dirfield/MLS_projection.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/estimate_normals.h>
#include <dirfield/initial_directions.h>
#include <dirfield/polar_parameterization.h>
#include <dirfield/propagate_directions.h>
#include <dirfield/relax_directions.h>
#include <dirfield/smoothest_field.h>

#include <dirfield_data.h>

#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/point_generators_3.h>
#include <CGAL/property_map.h>

#include <cstdlib>
#include <cstring>
#include <optional>

namespace {

namespace params = dirfield::parameters;
using bench::Point;
using Vector = dirfield::internal::Vector;

struct Input {
  std::string name;
  std::vector<Point> points;
  std::vector<Vector> normals;  // empty: use the estimated ones
  std::vector<dirfield::Discontinuity> discontinuities;
};

/// The faster multiresolution setting: passes per level (the default is 10), and its stage's name.
constexpr int fast_passes = 5;
const std::string fast_stage = "multiresolution_" + std::to_string(fast_passes);

struct Stage {
  std::string name;
  double seconds = 0, peak_rise = 0, peak = 0, energy = -1;
};

void run(const Input& input, double spacing_factor, bool with_polar, std::ostream* table) {
  const std::size_t count = input.points.size();
  const double n = double(count);
  std::vector<std::size_t> ids(count);
  std::iota(ids.begin(), ids.end(), std::size_t(0));
  std::vector<Stage> stages;
  auto timed = [&](const std::string& name, const std::function<void()>& f) -> Stage& {
    const auto m = bench::measure(1, f);
    stages.push_back({name, m.seconds, m.peak_rise_bytes, m.peak_bytes});
    return stages.back();
  };

  // Normals are estimated last (below), so that the memory they free does not hide the later stages' peaks.
  std::vector<Vector> normals = input.normals;
  std::vector<Vector> estimated(count, Vector(0, 0, 0));
  if (normals.empty()) {
    timed("normal_estimation", [&] {
      dirfield::estimate_normals(ids, params::point_map(CGAL::make_property_map(input.points))
                                          .normal_map(CGAL::make_property_map(estimated)));
    });
    normals = std::move(estimated);
  }
  const auto np = params::point_map(CGAL::make_property_map(input.points))
                      .normal_map(CGAL::make_property_map(normals))
                      .spacing_factor(spacing_factor);

  // The pipeline as a user runs it, its stages timed one by one; its peak memory is the highest of theirs.
  bench::reset_peak();
  const double before = bench::current_bytes();
  std::optional<dirfield::Neighborhood_graph> graph;
  const double graph_peak = timed("graph", [&] { graph = dirfield::build_neighborhood_graph(ids, np); }).peak;
  auto initial_field = [&] {
    dirfield::Direction_field field = dirfield::make_direction_field(ids, *graph, np);
    dirfield::initialize_directions(ids, *graph, field, params::discontinuities(input.discontinuities));
    return field;
  };
  dirfield::Direction_field paper = initial_field();
  timed("wavefront", [&] { dirfield::propagate_directions(*graph, paper); });
  dirfield::Relaxation_result relaxed;
  timed("relaxation", [&] { relaxed = dirfield::relax_directions(*graph, paper); });
  stages.back().energy = relaxed.energy.back();  // (not in the same statement: C++17 evaluates the right side first)
  double pipeline_peak = 0;
  for (const Stage& s : stages)
    if (s.name != "normal_estimation") pipeline_peak = std::max(pipeline_peak, s.peak - before);

  const dirfield::Direction_field initial = initial_field();
  const double before_copy = bench::current_bytes();
  dirfield::Direction_field multilevel = initial;
  const double field_bytes = bench::current_bytes() - before_copy;  // one field, resident (in huge pages)
  dirfield::Relaxation_result multilevel_result;
  timed("multiresolution", [&] {
    multilevel_result = dirfield::relax_directions(*graph, multilevel, params::multiresolution(true));
  });
  stages.back().energy = multilevel_result.energy.back();
  // The same with fewer passes per level: within 1% of the optimum on the spheres and, with the block
  // Gauss-Seidel passes, on the bunny (1.0078 on 2026-12-17; 1.047 with Jacobi passes).
  dirfield::Direction_field fast = initial;
  dirfield::Relaxation_result fast_result;
  timed(fast_stage, [&] {
    fast_result = dirfield::relax_directions(*graph, fast, params::multiresolution(true).number_of_iterations(fast_passes));
  });
  stages.back().energy = fast_result.energy.back();
  // Its pipeline's peak: the graph build's, or the stage's less the three other fields held here for the
  // comparisons (paper, initial, multilevel).
  const double fast_pipeline_peak = std::max(graph_peak - before, stages.back().peak - before - 3 * field_bytes);
  dirfield::Direction_field exact = initial;
  dirfield::Smoothest_field_result exact_result;
  timed("exact", [&] { exact_result = dirfield::smoothest_field(*graph, exact); });
  stages.back().energy = exact_result.energy;
  if (with_polar) {
    const dirfield::Field_sampler sample(*graph, paper);
    const dirfield::MLS_projection project(*graph, paper.normals());
    timed("polar", [&] { dirfield::polar_parameterization(*graph, sample, project, params::discontinuities(input.discontinuities)); });
  }
  if (!input.normals.empty())
    timed("normal_estimation", [&] {
      dirfield::estimate_normals(ids, params::point_map(CGAL::make_property_map(input.points))
                                          .normal_map(CGAL::make_property_map(estimated)));
    });
  const double knn = bench::plain_knn_seconds(input.points, unsigned(std::lround(graph->mean_degree())));

  auto seconds_of = [&](const std::string& name) {
    for (const Stage& s : stages)
      if (s.name == name) return s.seconds;
    return 0.;
  };
  const double pipeline = seconds_of("graph") + seconds_of("wavefront") + seconds_of("relaxation");
  const double multilevel_pipeline = seconds_of("graph") + seconds_of("multiresolution");
  const double fast_pipeline = seconds_of("graph") + seconds_of(fast_stage);
  bench::Json json;
  json.field("benchmark", "scaling").field("input", input.name).field("points", n)
      .field("spacing_factor", spacing_factor).field("mean_neighbors", graph->mean_degree()).field("cgal_knn_seconds", knn);
  for (const Stage& s : stages) {
    json.field(s.name + "_seconds", s.seconds)
        .field(s.name + "_points_per_second", n / s.seconds)
        .field(s.name + "_over_knn", s.seconds / knn)
        .field(s.name + "_peak_rise_bytes_per_point", s.peak_rise / n);
    if (s.energy >= 0) json.field(s.name + "_energy", s.energy).field(s.name + "_over_optimum", s.energy / exact_result.energy);
    if (table) *table << input.name << ' ' << count << ' ' << s.name << ' ' << s.seconds << '\n';
  }
  if (table) *table << input.name << ' ' << count << " pipeline " << pipeline << std::endl;
  json.field("pipeline_seconds", pipeline)
      .field("pipeline_over_knn", pipeline / knn)
      .field("pipeline_peak_bytes_per_point", pipeline_peak / n)
      .field("multiresolution_pipeline_seconds", multilevel_pipeline)
      .field("multiresolution_pipeline_over_knn", multilevel_pipeline / knn)
      .field(fast_stage + "_pipeline_seconds", fast_pipeline)
      .field(fast_stage + "_pipeline_over_knn", fast_pipeline / knn)
      .field(fast_stage + "_pipeline_peak_bytes_per_point", fast_pipeline_peak / n)
      .field("multiresolution_levels", double(multilevel_result.levels))
      .field("exact_iterations", double(exact_result.iterations))
      .field("exact_coarse_iterations", double(exact_result.coarse_iterations))
      .field("exact_residual", exact_result.residual)
      .field("exact_lower_bound", exact_result.lower_bound)
      .field("machine", bench::machine());
  std::cout << json.str() << std::endl;
}

Input sphere(std::size_t n) {
  Input in;
  in.name = "sphere";
  in.points = bench::sphere(n);
  for (const Point& p : in.points) in.normals.push_back(p - CGAL::ORIGIN);
  in.discontinuities = {dirfield::Discontinuity::source(Point(0, 0, 1), 0.1).with_reference(Vector(1, 0, 0)),
                        dirfield::Discontinuity::sink(Point(0, 0, -1), 0.1)};
  return in;
}

/// n random points on the bunny's triangles (CGAL's generator, seed 1); normals left to the estimation.
std::optional<Input> bunny(std::size_t n) {
  const std::string file = dirfield_data::file("meshes/bunny00.off");
  CGAL::Surface_mesh<Point> mesh;
  if (!dirfield_data::available("meshes/bunny00.off") || !CGAL::IO::read_polygon_mesh(file, mesh)) return std::nullopt;
  Input in;
  in.name = "bunny";
  CGAL::Random random(1);
  // CGAL 5.5's generator draws the triangle from `random` but the point in it from CGAL's default random,
  // seeded anew by each process: seeded here too, or the input changes from run to run.
  CGAL::get_default_random() = CGAL::Random(1);
  CGAL::Random_points_in_triangle_mesh_3<CGAL::Surface_mesh<Point>> generator(mesh, random);
  in.points.reserve(n);
  std::copy_n(generator, n, std::back_inserter(in.points));
  in.discontinuities = {dirfield::Discontinuity::source(Point(-0.33, 0.296, 0.13), 0.05),
                        dirfield::Discontinuity::sink(Point(-0.26, -0.49, 0.0), 0.05)};
  return in;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, bunny_only = false, polar = true;
  double spacing_factor = dirfield::default_spacing_factor;
  std::optional<std::ofstream> table;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "--bunny-only") == 0) {
      bunny_only = true;
    } else if (std::strcmp(argv[i], "--no-polar") == 0) {
      polar = false;
    } else if (std::strcmp(argv[i], "--spacing-factor") == 0 && i + 1 < argc) {
      char* end = nullptr;
      spacing_factor = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(spacing_factor > 0 && spacing_factor < 100)) {
        std::cerr << "scaling: --spacing-factor must be a number in (0, 100), not " << argv[i] << '\n';
        return 2;
      }
    } else if (std::strcmp(argv[i], "--table") == 0 && i + 1 < argc) {
      table.emplace(argv[++i]);
    } else {
      std::cerr << "usage: scaling [--quick] [--bunny-only] [--spacing-factor F] [--no-polar] [--table FILE]\n";
      return 2;
    }
  }
  std::ostream* rows = table ? &*table : nullptr;
  for (const std::size_t n : {std::size_t(10000), std::size_t(100000), std::size_t(1000000), std::size_t(4000000)}) {
    if ((quick && n > 100000) || bunny_only) break;
    run(sphere(n), spacing_factor, polar && n <= 1000000, rows);
  }
  if (!quick) {
    if (const auto input = bunny(1000000))
      run(*input, spacing_factor, false, rows);
    else
      std::cerr << "scaling: bunny00.off is missing (scripts/get-data.sh); the bunny input is skipped\n";
  }
}
