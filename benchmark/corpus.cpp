// Benchmark: normal estimation and orientation on every closed mesh of the data folder.
//
//   corpus [--folder DIR] [--min-vertices N] [--samples N] [--noise F] [--seed S] [--only NAME]
//          [--orientation global|mst|all]
//   corpus --speed [--sphere N]
//
// Finds by itself every closed, manifold, consistently wound triangle mesh with at least N vertices
// (default 1,000) under DIR (default: the data folder's meshes/), and prints one JSON object per shape and
// input: the mesh's vertices, and N area-uniform samples (default 30,000) moved along the normal by
// Gaussian noise of F times the bounding box's diagonal (default 0.0005), drawn with seed S (default 1).
// Per run: points, genus, flipped normals against the outward truth (area-weighted vertex normals, or the
// sampled triangle's normal), the mean angle to the truth, the share within 10 degrees of the truth line
// (orientation aside), and the time. `--orientation all` runs both orientations and CGAL's own
// jet_estimate_normals + mst_orient_normals, the reference. A last line sums the flips per method.
//
// --speed: the time of dirfield's normals (default options) against CGAL's jet_estimate_normals +
// mst_orient_normals (the same k) on the same points, in the same run: the bunny's vertices and N uniform
// unit-sphere samples (default 1,000,000); the median of 3 runs each (1 for N above 100,000).
#include "bench_common.h"

#include <dirfield/estimate_normals.h>

#include <corpus.h>
#include <dirfield_data.h>

#include <CGAL/jet_estimate_normals.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/property_map.h>

#include <cstring>
#include <map>

namespace {

using Corpus_mesh = dirfield_programs::Corpus_mesh;
using Point = Corpus_mesh::Point;
using Vector = Corpus_mesh::Vector;
using Point_with_normal = std::pair<Point, Vector>;

struct Options {
  std::string folder = dirfield_data::file("meshes");
  std::size_t min_vertices = 1000, samples = 30000;
  double noise = 0.0005;
  unsigned seed = 1;
  std::string only, orientation = "global";
  bool speed = false;
  std::size_t sphere = 1000000;
};

struct Quality {
  std::size_t flipped = 0;
  double mean_degrees = 0, within_10 = 0;
};

Quality compare(const std::vector<Point_with_normal>& estimated, const std::vector<Vector>& truth) {
  Quality q;
  std::size_t near = 0;
  for (std::size_t i = 0; i != truth.size(); ++i) {
    const double c = std::clamp(estimated[i].second * truth[i], -1.0, 1.0);
    q.flipped += c < 0;
    q.mean_degrees += std::acos(c) * 180 / M_PI;
    near += std::abs(c) >= std::cos(10 * M_PI / 180);
  }
  q.mean_degrees /= double(truth.size());
  q.within_10 = double(near) / double(truth.size());
  return q;
}

/// Estimates the normals of `points` with `method` and returns the seconds it took.
double estimate(const std::string& method, std::vector<Point_with_normal>& points) {
  const auto pm = CGAL::First_of_pair_property_map<Point_with_normal>();
  const auto nm = CGAL::Second_of_pair_property_map<Point_with_normal>();
  return bench::measure(1, [&] {
           if (method == "cgal") {
             const unsigned k = dirfield::default_normal_neighbors;
             CGAL::jet_estimate_normals<CGAL::Parallel_if_available_tag>(
                 points, k, CGAL::parameters::point_map(pm).normal_map(nm));
             CGAL::mst_orient_normals(points, k, CGAL::parameters::point_map(pm).normal_map(nm));
           } else {
             const auto orientation =
                 method == "mst" ? dirfield::Normal_orientation::mst : dirfield::Normal_orientation::global;
             dirfield::estimate_normals(points,
                                        dirfield::parameters::point_map(pm).normal_map(nm).normal_orientation(orientation));
           }
         })
      .seconds;
}

void run(const Corpus_mesh& mesh, const std::string& input, const std::vector<Point>& points,
         const std::vector<Vector>& truth, const std::vector<std::string>& methods,
         std::map<std::string, std::pair<std::size_t, std::size_t>>& totals) {
  bench::Json json;
  json.field("shape", mesh.name).field("input", input).field("points", double(points.size()))
      .field("genus", double(mesh.genus)).field("components", double(mesh.components));
  for (const auto& method : methods) {
    std::vector<Point_with_normal> work;
    for (const Point& p : points) work.emplace_back(p, Vector(0, 0, 0));
    const double seconds = estimate(method, work);
    const Quality q = compare(work, truth);
    json.field(method + "_flipped", double(q.flipped)).field(method + "_mean_degrees", q.mean_degrees)
        .field(method + "_within_10", q.within_10).field(method + "_seconds", seconds);
    totals[method].first += q.flipped;
    totals[method].second += q.flipped > 0;
  }
  std::cout << json.str() << std::endl;
}

void speed(const std::string& name, const std::vector<Point>& points) {
  const int repeats = points.size() > 100000 ? 1 : 3;
  std::vector<Point_with_normal> work;
  auto fresh = [&] {
    work.clear();
    for (const Point& p : points) work.emplace_back(p, Vector(0, 0, 0));
  };
  double dirfield_seconds = 0, cgal_seconds = 0;
  std::vector<double> a, b;
  for (int r = 0; r != repeats; ++r) {
    fresh();
    a.push_back(estimate("global", work));
    fresh();
    b.push_back(estimate("cgal", work));
  }
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  dirfield_seconds = a[a.size() / 2];
  cgal_seconds = b[b.size() / 2];
  std::cout << bench::Json()
                   .field("speed", name)
                   .field("points", double(points.size()))
                   .field("dirfield_seconds", dirfield_seconds)
                   .field("cgal_jet_mst_seconds", cgal_seconds)
                   .field("ratio", dirfield_seconds / cgal_seconds)
                   .field("machine", bench::machine())
                   .str()
            << std::endl;
}

Options parse(int argc, char** argv) {
  Options o;
  bench::parse_options(argc, argv, [&](const std::string& arg, const std::function<std::string()>& next) {
    if (arg == "--folder") o.folder = next();
    else if (arg == "--min-vertices") o.min_vertices = std::stoul(next());
    else if (arg == "--samples") o.samples = std::stoul(next());
    else if (arg == "--noise") o.noise = std::stod(next());
    else if (arg == "--seed") o.seed = unsigned(std::stoul(next()));
    else if (arg == "--only") o.only = next();
    else if (arg == "--orientation") o.orientation = next();
    else if (arg == "--speed") o.speed = true;
    else if (arg == "--sphere") o.sphere = std::stoul(next());
    else return false;
    return true;
  });
  return o;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options options = parse(argc, argv);
  if (options.speed) {
    const auto bunny = dirfield_programs::read_closed_mesh(dirfield_data::file("meshes/bunny00.off"), 0);
    if (!bunny) throw std::runtime_error("meshes/bunny00.off: missing or not a closed mesh");
    speed("bunny00.off vertices", bunny->vertices);
    std::vector<Point> sphere;
    for (const auto& p : bench::sphere(options.sphere)) sphere.push_back(p);
    speed("unit sphere samples", sphere);
    return 0;
  }
  std::vector<std::string> methods{options.orientation};
  if (options.orientation == "all") methods = {"global", "mst", "cgal"};
  std::map<std::string, std::pair<std::size_t, std::size_t>> totals;
  std::size_t shapes = 0;
  for (const auto& file : dirfield_programs::find_closed_meshes(options.folder, options.min_vertices)) {
    if (!options.only.empty() && file.find(options.only) == std::string::npos) continue;
    const auto mesh = dirfield_programs::read_closed_mesh(file, options.min_vertices);
    ++shapes;
    run(*mesh, "vertices", mesh->vertices, mesh->outward_normals, methods, totals);
    if (options.samples > 0) {
      const auto samples = dirfield_programs::resample(*mesh, options.samples, options.noise * mesh->diagonal,
                                                       options.seed);
      run(*mesh, "resampled", samples.points, samples.normals, methods, totals);
    }
  }
  bench::Json summary;
  summary.field("shapes", double(shapes)).field("machine", bench::machine());
  for (const auto& [method, total] : totals)
    summary.field(method + "_flipped", double(total.first)).field(method + "_runs_with_flips", double(total.second));
  std::cout << summary.str() << std::endl;
} catch (const std::exception& e) {
  std::cerr << "corpus: " << e.what() << "\n";
  return 1;
}
