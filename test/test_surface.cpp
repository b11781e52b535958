// Surfaces and streamlines: MLS and jet projection on the unit sphere, field sampling, streamlines along the
// meridians of a harmonically guided field, the integrators' convergence on the sphere's circles of
// latitude, and polar coordinates on the sphere and on a plane (with the callback while every point is traced).
#include "field_support.h"

#include <dirfield/Field_sampler.h>
#include <dirfield/Jet_projection.h>
#include <dirfield/MLS_projection.h>
#include <dirfield/harmonic_guidance.h>
#include <dirfield/IO/write_OBJ.h>
#include <dirfield/initial_directions.h>
#include <dirfield/iso_contours.h>
#include <dirfield/polar_parameterization.h>
#include <dirfield/propagate_directions.h>
#include <dirfield/relax_directions.h>
#include <dirfield/trace_streamline.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

using test::nm;
using test::pm;
using test::Point_with_normal;
using Vertex = dirfield::Neighborhood_graph::Vertex;
using WPoint = dirfield::internal::Point;
using WVector = dirfield::internal::Vector;
namespace params = dirfield::parameters;

namespace {

struct Sphere {
  std::vector<Point_with_normal> samples = test::sphere_samples(20000, 20);
  dirfield::Neighborhood_graph graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
  dirfield::Direction_field field = dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm));
};

const Sphere& sphere() {
  static const Sphere s;
  return s;
}

template <class Projection>
void check_projection(const Projection& project, const char* name) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> offset(-0.05, 0.05);
  double radius_error = 0, normal_error = 0;
  std::size_t projected = 0;
  for (const auto& [p, n] : test::sphere_samples(2000, 99)) {
    const auto s = project(WPoint(p.x(), p.y(), p.z()) + WVector(n.x(), n.y(), n.z()) * offset(rng));
    REQUIRE(s);
    ++projected;
    const WVector radial = s->point - CGAL::ORIGIN;
    radius_error = std::max(radius_error, std::abs(std::sqrt(radial.squared_length()) - 1));
    normal_error = std::max(normal_error, test::angle_degrees(test::Vector(s->normal.x(), s->normal.y(), s->normal.z()),
                                                              test::Vector(radial.x(), radial.y(), radial.z())));
  }
  WARN(name << " projection, 2000 queries up to 0.05 off the unit sphere: radius within " << radius_error
            << ", normals within " << normal_error << " deg");
  CHECK(projected == 2000);
  CHECK(radius_error <= 1e-3);
  CHECK(normal_error <= 1);
}

/// The exact unit sphere, as a SurfaceProjection.
struct Exact_sphere {
  std::optional<dirfield::Surface_point> operator()(const WPoint& q) const {
    const WVector r = q - CGAL::ORIGIN;
    const WVector u = r / std::sqrt(r.squared_length());
    return dirfield::Surface_point{CGAL::ORIGIN + u, u};
  }
};

/// The exact field along the circles of latitude (eastward), as a FieldSampler.
struct Eastward {
  WVector operator()(const WPoint& x, const WVector& n, const WVector&) const {
    const WVector e = CGAL::cross_product(WVector(0, 0, 1), x - CGAL::ORIGIN);
    const WVector t = e - n * (e * n);
    return t / std::sqrt(t.squared_length());
  }
  int symmetry() const { return 1; }
  double radius() const { return 0.07; }
};

/// How far a streamline along the circle of colatitude 1 drifts from it in one turn (0.95 of the circle).
template <class FieldSampler, class Projection>
double latitude_drift(const FieldSampler& sample, const Projection& project, double e, dirfield::Integrator integrator) {
  const double theta = 1, length = 0.95 * 2 * M_PI * std::sin(theta);
  const WPoint start(std::sin(theta), 0, std::cos(theta));
  const auto line = dirfield::trace_streamline(sample, project, start,
                                               params::step_length(e).integrator(integrator).maximum_length(length));
  REQUIRE(line.end == dirfield::Streamline_end::maximum_length);
  return std::abs(std::acos(std::clamp(line.points.back().z() / std::sqrt((line.points.back() - CGAL::ORIGIN).squared_length()), -1., 1.)) - theta);
}

}  // namespace

TEST_CASE("surface: MLS and jet projection onto the unit sphere", "[surface][sphere]") {
  const Sphere& s = sphere();
  check_projection(dirfield::MLS_projection(s.graph, s.field.normals()), "MLS");
  check_projection(dirfield::Jet_projection(s.graph, s.field.normals()), "jet");
  // Far from every sample: no surface.
  CHECK_FALSE(dirfield::MLS_projection(s.graph, s.field.normals())(WPoint(0, 0, 3)));
  CHECK_FALSE(dirfield::Jet_projection(s.graph, s.field.normals())(WPoint(0, 0, 3)));
  CHECK_FALSE(dirfield::MLS_projection(s.graph, s.field.normals())(WPoint(0, 0, std::nan(""))));
  CHECK_THROWS_WITH(dirfield::Jet_projection(s.graph, s.field.normals(), params::degree_fitting(1)),
                    Catch::Contains("degree_fitting"));
}

TEST_CASE("surface: RK4's error falls faster than Euler's as the step halves", "[surface][streamline]") {
  // Exact field and exact sphere: the integrators alone.
  std::vector<double> euler, rk4;
  std::ostringstream report;
  for (const double e : {0.04, 0.02, 0.01}) {
    euler.push_back(latitude_drift(Eastward(), Exact_sphere(), e, dirfield::Integrator::euler));
    rk4.push_back(latitude_drift(Eastward(), Exact_sphere(), e, dirfield::Integrator::rk4));
    report << " e = " << e << ": Euler " << euler.back() << ", RK4 " << rk4.back() << ";";
  }
  // And with the field sampled from 20k samples and the MLS projection.
  const Sphere& s = sphere();
  dirfield::Direction_field east = s.field;
  for (Vertex v = 0; v != s.graph.number_of_vertices(); ++v)
    east.set_direction(v, CGAL::cross_product(WVector(0, 0, 1), s.graph.point(v) - CGAL::ORIGIN));
  const dirfield::Field_sampler sampled(s.graph, east);
  const dirfield::MLS_projection mls(s.graph, s.field.normals());
  std::vector<double> sampled_euler, sampled_rk4;
  for (const double e : {0.04, 0.02, 0.01}) {
    sampled_euler.push_back(latitude_drift(sampled, mls, e, dirfield::Integrator::euler));
    sampled_rk4.push_back(latitude_drift(sampled, mls, e, dirfield::Integrator::rk4));
    report << "\n sampled, e = " << e << ": Euler " << sampled_euler.back() << ", RK4 " << sampled_rk4.back() << ";";
  }
  WARN("drift from the circle of colatitude 1 after 0.95 of a turn (rad):" << report.str());
  for (std::size_t i = 1; i != euler.size(); ++i) {
    CHECK(euler[i - 1] / euler[i] == Approx(2).epsilon(0.1));  // first order
    CHECK(rk4[i - 1] / rk4[i] > 8);                            // fourth order (16 in the limit)
    CHECK(rk4[i] < euler[i] / 100);
  }
  CHECK(sampled_euler[2] < sampled_euler[0] / 3);
  CHECK(sampled_rk4[2] < sampled_euler[2]);
}

TEST_CASE("surface: streamlines of the harmonic field follow the meridians into the sink", "[surface][streamline]") {
  const Sphere& s = sphere();
  dirfield::Direction_field field = s.field;
  const auto poles = test::poles(0.1);
  const auto harmonic = dirfield::harmonic_guidance(s.graph, field, params::discontinuities(poles));
  dirfield::initialize_directions(s.samples, s.graph, field, params::discontinuities(poles).guide(std::cref(harmonic.guide)));
  dirfield::relax_directions(s.graph, field, params::guide(std::cref(harmonic.guide)));
  const dirfield::Field_sampler sample(s.graph, field);
  const dirfield::MLS_projection project(s.graph, field.normals());
  double worst_lateral = 0, worst_length = 0;
  for (int k = 0; k != 12; ++k) {
    const double phi = 2 * M_PI * k / 12, theta = 0.6;
    const WPoint start(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    for (const bool backward : {false, true}) {
      const auto line = dirfield::trace_streamline(sample, project, start, params::discontinuities(poles).backward(backward).integrator(dirfield::Integrator::rk4));
      REQUIRE(line.end == dirfield::Streamline_end::discontinuity);
      CHECK(line.discontinuity == (backward ? 0 : 1));
      // It stays on the start's meridian, and its length is the geodesic distance to the cap.
      const WVector across(-std::sin(phi), std::cos(phi), 0);
      for (const auto& p : line.points) worst_lateral = std::max(worst_lateral, std::abs((p - CGAL::ORIGIN) * across));
      const double cap = 2 * std::asin(0.05), exact = backward ? theta - cap : M_PI - cap - theta;
      worst_length = std::max(worst_length, std::abs(line.length() - exact));
    }
  }
  // Any kernel's point starts a streamline; float coordinates give the same streamline to float precision.
  const auto from_epick = dirfield::trace_streamline(sample, project, CGAL::Epick::Point_3(0.5, 0.2, 0.84), params::discontinuities(poles));
  const auto from_float = dirfield::trace_streamline(sample, project, CGAL::Simple_cartesian<float>::Point_3(0.5f, 0.2f, 0.84f),
                                                     params::discontinuities(poles));
  REQUIRE(from_epick.end == dirfield::Streamline_end::discontinuity);
  CHECK(from_float.end == from_epick.end);
  CHECK(from_float.length() == Approx(from_epick.length()).epsilon(1e-4));
  WARN("streamlines from colatitude 0.6, 12 longitudes, both ways (RK4, e = h/4): within " << worst_lateral
       << " of the meridian's plane, length within " << worst_length << " of the geodesic distance (h = "
       << sample.radius() << ")");
  CHECK(worst_lateral < sample.radius() / 4);  // the field is off the meridians by 0.3 deg on average
  CHECK(worst_length < sample.radius() / 4 + 0.01);  // at most one step past the cap's edge
}

namespace {

/// Mean relative error of r against acos(z) and mean error (degrees) of theta against atan2(y, x), outside
/// 0.3 rad of the poles; and how many points have no source or no sink.
struct Polar_errors {
  double r = 0, theta = 0;
  std::size_t unanswered = 0;
};

Polar_errors sphere_polar_errors(const dirfield::Neighborhood_graph& graph, const dirfield::Polar_coordinates& polar) {
  Polar_errors out;
  std::size_t m = 0;
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    out.unanswered += !polar.has_source(v) || !polar.has_sink(v);
    const auto& p = graph.point(v);
    const double colatitude = std::acos(std::clamp(p.z(), -1., 1.));
    if (colatitude < 0.3 || colatitude > M_PI - 0.3 || !polar.has_source(v)) continue;
    out.r += std::abs(polar.r[v] - colatitude) / colatitude;
    double phi = std::atan2(p.y(), p.x());
    out.theta += std::abs(dirfield::internal::wrap_angle(polar.theta[v] - phi)) * 180 / M_PI;
    ++m;
  }
  out.r /= double(m);
  out.theta /= double(m);
  return out;
}

}  // namespace

TEST_CASE("surface: polar coordinates on the sphere are colatitude and longitude", "[surface][polar][slow]") {
  const Sphere& s = sphere();
  const std::vector<dirfield::Discontinuity> poles = {
      dirfield::Discontinuity::source(test::Point(0, 0, 1), 0.1).with_reference(test::Vector(1, 0, 0)),
      dirfield::Discontinuity::sink(test::Point(0, 0, -1), 0.1)};
  const dirfield::MLS_projection project(s.graph, s.field.normals());
  const auto options = params::discontinuities(poles);  // Euler, e = h/4

  dirfield::Direction_field guided = s.field;
  const auto harmonic = dirfield::harmonic_guidance(s.graph, guided, params::discontinuities(poles));
  dirfield::initialize_directions(s.samples, s.graph, guided, params::discontinuities(poles).guide(std::cref(harmonic.guide)));
  dirfield::relax_directions(s.graph, guided, params::guide(std::cref(harmonic.guide)));
  const dirfield::Field_sampler sample(s.graph, guided);
  const auto polar = dirfield::polar_parameterization(s.graph, sample, project, options);
  const auto errors = sphere_polar_errors(s.graph, polar);
  std::size_t calls = 0;
  const auto stopped = dirfield::polar_parameterization(s.graph, sample, project, options.callback([&](double p) {
    CHECK(p < 1);
    return ++calls < 3;
  }));
  CHECK(stopped.cancelled);
  CHECK(stopped.without_source > s.graph.number_of_vertices() / 2);  // stopped early: most have none
  const auto traced = dirfield::polar_parameterization(
      s.graph, sample, project, options.polar_method(dirfield::Polar_method::trace_every_point));
  const auto traced_errors = sphere_polar_errors(s.graph, traced);
  double r_change = 0, theta_change = 0;
  for (Vertex v = 0; v != s.graph.number_of_vertices(); ++v) {
    REQUIRE(polar.source[v] == traced.source[v]);
    REQUIRE(polar.sink[v] == traced.sink[v]);
    r_change += std::abs(polar.r[v] - traced.r[v]) / std::max(1e-3f, traced.r[v]);
    theta_change += std::abs(dirfield::internal::wrap_angle(polar.theta[v] - traced.theta[v])) * 180 / M_PI;
  }
  r_change /= double(s.graph.number_of_vertices());
  theta_change /= double(s.graph.number_of_vertices());

  dirfield::Direction_field paper = s.field;
  dirfield::initialize_directions(s.samples, s.graph, paper, params::discontinuities(poles));
  dirfield::propagate_directions(s.graph, paper);
  dirfield::relax_directions(s.graph, paper);
  const auto paper_errors = sphere_polar_errors(
      s.graph, dirfield::polar_parameterization(s.graph, dirfield::Field_sampler(s.graph, paper), project, options));
  WARN("sphere 20k, polar coordinates (Euler, e = h/4), harmonic guidance: r off by " << 100 * errors.r
       << "% on average, theta by " << errors.theta << " deg, " << errors.unanswered << " points unanswered; "
       << "every point traced: " << 100 * traced_errors.r << "%, " << traced_errors.theta
       << " deg; the two differ by " << 100 * r_change << "% in r and " << theta_change << " deg in theta (" << polar.traced_points << " traced); "
       << "the paper's field: " << 100 * paper_errors.r << "%, " << paper_errors.theta << " deg, "
       << paper_errors.unanswered << " unanswered");
  CHECK(errors.r <= 0.005);
  CHECK(errors.theta <= 1.5);
  CHECK(errors.unanswered == 0);
  // Reusing streamlines is as accurate as tracing every point: neighboring streamlines differ by the
  // field's noise (a few tenths of a degree in theta), not by a bias.
  CHECK(std::abs(errors.theta - traced_errors.theta) <= 0.1);
  CHECK(std::abs(errors.r - traced_errors.r) <= 0.0005);
  CHECK(theta_change <= 0.5);
  CHECK(r_change <= 0.001);
  CHECK(polar.traced_points < s.graph.number_of_vertices() / 4);
  for (Vertex v = 0; v != s.graph.number_of_vertices(); ++v) {
    REQUIRE(std::isfinite(polar.r[v]));
    REQUIRE(polar.theta[v] >= 0);
    REQUIRE(polar.theta[v] < 2 * M_PI);
    REQUIRE(polar.t[v] >= 0);
    REQUIRE(polar.t[v] <= 1);
  }
}

namespace {

/// `count` random samples of the 2 x 2 square z = 0 about the origin, normals +z.
std::vector<Point_with_normal> square_samples(int count) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Point_with_normal> plane;
  for (int i = 0; i != count; ++i) plane.emplace_back(test::Point(u(rng), u(rng), 0), test::Vector(0, 0, 1));
  return plane;
}

/// A square of random samples around a source at its center; the field points away from it.
struct Source_plane {
  explicit Source_plane(int count) : samples(square_samples(count)) {
    dirfield::initialize_directions(samples, graph, field, params::discontinuities(source));
    dirfield::propagate_directions(graph, field);
    dirfield::relax_directions(graph, field);
  }
  std::vector<Point_with_normal> samples;
  dirfield::Neighborhood_graph graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
  dirfield::Direction_field field = dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm));
  std::vector<dirfield::Discontinuity> source = {dirfield::Discontinuity::source(test::Point(0, 0, 0), 0.1)};
};

}  // namespace

TEST_CASE("surface: on a plane around a source, r is the distance to the center", "[surface][polar]") {
  const Source_plane plane(8000);
  const auto& graph = plane.graph;
  const auto& field = plane.field;
  const auto& source = plane.source;
  const auto polar = dirfield::polar_parameterization(graph, dirfield::Field_sampler(graph, field),
                                                      dirfield::MLS_projection(graph, field.normals()),
                                                      params::discontinuities(source).step_length(graph.radius() / 2));
  double error = 0, theta_error = 0;
  std::size_t m = 0;
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    const auto& p = graph.point(v);
    const double d = std::sqrt(p.x() * p.x() + p.y() * p.y());
    if (d < 0.2 || d > 0.8) continue;  // away from the source and from the square's border
    REQUIRE(polar.has_source(v));
    error += std::abs(polar.r[v] - d) / d;
    theta_error += std::abs(dirfield::internal::wrap_angle(polar.theta[v] - std::atan2(p.y(), p.x())));
    ++m;
  }
  WARN("plane with a source: r off by " << 100 * error / double(m) << "% on average, theta by "
       << theta_error / double(m) * 180 / M_PI << " deg");
  CHECK(error / double(m) <= 0.005);
  CHECK(polar.without_sink == graph.number_of_vertices());  // there is no sink
}

TEST_CASE("surface: tracing every point, the callback sees the progress and can stop it", "[surface][polar]") {
  const Source_plane plane(3000);
  const std::size_t n = plane.graph.number_of_vertices();
  const dirfield::Field_sampler sample(plane.graph, plane.field);
  const dirfield::MLS_projection project(plane.graph, plane.field.normals());
  const auto options = params::discontinuities(plane.source)
                           .step_length(plane.graph.radius() / 2)
                           .polar_method(dirfield::Polar_method::trace_every_point);
  std::vector<double> stopping, going_on;
  const auto stopped = dirfield::polar_parameterization(plane.graph, sample, project, options.callback([&](double p) {
    stopping.push_back(p);
    return stopping.size() < 3;
  }));
  const auto full = dirfield::polar_parameterization(plane.graph, sample, project, options.callback([&](double p) {
    going_on.push_back(p);
    return true;
  }));
  const auto silent = dirfield::polar_parameterization(plane.graph, sample, project, options);
  CHECK(stopped.cancelled);
  CHECK(stopping.size() == 3);
  CHECK(stopped.traced_points < n / 2);
  CHECK(stopped.without_source > n / 2);  // the vertices not reached have none
  CHECK_FALSE(full.cancelled);
  CHECK(full.traced_points == n);
  CHECK(going_on.size() > 3);
  CHECK(std::is_sorted(going_on.begin(), going_on.end()));
  for (const auto* seen : {&stopping, &going_on})
    for (const double p : *seen) {
      CHECK(p >= 0);
      CHECK(p <= 1);
    }
  // Asking the callback does not change what is traced.
  CHECK(std::equal(full.source.begin(), full.source.end(), silent.source.begin(), silent.source.end()));
  CHECK(std::equal(full.r.begin(), full.r.end(), silent.r.begin(), silent.r.end()));
  CHECK(std::equal(full.theta.begin(), full.theta.end(), silent.theta.begin(), silent.theta.end()));
}

TEST_CASE("surface: iso-contours around the north pole are circles of latitude, written as OBJ", "[surface][contours]") {
  const Sphere& s = sphere();
  const auto poles = test::poles(0.1);
  dirfield::Direction_field field = s.field;
  const auto harmonic = dirfield::harmonic_guidance(s.graph, field, params::discontinuities(poles));
  dirfield::initialize_directions(s.samples, s.graph, field, params::discontinuities(poles).guide(std::cref(harmonic.guide)));
  dirfield::relax_directions(s.graph, field, params::guide(std::cref(harmonic.guide)));
  const dirfield::Field_sampler sample(s.graph, field);
  const dirfield::MLS_projection project(s.graph, field.normals());
  const auto c = dirfield::iso_contours(sample, project, poles[0], 24, 5, params::discontinuities(poles));
  REQUIRE(c.streamlines.size() == 24);
  REQUIRE(c.distances.size() == 5);
  double worst = 0;
  for (std::size_t k = 0; k != 5; ++k) {
    REQUIRE(c.contours[k].size() == 1);
    CHECK(c.contours[k][0].closed);
    CHECK(c.contours[k][0].points.size() == 24);
    for (const auto& p : c.contours[k][0].points)  // the geodesic distance from the pole is the colatitude
      worst = std::max(worst, std::abs(std::acos(std::clamp(p.z(), -1., 1.)) - c.distances[k]));
  }
  WARN("iso-contours at " << c.distances.front() << " to " << c.distances.back()
       << " from the north pole: within " << worst << " of their circles of latitude");
  CHECK(worst < 0.01);
  CHECK(c.distances.back() < M_PI - 0.1);  // short of the sink

  const std::string dir = test::scratch_folder("contours");
  std::vector<dirfield::IO::OBJ_polyline> lines;
  for (const auto& streamline : c.streamlines) lines.push_back({&streamline.points, false});
  for (const auto& contour : c.contours) lines.push_back({&contour[0].points, true});
  dirfield::IO::write_OBJ_polylines(dir + "/c.obj", lines);
  std::ifstream in(dir + "/c.obj");
  std::size_t vertices = 0, polylines = 0, expected = 0;
  for (std::string line; std::getline(in, line);) {
    vertices += line.rfind("v ", 0) == 0;
    polylines += line.rfind("l ", 0) == 0;
  }
  for (const auto& line : lines) expected += line.points->size();
  CHECK(vertices == expected);
  CHECK(polylines == 29);
  CHECK_THROWS_WITH(dirfield::iso_contours(sample, project, poles[0], 2, 5), Catch::Contains("3 angles"));
}
