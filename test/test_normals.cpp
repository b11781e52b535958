// Normals: accuracy against analytic and file normals, outward orientation on real closed scans, every
// component oriented, the input policy, degenerate input.
#include "field_support.h"

#include <dirfield/estimate_normals.h>

#include <corpus.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <CGAL/IO/OFF.h>
#include <CGAL/IO/read_points.h>
#include <CGAL/property_map.h>

using test::Point_with_normal;
namespace params = dirfield::parameters;

namespace {

using test::nm;
using test::pm;

/// Angles (degrees) between the normals in `points` and `reference`.
std::vector<double> angles(const std::vector<Point_with_normal>& points, const std::vector<test::Vector>& reference) {
  std::vector<double> out;
  for (std::size_t i = 0; i != points.size(); ++i) out.push_back(test::angle_degrees(points[i].second, reference[i]));
  return out;
}

double fraction_below(const std::vector<double>& values, double limit) {
  return double(std::count_if(values.begin(), values.end(), [&](double v) { return v < limit; })) /
         double(values.size());
}

std::size_t count_above(const std::vector<double>& values, double limit) {
  return std::size_t(std::count_if(values.begin(), values.end(), [&](double v) { return v > limit; }));
}

}  // namespace

TEST_CASE("normals: an analytic sphere gets its exact outward normals", "[normals]") {
  auto points = test::sphere_samples(20000, 11);
  std::vector<test::Vector> exact;
  for (auto& p : points) {
    exact.push_back(p.second);
    p.second = test::Vector(0, 0, 0);
  }
  const auto result = dirfield::estimate_normals(points, params::point_map(pm).normal_map(nm));
  CHECK(result.estimated == points.size());
  CHECK(result.components == 1);
  CHECK(result.closed_components == 1);
  const auto error = angles(points, exact);
  INFO("median " << test::quantile(error, 0.5) << " deg, max " << test::quantile(error, 1.));
  CHECK(test::quantile(error, 1.) < 1.0);
}

TEST_CASE("normals: sphere_20k_normal.xyz with its normals dropped", "[normals][data]") {
  DIRFIELD_REQUIRE_DATA("points_3/sphere_20k_normal.xyz");
  std::vector<Point_with_normal> points;
  REQUIRE(CGAL::IO::read_points(dirfield_data::file("points_3/sphere_20k_normal.xyz"), std::back_inserter(points),
                                CGAL::parameters::point_map(pm).normal_map(nm)));
  REQUIRE(points.size() == 21000);
  std::vector<test::Vector> file;
  for (auto& p : points) {
    file.push_back(p.second);
    p.second = test::Vector(0, 0, 0);
  }
  // The file is a noisy sphere (radii 0.84 to 1.19) and its normals are CGAL's PCA normals over 29 neighbors:
  // neighboring file normals differ by up to 70 degrees. The same estimator reproduces them as lines.
  auto pca = points;
  dirfield::estimate_normals(pca, params::point_map(pm).normal_map(nm).normal_estimator(dirfield::Normal_estimator::pca)
                                      .normal_neighbors(29));
  std::vector<double> line_error;
  std::size_t flipped = 0, inward = 0, file_inward = 0;
  for (std::size_t i = 0; i != points.size(); ++i) {
    const double a = test::angle_degrees(pca[i].second, file[i]);
    line_error.push_back(std::min(a, 180 - a));
    flipped += a > 90;
    inward += pca[i].second * (points[i].first - CGAL::ORIGIN) < 0;
    file_inward += file[i] * (points[i].first - CGAL::ORIGIN) < 0;
  }
  CHECK(fraction_below(line_error, 10) >= 0.999);
  // Orientation: the file's own normals point inward (against p) at `file_inward` points, so they are no
  // ground truth for it; ours must be at least as outward. The count opposite to the file is reported.
  CHECK(inward <= file_inward);
  WARN("sphere_20k_normal.xyz, PCA k=29 + spanning tree: " << flipped << " normals opposite to the file's, "
       << inward << " pointing inward (the file's: " << file_inward << ")");

  // The default (jet fitting, 18 neighbors) smooths less; its figures are reported, not targets.
  dirfield::estimate_normals(points, params::point_map(pm).normal_map(nm));
  const auto jet_error = angles(points, file);
  WARN("sphere_20k_normal.xyz, default jet k=18: " << 100 * fraction_below(jet_error, 10)
                                                   << "% within 10 deg of the file's normals, median "
                                                   << test::quantile(jet_error, 0.5) << " deg");
}

TEST_CASE("normals: the bunny's vertices all point outward", "[normals][data]") {
  DIRFIELD_REQUIRE_DATA("meshes/bunny00.off");
  const auto with_mesh_normals = test::mesh_with_normals(dirfield_data::file("meshes/bunny00.off"));
  REQUIRE(with_mesh_normals.size() == 37706);
  std::vector<test::Vector> mesh;
  std::vector<Point_with_normal> points;
  for (const auto& [p, n] : with_mesh_normals) {
    mesh.push_back(n);
    points.emplace_back(p, test::Vector(0, 0, 0));
  }
  dirfield::estimate_normals(points, params::point_map(pm).normal_map(nm));
  const auto error = angles(points, mesh);
  INFO("median " << test::quantile(error, 0.5) << " deg, 99th percentile " << test::quantile(error, 0.99));
  CHECK(count_above(error, 90) == 0);
  // The range was not reordered (CGAL's mst_orient_normals reorders what it is given).
  for (std::size_t i = 0; i != points.size(); ++i) REQUIRE(points[i].first == with_mesh_normals[i].first);
}

namespace {

/// The normals estimated for `points`, and how many oppose `truth`.
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag>
std::size_t flipped_against(const std::vector<dirfield_programs::Corpus_mesh::Point>& points,
                            const std::vector<dirfield_programs::Corpus_mesh::Vector>& truth,
                            dirfield::Normal_orientation orientation, std::vector<test::Vector>* normals = nullptr) {
  std::vector<Point_with_normal> work;
  for (const auto& p : points) work.emplace_back(test::Point(p.x(), p.y(), p.z()), test::Vector(0, 0, 0));
  dirfield::estimate_normals<ConcurrencyTag>(work, params::point_map(pm).normal_map(nm).normal_orientation(orientation));
  std::size_t flipped = 0;
  for (std::size_t i = 0; i != work.size(); ++i)
    flipped += work[i].second.x() * truth[i].x() + work[i].second.y() * truth[i].y() + work[i].second.z() * truth[i].z() < 0;
  if (normals)
    for (const auto& p : work) normals->push_back(p.second);
  return flipped;
}

}  // namespace

// Closed meshes of CGAL's demo data with thin parts, as point clouds: the mesh vertices (the truth: their
// area-weighted outward normals) and 30,000 area-uniform samples with noise of 0.05% of the diagonal along
// the normal (the truth: the interpolated vertex normals). The anchor's flukes and shank and the two
// interlinked thin tori of knot2 are parts whose two sides lie within the fitting neighborhoods; CGAL's
// spanning tree flips some of them (benchmark/corpus runs every closed mesh of the archive).
TEST_CASE("normals: thin parts of closed meshes all point outward", "[normals][data]") {
  for (const std::string name : {"anchor_dense.off", "knot2.off"}) {
    DIRFIELD_REQUIRE_DATA("meshes/" + name);
    const auto mesh = dirfield_programs::read_closed_mesh(dirfield_data::file("meshes/" + name), 1000);
    REQUIRE(mesh);
    const auto samples = dirfield_programs::resample(*mesh, 30000, 0.0005 * mesh->diagonal, 1);
    const std::size_t on_vertices = flipped_against(mesh->vertices, mesh->outward_normals, dirfield::Normal_orientation::global);
    const std::size_t on_samples = flipped_against(samples.points, samples.normals, dirfield::Normal_orientation::global);
    const std::size_t mst = flipped_against(mesh->vertices, mesh->outward_normals, dirfield::Normal_orientation::mst);
    INFO(name << ": flipped " << on_vertices << " of " << mesh->vertices.size() << " vertices, " << on_samples
              << " of 30000 samples (spanning tree on the vertices: " << mst << ")");
    CHECK(on_vertices == 0);
    CHECK(on_samples == 0);
  }
  // The spanning tree is no match on the anchor's vertices: the test tells the two apart.
  DIRFIELD_REQUIRE_DATA("meshes/anchor_dense.off");
  const auto anchor = dirfield_programs::read_closed_mesh(dirfield_data::file("meshes/anchor_dense.off"), 1000);
  CHECK(flipped_against(anchor->vertices, anchor->outward_normals, dirfield::Normal_orientation::mst) > 0);
}

TEST_CASE("normals: the global orientation is the same at 1 and 2 threads", "[normals][data]") {
  DIRFIELD_REQUIRE_DATA("meshes/anchor_dense.off");
  const auto mesh = dirfield_programs::read_closed_mesh(dirfield_data::file("meshes/anchor_dense.off"), 1000);
  REQUIRE(mesh);
  const auto samples = dirfield_programs::resample(*mesh, 30000, 0.0005 * mesh->diagonal, 2);
  std::vector<test::Vector> sequential;
  flipped_against<CGAL::Sequential_tag>(samples.points, samples.normals, dirfield::Normal_orientation::global,
                                        &sequential);
#ifdef CGAL_LINKED_WITH_TBB
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    std::vector<test::Vector> parallel;
    flipped_against<CGAL::Parallel_tag>(samples.points, samples.normals, dirfield::Normal_orientation::global, &parallel);
    REQUIRE(parallel.size() == sequential.size());
    std::size_t different = 0;
    for (std::size_t i = 0; i != parallel.size(); ++i) different += !(parallel[i] == sequential[i]);
    INFO("threads: " << threads);
    CHECK(different == 0);
  }
#else
  WARN("built without TBB: only the sequential orientation was run");
#endif
}

TEST_CASE("normals: every component is oriented, outward", "[normals]") {
  // Two far spheres and a small far blob: the spanning tree from the highest point reaches one of them only.
  std::vector<Point_with_normal> points = test::sphere_samples(3000, 1);
  const auto second = test::sphere_samples(2000, 2, 0.5, test::Point(20, 0, 0));
  const auto third = test::sphere_samples(40, 3, 0.1, test::Point(0, 30, 0));
  points.insert(points.end(), second.begin(), second.end());
  points.insert(points.end(), third.begin(), third.end());
  std::vector<test::Point> centers;
  for (std::size_t i = 0; i != points.size(); ++i)
    centers.push_back(i < 3000 ? test::Point(0, 0, 0) : i < 5000 ? test::Point(20, 0, 0) : test::Point(0, 30, 0));
  for (const auto orientation : {dirfield::Normal_orientation::global, dirfield::Normal_orientation::mst}) {
    for (auto& p : points) p.second = test::Vector(0, 0, 0);
    const auto result = dirfield::estimate_normals(points, params::point_map(pm).normal_map(nm).normal_orientation(orientation));
    CHECK(result.components == 3);
    if (orientation == dirfield::Normal_orientation::mst)
      CHECK(result.oriented_by_mst + result.points_in_extra_components == points.size());
    else  // the two spheres; the 40-point blob is too small for the winding-number test to call it closed
      CHECK(result.closed_components >= 2);
    std::size_t inward = 0;
    for (std::size_t i = 0; i != points.size(); ++i)
      if (points[i].second * (points[i].first - centers[i]) <= 0) ++inward;
    CHECK(inward == 0);
  }
}

TEST_CASE("normals: the input policy (use, estimate, repair)", "[normals]") {
  using Catch::Matchers::Contains;
  auto points = test::sphere_samples(5000, 21);
  const auto exact = points;
  points[17].second = test::Vector(0, 0, 0);
  points[123].second = test::Vector(std::nan(""), 0, 1);
  points[4000].second = test::Vector(2, 0, std::numeric_limits<double>::infinity());
  const auto np = params::point_map(pm).normal_map(nm);

  auto use = points;
  CHECK_THROWS_AS(dirfield::prepare_normals(use, np), dirfield::Invalid_input);
  CHECK_THROWS_WITH(dirfield::prepare_normals(use, np), Contains("normal 17"));

  auto repair = points;
  for (std::size_t i = 0; i != repair.size(); ++i) repair[i].second = repair[i].second * 3.;  // not unit
  const auto result = dirfield::prepare_normals(repair, np.input_normals(dirfield::Input_normals::repair));
  CHECK(result.repaired == 3);
  for (std::size_t i : {17, 123, 4000}) CHECK(test::angle_degrees(repair[i].second, exact[i].second) < 2);
  for (std::size_t i = 0; i != repair.size(); ++i) {
    REQUIRE(std::abs(repair[i].second.squared_length() - 1) < 1e-12);  // normalized
    if (i != 17 && i != 123 && i != 4000) REQUIRE((repair[i].second - exact[i].second).squared_length() < 1e-24);
  }

  auto estimate = points;
  dirfield::prepare_normals(estimate, np.input_normals(dirfield::Input_normals::estimate));
  for (std::size_t i = 0; i != estimate.size(); ++i) REQUIRE(test::angle_degrees(estimate[i].second, exact[i].second) < 2);
}

TEST_CASE("normals: tiny and degenerate inputs give finite normals or a clear error", "[normals][errors]") {
  std::vector<Point_with_normal> two = {{test::Point(0, 0, 0), {}}, {test::Point(1, 0, 0), {}}};
  CHECK_THROWS_WITH(dirfield::estimate_normals(two, params::point_map(pm).normal_map(nm)),
                    Catch::Matchers::Contains("at least 3 points"));

  std::vector<Point_with_normal> triangle = {{test::Point(0, 0, 0), {}}, {test::Point(1, 0, 0), {}},
                                             {test::Point(0, 1, 0), {}}};
  for (int degree : {0, -1, 5})  // CGAL's jet fitting would stop at a precondition
    CHECK_THROWS_WITH(dirfield::estimate_normals(triangle, params::point_map(pm).normal_map(nm).degree_fitting(degree)),
                      Catch::Matchers::Contains("degree_fitting"));
  dirfield::estimate_normals(triangle, params::point_map(pm).normal_map(nm));
  for (const auto& p : triangle) CHECK(std::abs(std::abs(p.second.z()) - 1) < 1e-9);

  std::vector<Point_with_normal> line, same;
  for (int i = 0; i != 30; ++i) line.push_back({test::Point(i, 2 * i, 0), {}});
  for (int i = 0; i != 30; ++i) same.push_back({test::Point(1, 1, 1), {}});
  // No tangent plane anywhere (CGAL's jet fitting divided by zero on the equal points): refused.
  for (auto* points : {&line, &same})
    CHECK_THROWS_WITH(dirfield::estimate_normals(*points, params::point_map(pm).normal_map(nm)),
                      Catch::Matchers::Contains("no point has a tangent plane"));

  // Some points without one (a line far from a plane): the fallback +z there, counted.
  std::vector<Point_with_normal> plane_and_line;
  for (int i = 0; i != 30; ++i)
    for (int j = 0; j != 30; ++j) plane_and_line.push_back({test::Point(i, j, 0), {}});
  for (int i = 0; i != 30; ++i) plane_and_line.push_back({test::Point(1000 + i, 0, 0), {}});
  const auto result = dirfield::estimate_normals(plane_and_line, params::point_map(pm).normal_map(nm));
  CHECK(result.fallbacks == 30);
  for (const auto& p : plane_and_line) {
    REQUIRE(std::isfinite(p.second.squared_length()));
    REQUIRE(p.second.squared_length() == Approx(1));
  }
}
