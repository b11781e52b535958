// Maps between surfaces: the unit sphere onto the sphere of radius 2 (the image of p should be 2p), the
// Stanford bunny onto the unit sphere (flipped triangles, coverage, round trip), attribute transfer, and
// bad input.
#include "field_support.h"

#include <dirfield/Surface_map.h>
#include <dirfield/area_balanced_potential.h>
#include <dirfield/compute_direction_field.h>
#include <dirfield/harmonic_map.h>
#include <dirfield/prepare_map_surface.h>

#include <bunny_and_sphere.h>
#include <map_quality.h>

#include <CGAL/Simple_cartesian.h>

using test::nm;
using test::pm;
using test::Point_with_normal;
using Vertex = dirfield::Neighborhood_graph::Vertex;
namespace params = dirfield::parameters;

namespace {

/// The discontinuities ds moved from the unit sphere onto the sphere of radius 2 (same directions, same
/// angular radii).
std::vector<dirfield::Discontinuity> doubled(const std::vector<dirfield::Discontinuity>& ds) {
  std::vector<dirfield::Discontinuity> out;
  for (dirfield::Discontinuity d : ds) {
    d.center = CGAL::ORIGIN + (d.center - CGAL::ORIGIN) * 2;
    d.radius *= 2;
    out.push_back(d);
  }
  return out;
}

/// Relative errors |image - 2 p| / 2 of a map from the unit sphere onto the sphere of radius 2.
std::vector<double> doubling_errors(const std::vector<Point_with_normal>& points, const dirfield::Mapped_points& m) {
  std::vector<double> e;
  for (std::size_t i = 0; i != points.size(); ++i)
    if (m.mapped[i]) e.push_back(std::sqrt(CGAL::squared_distance(m.image[i], dirfield::internal::to_work_point(CGAL::ORIGIN + (points[i].first - CGAL::ORIGIN) * 2))) / 2);
  return e;
}

}  // namespace

TEST_CASE("map: the unit sphere onto the sphere of radius 2, with one and with two sources and sinks", "[map][sphere][slow]") {
  auto a = test::sphere_samples(20000, 1, 1), b = test::sphere_samples(30000, 2, 2);
  const double s = std::sqrt(0.5);
  std::vector<dirfield::Discontinuity> ds;
  SECTION("one source, one sink") { ds = test::poles(0.1); }
  SECTION("two sources, two sinks") {
    ds = {dirfield::Discontinuity::source(test::Point(s, 0, s), 0.1), dirfield::Discontinuity::source(test::Point(-s, 0, s), 0.1),
          dirfield::Discontinuity::sink(test::Point(0, s, -s), 0.1), dirfield::Discontinuity::sink(test::Point(0, -s, -s), 0.1)};
  }
  auto on_a = dirfield::prepare_map_surface(a, params::point_map(pm).normal_map(nm).discontinuities(ds));
  auto on_b = dirfield::prepare_map_surface(b, params::point_map(pm).normal_map(nm).discontinuities(doubled(ds)));
  // Two sources and two sinks on a sphere need two saddles (the indices sum to 2); one of each, none.
  for (const auto* side : {&on_a, &on_b}) {
    CHECK(side->spurious.size() == (ds.size() == 2 ? 0u : 2u));
    for (const auto& saddle : side->spurious) CHECK(saddle.index == -1);
  }
  REQUIRE(on_a.fan->complete());
  const dirfield::Surface_map a_to_b(*on_a.fan, *on_b.fan), b_to_a(*on_b.fan, *on_a.fan);
  CHECK(a_to_b.unmatched_sources().empty());

  const auto m = dirfield::map_points(a_to_b, a, params::point_map(pm));
  const std::vector<double> e = doubling_errors(a, m);
  WARN(ds.size() << " discontinuities: " << m.unmapped << " unmapped; |image - 2p| / 2: mean " << test::mean(e)
                 << ", p99 " << test::quantile(e, 0.99) << ", max " << test::quantile(e, 1) << "; "
                 << on_a.fan->number_of_lines() << " + " << on_b.fan->number_of_lines() << " fan streamlines");
  CHECK(m.unmapped == 0);
  // Every point within 1% of the diagonal of where it belongs, the mean and the 99th percentile well inside.
  CHECK(test::mean(e) < 0.002);
  CHECK(test::quantile(e, 0.99) < 0.005);
  CHECK(test::quantile(e, 1) < 0.01);
  // The saddles the map found (at the poles, where the separatrices meet), both kept.
  const auto saddles = a_to_b.saddles();
  CHECK(saddles.size() == (ds.size() == 2 ? 0u : 2u));
  for (const auto& q : saddles) CHECK(std::abs(std::abs(q.z()) - 1) + std::hypot(q.x(), q.y()) < 0.02);

  // Back from the images: the round trip lands on the start.
  std::vector<test::Point> images;
  for (const auto& q : m.image) images.emplace_back(q.x(), q.y(), q.z());
  const auto back = dirfield::map_points(b_to_a, images);
  std::vector<double> trip;
  for (std::size_t i = 0; i != a.size(); ++i)
    if (m.mapped[i] && back.mapped[i]) trip.push_back(std::sqrt(CGAL::squared_distance(back.image[i], dirfield::internal::to_work_point(a[i].first))));
  WARN("round trip: p99.9 " << test::quantile(trip, 0.999) << ", max " << test::quantile(trip, 1));
  CHECK(test::quantile(trip, 0.999) < 0.01 * std::sqrt(12.));  // 1% of the bounding box's diagonal

  if (ds.size() == 2) {
    // The map itself, without the fields' error: with the exact meridian field at the samples of both
    // spheres, every image is within 1% of the radius of 2p.
    for (auto* side : {&on_a, &on_b}) {
      auto& field = side->field->field;
      for (dirfield::Neighborhood_graph::Vertex v = 0; v != side->field->graph.number_of_vertices(); ++v) {
        const auto p = side->field->graph.point(v) - CGAL::ORIGIN;
        if (!field.is_constrained(v)) field.set_direction(v, dirfield::internal::Vector(0, 0, -1) + p * (p.z() / p.squared_length()));
      }
    }
    // Progress by length here: the harmonic potential's own error (its level sets are within 0.006 of
    // circles of latitude) would move the images along the meridians.
    const dirfield::Map_surface::Fan exact_a(*on_a.sample, *on_a.project, params::discontinuities(ds));
    const dirfield::Map_surface::Fan exact_b(*on_b.sample, *on_b.project, params::discontinuities(doubled(ds)));
    const auto exact = dirfield::map_points(dirfield::Surface_map(exact_a, exact_b), a, params::point_map(pm));
    const std::vector<double> ee = doubling_errors(a, exact);
    WARN("with the exact field: |image - 2p| / 2: mean " << test::mean(ee) << ", max " << test::quantile(ee, 1));
    CHECK(exact.unmapped == 0);
    CHECK(test::quantile(ee, 1) < 0.01);
  }

  // The same map from points of another kernel.
  using Float_kernel = CGAL::Simple_cartesian<float>;
  std::vector<Float_kernel::Point_3> floats;
  for (std::size_t i = 0; i != 200; ++i) floats.emplace_back(float(a[i].first.x()), float(a[i].first.y()), float(a[i].first.z()));
  const auto mf = dirfield::map_points(a_to_b, floats);
  for (std::size_t i = 0; i != floats.size(); ++i)
    if (mf.mapped[i] && m.mapped[i]) CHECK(std::sqrt(CGAL::squared_distance(mf.image[i], m.image[i])) < 1e-3);
}

TEST_CASE("map: attributes go through the map both ways", "[map][transfer]") {
  auto a = test::sphere_samples(8000, 3, 1), b = test::sphere_samples(10000, 4, 2);
  const auto on_a = dirfield::prepare_map_surface(a, params::point_map(pm).normal_map(nm).discontinuities(test::poles(0.15)));
  const auto on_b = dirfield::prepare_map_surface(b, params::point_map(pm).normal_map(nm).discontinuities(doubled(test::poles(0.15))));
  const dirfield::Surface_map a_to_b(*on_a.fan, *on_b.fan);
  const auto m = dirfield::map_points(a_to_b, a, params::point_map(pm));
  // B's height z read at the images of A's points is the images' height (the map's own error aside).
  std::vector<double> height(b.size());
  std::vector<std::array<std::uint8_t, 3>> color(b.size());
  for (std::size_t i = 0; i != b.size(); ++i) {
    height[i] = b[i].first.z();
    color[i] = {std::uint8_t(b[i].first.x() > 0 ? 255 : 0), 0, std::uint8_t(b[i].first.y() > 0 ? 255 : 0)};
  }
  const auto z = dirfield::transfer_attribute(m, on_b.field->graph, height, 99.);
  const auto c = dirfield::transfer_attribute(m, on_b.field->graph, color, {7, 7, 7}, dirfield::Transfer::nearest);
  std::vector<double> error;
  std::size_t right_quadrant = 0, clear = 0;
  for (std::size_t i = 0; i != a.size(); ++i) {
    REQUIRE(m.mapped[i]);
    error.push_back(std::abs(z[i] - m.image[i].z()));
    // Away from the quadrants' borders the nearest sample's color is the quadrant's.
    if (std::abs(m.image[i].x()) < 0.1 || std::abs(m.image[i].y()) < 0.1) continue;
    ++clear;
    const auto& q = m.image[i];
    right_quadrant += c[i][0] == (q.x() > 0 ? 255 : 0) && c[i][2] == (q.y() > 0 ? 255 : 0) && c[i][1] == 0;
  }
  WARN("transferred height: mean error " << test::mean(error) << ", max " << test::quantile(error, 1) << "; colors right "
                                         << right_quadrant << " of " << clear);
  // A linear fit keeps the sphere's curvature term, h^2 / 2R = 0.005 here (h = 0.14, R = 2).
  CHECK(test::quantile(error, 0.99) < 0.01);
  CHECK(right_quadrant == clear);
  // Transfer::average cannot average what is not a number.
  const std::vector<std::string> names(b.size(), "b");
  CHECK_THROWS_AS(dirfield::transfer_attribute(m, on_b.field->graph, names, std::string("-")), dirfield::Invalid_input);
  CHECK(dirfield::transfer_attribute(m, on_b.field->graph, names, std::string("-"), dirfield::Transfer::nearest)[0] == "b");
}

TEST_CASE("map: the Stanford bunny onto the unit sphere", "[map][data]") {
  DIRFIELD_REQUIRE_DATA("meshes/bunny00.off");
  DIRFIELD_REQUIRE_DATA("points_3/sphere_20k_normal.xyz");
  static dirfield_programs::Bunny_and_sphere<test::K> data;  // read once for both sections
  auto& bunny = data.bunny;
  auto& sphere = data.sphere;
  const auto& vertices = data.vertices;
  const auto& faces = data.faces;
  std::vector<dirfield::Discontinuity> on_bunny, on_sphere;
  SECTION("a source on the head, a sink under the body") {
    on_bunny = data.on_bunny(1);
    on_sphere = data.on_sphere(1);
  }
  SECTION("two sources (head, back) and two sinks (under the body, the front feet), alike on the sphere") {
    on_bunny = data.on_bunny(2);
    on_sphere = data.on_sphere(2);
  }
  const bool two = on_bunny.size() == 4;
  const auto a = dirfield::prepare_map_surface(bunny, params::point_map(pm).normal_map(nm).discontinuities(on_bunny));
  const auto b = dirfield::prepare_map_surface(sphere, params::point_map(pm).normal_map(nm).discontinuities(on_sphere));
  // Two sources and two sinks need two saddles on each.
  WARN("singularities besides the user's: " << a.spurious.size() << " on the bunny, " << b.spurious.size() << " on the sphere");
  CHECK(a.spurious.size() == (two ? 2u : 0u));
  CHECK(b.spurious.size() == (two ? 2u : 0u));
  const dirfield::Surface_map to_sphere(*a.fan, *b.fan), to_bunny(*b.fan, *a.fan);
  CHECK(to_sphere.unmatched_sources().empty());
  const auto m = dirfield::map_points(to_sphere, bunny, params::point_map(pm));
  const auto cover = dirfield_programs::sphere_cover(vertices, faces, m, on_bunny);
  WARN("bunny onto the sphere: " << m.unmapped << " of " << bunny.size() << " unmapped; " << cover.flipped << " of "
                                 << cover.triangles << " triangles flipped (" << 100. * double(cover.flipped) / double(cover.triangles)
                                 << "%), " << cover.flipped_outside << " outside the spheres; areas / 4 pi: signed "
                                 << cover.signed_area << ", unsigned " << cover.unsigned_area);
  for (std::size_t i = 0, shown = 0; i != bunny.size(); ++i)
    if (!m.mapped[i] && shown++ < 5) {
      const auto& c = m.coordinates[i];
      WARN("unmapped " << bunny[i].first << ": region " << int(c.region) << " source " << c.source << " sink " << c.sink << " theta " << c.theta << " along " << c.along);
    }
  if (two) {  // every point mapped; the figures reported
    CHECK(m.unmapped == 0);
    return;
  }
  CHECK(double(cover.flipped) <= 0.001 * double(cover.triangles));
  CHECK(cover.flipped_outside == 0);
  CHECK(std::abs(cover.signed_area - 1) <= 0.01);
  CHECK(std::abs(cover.unsigned_area - 1) <= 0.02);

  std::vector<test::Point> images;
  for (const auto& q : m.image) images.emplace_back(q.x(), q.y(), q.z());
  const auto back = dirfield::map_points(to_bunny, images);
  const double close = dirfield_programs::round_trip_share(vertices, m, back, 0.01 * data.diagonal());
  WARN("round trip within 1% of the diagonal: " << 100 * close << "% of the points");
  CHECK(close >= 0.999);
}

TEST_CASE("map: the harmonic map takes the bunny onto spheres and placements its fan map folded on", "[map][data][harmonic]") {
  DIRFIELD_REQUIRE_DATA("meshes/bunny00.off");
  DIRFIELD_REQUIRE_DATA("points_3/sphere_20k_normal.xyz");  // read by the shared setup
  static dirfield_programs::Bunny_and_sphere<test::K> data;  // read once for all sections
  auto& bunny = data.bunny;
  std::vector<dirfield::Discontinuity> on_bunny = data.on_bunny(1);
  double radius = 3;
  std::size_t samples = 25000;
  SECTION("the test's source and sink, onto a sphere of radius 3 with 25,000 random samples") {}
  SECTION("the source on the highest point (an ear's tip), onto the same sphere") {
    std::size_t top = 0;
    for (std::size_t i = 0; i != data.vertices.size(); ++i)
      if (data.vertices[i].y() > data.vertices[top].y()) top = i;
    on_bunny[0] = dirfield::Discontinuity::source(data.vertices[top], 0.05).with_reference(test::Vector(0, 0, 1));
  }
  SECTION("the test's source and sink, onto a sphere of radius 0.5 with 100,000 random samples") {
    radius = 0.5;
    samples = 100000;
  }
  auto sphere = test::sphere_samples(samples, 7, radius);
  const std::vector<dirfield::Discontinuity> on_sphere = {
      dirfield::Discontinuity::source(test::Point(0, radius, 0), 0.1 * radius).with_reference(test::Vector(0, 0, 1)),
      dirfield::Discontinuity::sink(test::Point(0, -radius, 0), 0.1 * radius)};
  std::vector<std::size_t> bunny_index;  // the input index of each of the bunny chart's samples
  const auto chart = [](std::vector<Point_with_normal>& points, const std::vector<dirfield::Discontinuity>& ds,
                        std::vector<std::size_t>* input_index = nullptr) {
    const dirfield::Neighborhood_graph graph = dirfield::build_neighborhood_graph(points, params::point_map(pm));
    const dirfield::Direction_field field = dirfield::make_direction_field(points, graph, params::point_map(pm).normal_map(nm));
    for (Vertex v = 0; input_index && v != graph.number_of_vertices(); ++v) input_index->push_back(graph.input_index(v));
    return dirfield::harmonic_chart(graph, field, params::discontinuities(ds));
  };
  const dirfield::Harmonic_chart a = chart(bunny, on_bunny, &bunny_index), b = chart(sphere, on_sphere);
  // The chart's coordinates on the bunny's mesh are no rougher than smooth functions on it: the coordinate
  // functions, and the mesh's own harmonic potential, whose gradient is as uneven as theirs (where it is
  // large, near a disc, the roughness measure's global scale reads it as rough).
  std::vector<double> t(bunny.size()), theta(bunny.size());
  for (Vertex v = 0; v != a.size(); ++v) t[bunny_index[v]] = a.t(v), theta[bunny_index[v]] = a.theta(v);
  const double margin = 0.01 * data.diagonal();
  const auto near_disc = [&](std::size_t i) {
    for (const auto& d : on_bunny)
      if (std::sqrt(CGAL::squared_distance(dirfield::internal::to_work_point(data.vertices[i]), d.center)) <= d.radius + margin)
        return true;
    return false;
  };
  const auto rough = [&](const std::vector<double>& f, double period) {
    return dirfield_programs::roughness(bunny.size(), data.faces, [&](std::size_t i) { return f[i]; }, period, near_disc);
  };
  const double coordinates = dirfield_programs::coordinate_roughness(data.vertices, data.faces, near_disc);
  const std::vector<double> exact = dirfield_programs::mesh_harmonic_potential(data.vertices, data.faces, on_bunny);
  REQUIRE(exact.size() == bunny.size());
  const double potential = rough(exact, 0.), rough_t = rough(t, 0.), rough_theta = rough(theta, 2 * M_PI);
  WARN("roughness on the bunny's mesh (99th percentile of |umbrella Laplacian| over the median edge difference): t "
       << rough_t << ", theta " << rough_theta << "; the coordinate functions at most " << coordinates
       << ", the mesh's own harmonic potential " << potential);
  CHECK(rough_t <= 1.2 * std::max(coordinates, potential));
  CHECK(rough_theta <= 1.2 * std::max(coordinates, potential));
  const auto m = dirfield::map_points(a, b, bunny, params::point_map(pm));
  const auto cover = dirfield_programs::sphere_cover(data.vertices, data.faces, m, on_bunny);
  std::vector<test::Point> images;
  for (const auto& q : m.image) images.emplace_back(q.x(), q.y(), q.z());
  const auto back = dirfield::map_points(b, a, images);
  const double close = dirfield_programs::round_trip_share(data.vertices, m, back, 0.01 * data.diagonal());
  WARN("harmonic map, bunny onto the sphere of radius " << radius << " (" << samples << " samples): " << m.unmapped
       << " unmapped, " << cover.flipped << " of " << cover.triangles << " triangles flipped, " << cover.flipped_outside
       << " outside the discs; areas / 4 pi: signed " << cover.signed_area << ", unsigned " << cover.unsigned_area
       << "; round trip within 1% of the diagonal: " << 100 * close << "%");
  CHECK(m.unmapped == 0);
  CHECK(double(cover.flipped) <= 0.001 * double(cover.triangles));
  CHECK(cover.flipped_outside == 0);
  CHECK(std::abs(cover.signed_area - 1) <= 0.01);
  CHECK(std::abs(cover.unsigned_area - 1) <= 0.02);
  CHECK(close >= 0.999);
}

TEST_CASE("map: a harmonic chart whose coordinates collapse maps nothing and says so", "[map][harmonic][errors]") {
  // Every sample at the same canonical point (no coordinates to tell them apart): no triangulation, every
  // point reported unmapped, no crash; coordinates that are not finite are refused.
  auto samples = test::sphere_samples(500, 3);
  const auto graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
  const auto field = dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm));
  const dirfield::internal::Large_vector<double> half(samples.size(), 0.5), zero(samples.size(), 0.);
  const dirfield::Harmonic_chart flat(graph, field, half, zero);
  CHECK(flat.faces().empty());
  const auto m = dirfield::map_points(flat, flat, samples, params::point_map(pm));
  CHECK(m.unmapped == samples.size());
  dirfield::internal::Large_vector<double> bad = half;
  bad[7] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(dirfield::Harmonic_chart(graph, field, bad, zero), dirfield::Invalid_input);
}

TEST_CASE("map: the area-balanced potential keeps the level sets and labels them by the area below", "[map][balance]") {
  const auto points = test::sphere_samples(20000, 5, 1);
  const auto graph = dirfield::build_neighborhood_graph(points, params::point_map(pm));
  const auto field = dirfield::make_direction_field(points, graph, params::point_map(pm).normal_map(nm));
  // On the unit sphere the area below the height z is (1 + z) / 2 of the whole (Archimedes), so for
  // u = (s + s^2) / 2 with s = (1 + z) / 2 the area share at level u is s: the result should be s.
  std::vector<double> s(graph.number_of_vertices()), u(s.size());
  for (Vertex v = 0; v != s.size(); ++v) {
    s[v] = (1 + graph.point(v).z()) / 2;
    u[v] = (s[v] + s[v] * s[v]) / 2;
  }
  const auto b = dirfield::area_balanced_potential(graph, field, u);
  std::vector<double> error, inner;
  for (Vertex v = 0; v != s.size(); ++v) {
    error.push_back(std::abs(b[v] - s[v]));
    if (s[v] > 0.1 && s[v] < 0.9) inner.push_back(error.back());
  }
  WARN("area-balanced potential against the area share: mean " << test::mean(error) << ", max " << test::quantile(error, 1)
                                                               << "; for s in (0.1, 0.9) max " << test::quantile(inner, 1));
  // Within the range the smoothing (0.02 in u) changes little; at the ends (the poles) the difference
  // between the area share and u turns from slope 1 inside to -1 outside, and the smoothing rounds that
  // corner by about a third of its width.
  CHECK(test::quantile(inner, 1) < 0.002);
  CHECK(test::quantile(error, 1) < 0.02);
  CHECK(test::mean(error) < 0.001);
  // Nondecreasing in u: the level sets stay.
  std::vector<Vertex> order(s.size());
  std::iota(order.begin(), order.end(), Vertex(0));
  std::sort(order.begin(), order.end(), [&](Vertex x, Vertex y) { return u[x] < u[y]; });
  for (std::size_t i = 1; i != order.size(); ++i) REQUIRE(b[order[i]] >= b[order[i - 1]]);
  // The same at one thread; bad input refused.
  CHECK(dirfield::area_balanced_potential<CGAL::Sequential_tag>(graph, field, u) == b);
  CHECK_THROWS_AS(dirfield::area_balanced_potential(graph, field, std::vector<double>(3, 0.)), dirfield::Invalid_input);
  u[7] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(dirfield::area_balanced_potential(graph, field, u), dirfield::Invalid_input);
  u[7] = 0;
  CHECK_THROWS_AS(dirfield::area_balanced_potential(graph, field, u, 0.), dirfield::Invalid_input);
  // A constant potential labels every point alike.
  const auto flat = dirfield::area_balanced_potential(graph, field, std::vector<double>(s.size(), 0.3));
  CHECK(std::all_of(flat.begin(), flat.end(), [](double x) { return x == 0.5; }));
}

TEST_CASE("map: surfaces with different numbers of sources or sinks are refused", "[map][errors]") {
  auto a = test::sphere_samples(3000, 5, 1);
  const auto two = dirfield::prepare_map_surface(a, params::point_map(pm).normal_map(nm).discontinuities(test::poles(0.2)));
  const auto one = dirfield::prepare_map_surface(
      a, params::point_map(pm).normal_map(nm).discontinuities(std::vector<dirfield::Discontinuity>{
             dirfield::Discontinuity::source(test::Point(0, 0, 1), 0.2), dirfield::Discontinuity::sink(test::Point(0, 0, -1), 0.2),
             dirfield::Discontinuity::sink(test::Point(1, 0, 0), 0.2)}));
  CHECK_THROWS_AS(dirfield::Surface_map(*two.fan, *one.fan), dirfield::Invalid_input);
}
