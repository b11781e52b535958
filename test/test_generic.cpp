// Generic: the public functions run with Epick, Simple_cartesian<double>, Simple_cartesian<float>, Epeck,
// CGAL::Point_set_3 and a user's own point struct through property maps, and give the same results.
#include "field_support.h"

#include <dirfield/IO/read_points.h>
#include <dirfield/IO/write_PLY.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/compute_direction_field.h>
#include <dirfield/estimate_normals.h>
#include <dirfield/harmonic_map.h>
#include <dirfield/harmonic_polar.h>
#include <dirfield/synthesize_texture.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Point_set_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>

#include <set>

namespace params = dirfield::parameters;

namespace {

/// What a kernel's run produced, in double precision, in input order.
struct Outcome {
  std::vector<std::set<std::size_t>> neighbors;
  double radius = 0;
  std::vector<test::Vector> normals;
  std::vector<test::Vector> directions;  ///< of the harmonically guided field
  std::vector<double> potential;
  std::vector<std::array<std::uint8_t, 3>> colors;  ///< a texture synthesized on that field
  std::vector<test::Vector> exact, multiresolution;  ///< the other field methods' directions
  std::vector<double> theta;                          ///< the harmonic chart's angle
  std::vector<double> polar_theta, polar_r;           ///< harmonic_polar_field's coordinates
  std::vector<test::Vector> polar_directions;         ///< and its field
  double self_map = 0;                                ///< the farthest a sample moves, mapped by its chart onto itself
  std::size_t unmapped = 0;
  std::size_t read_back = 0;
};

/// The whole pipeline with harmonic guidance between the poles, on points that have normals.
template <class PointRange, class NP>
void guided_field(PointRange& points, const NP& np, Outcome& out) {
  const auto result = dirfield::compute_direction_field(
      points, np.discontinuities(test::poles(0.2)).guidance(dirfield::Guidance::harmonic));
  // An exemplar whose pixels all differ: red by column, green by row.
  dirfield::IO::Image exemplar(16, 16);
  for (int y = 0; y != 16; ++y)
    for (int x = 0; x != 16; ++x) exemplar.pixel(x, y)[0] = std::uint8_t(16 * x), exemplar.pixel(x, y)[1] = std::uint8_t(16 * y);
  const auto texture = dirfield::synthesize_texture(result.graph, result.field, exemplar);
  // The exact smoothest field and multiresolution relaxation (with a small coarsest level, to have levels).
  for (const auto method : {dirfield::Field_method::smoothest, dirfield::Field_method::multiresolution}) {
    const auto other = dirfield::compute_direction_field(
        points, np.discontinuities(test::poles(0.2)).field_method(method).coarsest_level_points(500));
    auto& directions = method == dirfield::Field_method::smoothest ? out.exact : out.multiresolution;
    directions.resize(points.size());
    for (std::uint32_t v = 0; v != other.graph.number_of_vertices(); ++v) {
      const auto& d = other.field.direction(v);
      directions[other.graph.input_index(v)] = test::Vector(d.x(), d.y(), d.z());
    }
  }
  // The harmonic chart, and the map of the points (through the user's property map) by it onto itself.
  const auto chart = dirfield::harmonic_chart(result.graph, result.field, np.discontinuities(test::poles(0.2)));
  const auto self = dirfield::map_points(chart, chart, points, np);
  out.unmapped = self.unmapped;
  const auto input = dirfield::internal::copy_points(points, np);
  for (std::size_t i = 0; i != points.size(); ++i)
    out.self_map = std::max(out.self_map, std::sqrt(CGAL::squared_distance(self.image[i], input[i])));
  // The harmonic polar coordinates with their field, on a new field of the same graph.
  auto polar_field = dirfield::make_direction_field(points, result.graph, np);
  const auto polar = dirfield::harmonic_polar_field(points, result.graph, polar_field, np.discontinuities(test::poles(0.2)));
  out.polar_directions.resize(points.size());
  out.polar_theta.resize(points.size());
  out.polar_r.resize(points.size());
  for (std::uint32_t v = 0; v != result.graph.number_of_vertices(); ++v) {
    const std::size_t i = result.graph.input_index(v);
    const auto& d = polar_field.direction(v);
    out.polar_directions[i] = test::Vector(d.x(), d.y(), d.z());
    out.polar_theta[i] = polar.coordinates.theta[v];
    out.polar_r[i] = polar.coordinates.r[v];
  }
  out.theta.resize(points.size());
  out.directions.resize(points.size());
  out.potential.resize(points.size());
  out.colors.resize(points.size());
  for (std::uint32_t v = 0; v != result.graph.number_of_vertices(); ++v) {
    const auto& d = result.field.direction(v);
    out.directions[result.graph.input_index(v)] = test::Vector(d.x(), d.y(), d.z());
    out.potential[result.graph.input_index(v)] = result.harmonic->potential[v];
    out.theta[result.graph.input_index(v)] = chart.theta(v);
    out.colors[result.graph.input_index(v)] = texture.color[v];
  }
}

/// Sphere samples rounded to float, so that every kernel gets exactly the same coordinates.
std::vector<test::Point> input_points(std::size_t n) {
  std::vector<test::Point> out;
  for (const auto& s : test::sphere_samples(n, 77))
    out.emplace_back(float(s.first.x()), float(s.first.y()), float(s.first.z()));
  return out;
}

template <class Kernel>
Outcome run_with_kernel(const std::vector<test::Point>& input, const std::string& scratch) {
  using P = typename Kernel::Point_3;
  using V = typename Kernel::Vector_3;
  using PN = std::pair<P, V>;
  std::vector<PN> points;
  for (const auto& p : input) points.emplace_back(P(p.x(), p.y(), p.z()), V(0, 0, 0));
  const auto np = params::point_map(CGAL::First_of_pair_property_map<PN>()).normal_map(CGAL::Second_of_pair_property_map<PN>());
  Outcome out;
  const auto graph = dirfield::build_neighborhood_graph(points, np);
  out.neighbors = test::neighbor_sets(graph);
  out.radius = graph.radius();
  dirfield::estimate_normals(points, np);
  for (const auto& p : points)
    out.normals.emplace_back(CGAL::to_double(p.second.x()), CGAL::to_double(p.second.y()), CGAL::to_double(p.second.z()));
  guided_field(points, np, out);
  dirfield::IO::write_PLY(scratch + "/kernel.ply", points, np);
  std::vector<PN> back;
  dirfield::IO::read_points(scratch + "/kernel.ply", std::back_inserter(back), np);
  out.read_back = back.size();
  return out;
}

void check_same_field(const Outcome& a, const Outcome& reference, double tolerance_degrees) {
  REQUIRE(a.directions.size() == reference.directions.size());
  double worst = 0, potential = 0;
  for (std::size_t i = 0; i != a.directions.size(); ++i) {
    worst = std::max(worst, test::angle_degrees(a.directions[i], reference.directions[i]));
    worst = std::max(worst, test::angle_degrees(a.exact[i], reference.exact[i]));
    worst = std::max(worst, test::angle_degrees(a.multiresolution[i], reference.multiresolution[i]));
    potential = std::max(potential, std::abs(a.potential[i] - reference.potential[i]));
  }
  double theta = 0, r = 0;
  for (std::size_t i = 0; i != a.theta.size(); ++i)
    theta = std::max(theta, std::abs(std::remainder(a.theta[i] - reference.theta[i], 2 * M_PI)) * 180 / M_PI);
  REQUIRE(a.polar_theta.size() == reference.polar_theta.size());
  for (std::size_t i = 0; i != a.polar_theta.size(); ++i) {  // harmonic_polar_field
    theta = std::max(theta, std::abs(std::remainder(a.polar_theta[i] - reference.polar_theta[i], 2 * M_PI)) * 180 / M_PI);
    worst = std::max(worst, test::angle_degrees(a.polar_directions[i], reference.polar_directions[i]));
    r = std::max(r, std::abs(a.polar_r[i] - reference.polar_r[i]));
  }
  CHECK(r < tolerance_degrees / 100);
  CHECK(worst < tolerance_degrees);
  CHECK(potential < tolerance_degrees / 100);
  CHECK(theta < tolerance_degrees);
  CHECK(a.unmapped == 0);
  CHECK(a.self_map < 1e-9);
  // The texture: the same where the fields agree to rounding; otherwise (float input) only valid.
  const bool from_exemplar = std::all_of(a.colors.begin(), a.colors.end(), [](const auto& c) {
    return c[0] % 16 == 0 && c[1] % 16 == 0 && c[2] == 255;
  });
  CHECK(from_exemplar);
  if (tolerance_degrees <= 1e-6) CHECK(a.colors == reference.colors);
}

void check_same(const Outcome& a, const Outcome& reference, double normal_tolerance_degrees) {
  CHECK(a.neighbors == reference.neighbors);
  CHECK(a.radius == Approx(reference.radius).epsilon(1e-6));
  REQUIRE(a.normals.size() == reference.normals.size());
  double worst = 0;
  for (std::size_t i = 0; i != a.normals.size(); ++i)
    worst = std::max(worst, test::angle_degrees(a.normals[i], reference.normals[i]));
  CHECK(worst < normal_tolerance_degrees);
  check_same_field(a, reference, std::max(1e-6, 30 * normal_tolerance_degrees));
  CHECK(a.read_back == reference.read_back);
}

/// A user's own point type, read and written through property maps.
struct My_point {
  float position[3];
  float normal[3];
  int label;
};

struct My_position_map {
  using key_type = My_point;
  using value_type = CGAL::Epick::Point_3;
  using reference = value_type;
  using category = boost::readable_property_map_tag;
  friend value_type get(My_position_map, const My_point& p) {
    return value_type(p.position[0], p.position[1], p.position[2]);
  }
  friend void put(My_position_map, My_point& p, const value_type& v) {
    for (int i = 0; i != 3; ++i) p.position[i] = float(v[i]);
  }
};

struct My_normal_map {
  using key_type = My_point;
  using value_type = CGAL::Epick::Vector_3;
  using reference = value_type;
  using category = boost::read_write_property_map_tag;
  friend value_type get(My_normal_map, const My_point& p) { return value_type(p.normal[0], p.normal[1], p.normal[2]); }
  friend void put(My_normal_map, My_point& p, const value_type& v) {
    for (int i = 0; i != 3; ++i) p.normal[i] = float(v[i]);
  }
};

}  // namespace

TEST_CASE("generic: Epick, Simple_cartesian<double>, Simple_cartesian<float> and Epeck agree", "[generic]") {
  const std::string dir = test::scratch_folder("kernels");
  const auto input = input_points(3000);
  const Outcome reference = run_with_kernel<CGAL::Simple_cartesian<double>>(input, dir);
  CHECK(reference.read_back == input.size());
  SECTION("Epick") { check_same(run_with_kernel<CGAL::Epick>(input, dir), reference, 1e-9); }
  SECTION("Simple_cartesian<float>") {
    // Normals are stored in float: agreement to float precision.
    check_same(run_with_kernel<CGAL::Simple_cartesian<float>>(input, dir), reference, 1e-3);
  }
  SECTION("Epeck") { check_same(run_with_kernel<CGAL::Epeck>(input_points(3000), dir), reference, 1e-9); }
}

TEST_CASE("generic: a user's point struct through property maps", "[generic]") {
  const std::string dir = test::scratch_folder("user_type");
  const auto input = input_points(3000);
  const Outcome reference = run_with_kernel<CGAL::Simple_cartesian<double>>(input, dir);
  std::vector<My_point> points;
  for (std::size_t i = 0; i != input.size(); ++i)
    points.push_back({{float(input[i].x()), float(input[i].y()), float(input[i].z())}, {0, 0, 0}, int(i)});
  const auto np = params::point_map(My_position_map()).normal_map(My_normal_map());
  CHECK(test::neighbor_sets(dirfield::build_neighborhood_graph(points, np)) == reference.neighbors);
  dirfield::estimate_normals(points, np);
  for (std::size_t i = 0; i != points.size(); ++i) {
    REQUIRE(points[i].label == int(i));  // not reordered
    REQUIRE(test::angle_degrees(test::Vector(points[i].normal[0], points[i].normal[1], points[i].normal[2]),
                                reference.normals[i]) < 1e-3);
  }
  Outcome mine;
  guided_field(points, np, mine);
  check_same_field(mine, reference, 0.03);  // the user's normals are floats
  dirfield::IO::write_PLY(dir + "/user.ply", points, np);
  std::vector<My_point> back;
  const auto info = dirfield::IO::read_points(dir + "/user.ply", std::back_inserter(back), np);
  CHECK(info.has_normals);
  REQUIRE(back.size() == points.size());
  CHECK(back[10].position[2] == points[10].position[2]);
}

TEST_CASE("generic: CGAL::Point_set_3 with its own parameters()", "[generic]") {
  const auto input = input_points(3000);
  const Outcome reference = run_with_kernel<CGAL::Simple_cartesian<double>>(input, test::scratch_folder("ps3"));
  CGAL::Point_set_3<CGAL::Epick::Point_3> points(true);
  for (const auto& p : input) points.insert(CGAL::Epick::Point_3(p.x(), p.y(), p.z()));
  CHECK(test::neighbor_sets(dirfield::build_neighborhood_graph(points, points.parameters())) == reference.neighbors);
  // A CGAL chain continues with dirfield's names through extend().
  dirfield::estimate_normals(points, params::extend(points.parameters()).normal_neighbors(18));
  std::size_t i = 0;
  for (auto index : points) {
    const auto& n = points.normal(index);
    REQUIRE(test::angle_degrees(test::Vector(n.x(), n.y(), n.z()), reference.normals[i++]) < 1e-9);
  }
}
