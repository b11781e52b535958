// Guides and symmetry: harmonic guidance against the sphere's meridians and its analytic potential, the
// singularities of guided fields on the bunny and the hand, principal curvatures on a cylinder, line and
// cross fields (Poincare-Hopf), and the guide weight as a dial between smoothness and the guide.
#include "field_support.h"

#include <dirfield/estimate_normals.h>
#include <dirfield/field_analysis.h>
#include <dirfield/harmonic_angle.h>
#include <dirfield/harmonic_guidance.h>
#include <dirfield/initial_directions.h>
#include <dirfield/principal_curvatures.h>
#include <dirfield/propagate_directions.h>
#include <dirfield/relax_directions.h>

#include <CGAL/property_map.h>

#include <complex>

using test::Point_with_normal;
using Vertex = dirfield::Neighborhood_graph::Vertex;
namespace params = dirfield::parameters;

namespace {

using test::nm;
using test::pm;

/// A cloud with its graph and field, directions from a harmonic guide, then relaxed with it.
struct Guided {
  dirfield::Neighborhood_graph graph;
  dirfield::Direction_field field;
  dirfield::Harmonic_guidance harmonic;
  std::vector<dirfield::Singularity> before, after;  ///< of the plain gradient, and after relaxation
};

template <class NP>
Guided harmonic_field(const std::vector<Point_with_normal>& points, const std::vector<dirfield::Discontinuity>& ds,
                      const NP& np) {
  Guided g;
  g.graph = dirfield::build_neighborhood_graph(points, params::point_map(pm));
  g.field = dirfield::make_direction_field(points, g.graph, params::point_map(pm).normal_map(nm));
  g.harmonic = dirfield::harmonic_guidance(g.graph, g.field, np.discontinuities(ds));
  dirfield::initialize_directions(points, g.graph, g.field, np.discontinuities(ds).guide(std::cref(g.harmonic.guide)));
  std::size_t directed = 0;
  for (Vertex v = 0; v != g.graph.number_of_vertices(); ++v) directed += g.field.is_directed(v);
  CHECK(directed == points.size());  // the wavefront has nothing left to do
  g.before = dirfield::find_singularities(g.graph, g.field, np);
  dirfield::relax_directions(g.graph, g.field, np.guide(std::cref(g.harmonic.guide)));
  g.after = dirfield::find_singularities(g.graph, g.field, np);
  return g;
}

/// The singularities the paper's method alone leaves (averaging estimator, graph-distance order, Jacobi).
std::size_t paper_spurious(const std::vector<Point_with_normal>& points, const std::vector<dirfield::Discontinuity>& ds) {
  const auto graph = dirfield::build_neighborhood_graph(points, params::point_map(pm));
  auto field = dirfield::make_direction_field(points, graph, params::point_map(pm).normal_map(nm));
  dirfield::initialize_directions(points, graph, field, params::discontinuities(ds));
  dirfield::propagate_directions(graph, field, params::direction_estimator(dirfield::Direction_estimator::average)
                                                   .wavefront_order(dirfield::Wavefront_order::graph_distance));
  dirfield::relax_directions(graph, field);
  return dirfield::count_spurious(dirfield::find_singularities(graph, field), ds, graph.radius());
}

std::string describe(const std::vector<dirfield::Singularity>& singularities, const std::vector<dirfield::Discontinuity>& ds,
                     double margin) {
  std::ostringstream out;
  for (const auto& s : singularities)
    out << " [" << s.position << " index " << s.index << (s.measured_on_loop ? "" : ", one ring only")
        << (dirfield::at_discontinuity(s, ds, margin) ? ", at a discontinuity" : "") << "]";
  return out.str();
}

/// A tube of radius r and the given length along z, closed by hemispheres, sampled uniformly by area (seeded),
/// with exact normals.
std::vector<Point_with_normal> dead_end_tube(double r, double length, int count) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<Point_with_normal> tube;
  const double side = 2 * M_PI * r * length, cap = 2 * M_PI * r * r;
  for (int i = 0; i != count; ++i) {
    const double t = 2 * M_PI * uniform(rng), pick = uniform(rng) * (side + 2 * cap);
    test::Vector normal;
    double z;
    if (pick < side) {
      normal = test::Vector(std::cos(t), std::sin(t), 0);
      z = length * uniform(rng);
    } else {  // a hemisphere, uniform by area: its height is uniform
      const double h = uniform(rng), ring = std::sqrt(1 - h * h);
      const bool top = pick < side + cap;
      normal = test::Vector(ring * std::cos(t), ring * std::sin(t), top ? h : -h);
      z = top ? length : 0;
    }
    tube.emplace_back(test::Point(r * normal.x(), r * normal.y(), z + r * normal.z()), normal);
  }
  return tube;
}

}  // namespace

TEST_CASE("guides: harmonic guidance on the unit sphere follows the meridians", "[guides][sphere]") {
  const auto samples = test::sphere_samples(20000, 20);
  const auto g = harmonic_field(samples, test::poles(0.1), params::default_values());
  CHECK(g.harmonic.direct);
  CHECK(g.harmonic.components_without_boundary == 0);

  // The continuous potential, harmonic between two caps of angular radius a, is
  // u = log(tan(theta / 2) / tan(a / 2)) / log(tan((pi - a) / 2) / tan(a / 2)), theta the colatitude: affine in
  // log(tan(theta / 2)). The test fits u = alpha + beta log(tan(theta / 2)) and checks the fit, and compares
  // u with the continuous one for the nominal a: the logarithm inside the caps puts their effective radius
  // at a whatever samples fall inside (with u constant there, the ragged caps shifted it, and u was up to
  // 0.017 off the continuous potential near the caps).
  const double a = 2 * std::asin(0.05);
  const double nominal_beta = 1 / std::log(std::tan((M_PI - a) / 2) / std::tan(a / 2));
  double boundary_low = 0, boundary_high = 1, free_low = 1, free_high = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
  std::vector<std::pair<double, double>> free_points;  // (log tan(theta / 2), u)
  for (Vertex v = 0; v != g.graph.number_of_vertices(); ++v) {
    const double theta = std::acos(std::clamp(g.graph.point(v).z(), -1., 1.)), u = g.harmonic.potential[v];
    const auto& p = g.graph.point(v);
    if (std::min(CGAL::squared_distance(p, test::Point(0, 0, 1)), CGAL::squared_distance(p, test::Point(0, 0, -1))) <= 0.01) {
      boundary_low = std::min(boundary_low, u);
      boundary_high = std::max(boundary_high, u);
    } else {
      free_low = std::min(free_low, u);
      free_high = std::max(free_high, u);
    }
    if (theta < a + 0.05 || theta > M_PI - a - 0.05) continue;
    const double x = std::log(std::tan(theta / 2));
    free_points.push_back({x, u});
    sx += x, sy += u, sxx += x * x, sxy += x * u, m += 1;
    CHECK((u > 0 && u < 1));  // a graph radius (0.08) and more beyond the rims
  }
  // The maximum principle: no free value beyond the boundary's (below 0 inside the source, above 1 inside the
  // sink: the logarithm).
  CHECK(boundary_low < 0);
  CHECK(boundary_high > 1);
  CHECK(free_low > boundary_low);
  CHECK(free_high < boundary_high);
  const double beta = (m * sxy - sx * sy) / (m * sxx - sx * sx), alpha = (sy - beta * sx) / m;
  double fit_error = 0, nominal_error = 0;
  for (const auto& [x, u] : free_points) {
    fit_error = std::max(fit_error, std::abs(u - (alpha + beta * x)));
    nominal_error = std::max(nominal_error, std::abs(u - (0.5 + nominal_beta * x)));
  }
  CHECK(fit_error < 0.005);
  CHECK(nominal_error < 0.005);
  CHECK(beta == Approx(nominal_beta).epsilon(0.01));

  dirfield::Direction_field gradient = g.field;
  for (Vertex v = 0; v != g.graph.number_of_vertices(); ++v)
    if (!gradient.is_constrained(v)) gradient.set_direction(v, g.harmonic.guide.direction[v]);
  const auto raw = test::meridian_deviation(g.graph, gradient);
  const auto relaxed = test::meridian_deviation(g.graph, g.field);
  WARN("sphere 20k, harmonic guidance: potential within " << fit_error << " of a + b log tan(theta/2) (b = " << beta
       << ", continuous " << nominal_beta << "), within " << nominal_error << " of the continuous one; gradient mean "
       << test::mean(raw) << " deg, p99 " << test::quantile(raw, 0.99) << "; after 10 guided passes mean "
       << test::mean(relaxed) << " deg, p99 " << test::quantile(relaxed, 0.99));
  CHECK(test::mean(raw) <= 0.2);
  CHECK(test::quantile(raw, 0.99) <= 1);
  CHECK(test::mean(relaxed) <= 1.5);
  CHECK(test::quantile(relaxed, 0.99) <= 5);
  CHECK(g.before.size() == 2);
  CHECK(g.after.size() == 2);
  CHECK(dirfield::count_spurious(g.after, test::poles(0.1), g.graph.radius()) == 0);
}

TEST_CASE("guides: the bunny with harmonic guidance has no singularity but the source and the sink",
          "[guides][data]") {
  DIRFIELD_REQUIRE_DATA("meshes/bunny00.off");
  const auto bunny = test::bunny_with_estimated_normals();
  const auto& ds = test::bunny_head_to_feet;
  const auto g = harmonic_field(bunny, ds, params::default_values());
  INFO("gradient:" << describe(g.before, ds, g.graph.radius()) << "\nrelaxed:" << describe(g.after, ds, g.graph.radius()));
  for (const auto* found : {&g.before, &g.after}) {
    CHECK(found->size() == 2);  // so none beside a discontinuity either
    CHECK(dirfield::count_spurious(*found, ds, g.graph.radius()) == 0);
    for (const auto& s : *found) CHECK(s.index == 1);
  }
  WARN("bunny, source on the head, sink under the feet: the paper's method leaves "
       << paper_spurious(bunny, ds) << " spurious singularities; harmonic guidance " << g.after.size() - 2);
}

TEST_CASE("guides: the hand, from the wrist to a fingertip", "[guides][data]") {
  DIRFIELD_REQUIRE_DATA("meshes/hand.off");
  const auto mesh = test::mesh_with_normals(dirfield_data::file("meshes/hand.off"));
  REQUIRE(mesh.size() == 1197);
  auto estimated = mesh;
  for (auto& p : estimated) p.second = CGAL::NULL_VECTOR;
  dirfield::estimate_normals(estimated, params::point_map(pm).normal_map(nm));
  const std::vector<dirfield::Discontinuity> ds = {
      dirfield::Discontinuity::source(test::Point(-0.244, -0.02, -0.5), 0.1),
      dirfield::Discontinuity::sink(test::Point(0.0605, -0.399, 0.162), 0.08)};

  // With the mesh's own normals: only the two.
  const auto exact = harmonic_field(mesh, ds, params::default_values());
  INFO("mesh normals, relaxed:" << describe(exact.after, ds, exact.graph.radius()));
  CHECK(dirfield::count_spurious(exact.after, ds, exact.graph.radius()) == 0);
  CHECK(exact.after.size() == 2);

  // With estimated normals, and with the normal-agreement rule (60 degrees) and without it.
  const auto agreeing = harmonic_field(estimated, ds, params::default_values());
  const auto all = harmonic_field(estimated, ds, params::normal_agreement_angle(180.));
  const double h = agreeing.graph.radius();
  const auto at_sink = [&](const std::vector<dirfield::Singularity>& found) {
    return std::count_if(found.begin(), found.end(), [&](const dirfield::Singularity& s) {
      return dirfield::at_discontinuity(s, {ds[1]}, h) && s.index == 1;
    });
  };
  WARN("hand, estimated normals: " << dirfield::count_spurious(agreeing.after, ds, h)
       << " spurious singularities with the normal-agreement rule:" << describe(agreeing.after, ds, h)
       << "\nwithout it: " << dirfield::count_spurious(all.after, ds, h) << ":" << describe(all.after, ds, h)
       << "\npaper's method: " << paper_spurious(estimated, ds) << " spurious");
  // With the rule the sink is a singularity of index 1 and any spurious one is not confirmed on a loop;
  // without it, the field runs across the touching fingers and the sink's index is lost.
  CHECK(at_sink(agreeing.after) == 1);
  for (const auto& s : agreeing.after)
    if (!dirfield::at_discontinuity(s, ds, h)) CHECK_FALSE(s.measured_on_loop);
  CHECK(at_sink(all.after) == 0);
}

TEST_CASE("guides: harmonic guidance follows the gradient to the end of a dead end", "[guides][dead end]") {
  // A tube of radius r = 0.05 and length 2 along z, closed by hemispheres, the source and the sink on
  // opposite sides of its base (at angles 0 and pi). Up the tube u = 1/2 - A cos(theta) exp(-z / r) plus
  // faster-decaying modes, so its gradient runs at 45 degrees to the axis, along cos(theta) z + sin(theta)
  // theta-hat, all the way up: at z = 1.8 the variation is exp(-36), below a double's resolution of u.
  const double r = 0.05, length = 2;
  const std::vector<Point_with_normal> tube = dead_end_tube(r, length, 9000);
  const std::vector<dirfield::Discontinuity> ds = {dirfield::Discontinuity::source(test::Point(r, 0, 0.1), 0.02),
                                                   dirfield::Discontinuity::sink(test::Point(-r, 0, 0.1), 0.02)};
  const auto graph = dirfield::build_neighborhood_graph(tube, params::point_map(pm));
  const auto field = dirfield::make_direction_field(tube, graph, params::point_map(pm).normal_map(nm));
  // Both solvers: the factorization, and conjugate gradients with the multigrid (the default at scale).
  for (const auto solver : {dirfield::Harmonic_solver::direct, dirfield::Harmonic_solver::iterative}) {
    INFO((solver == dirfield::Harmonic_solver::direct ? "direct" : "multigrid") << " solver");
    const auto harmonic = dirfield::harmonic_guidance(graph, field, params::discontinuities(ds).harmonic_solver(solver));
    CHECK(harmonic.direct == (solver == dirfield::Harmonic_solver::direct));
    CHECK(harmonic.components_without_boundary == 0);
    CHECK(harmonic.residual < 1e-20);
    std::size_t counted = 0, off = 0, missing = 0;
    double worst = 0;
    for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
      const auto& p = graph.point(v);
      if (p.z() < 0.4 || p.z() > length - 0.2) continue;
      ++counted;
      const double theta = std::atan2(p.y(), p.x());
      const test::Vector truth = std::cos(theta) * test::Vector(0, 0, 1) + std::sin(theta) * test::Vector(-std::sin(theta), std::cos(theta), 0);
      const auto& g = harmonic.guide.direction[v];
      if (g == CGAL::NULL_VECTOR) {
        ++missing;
        continue;
      }
      const double degrees = std::acos(std::clamp(g * truth / std::sqrt(truth.squared_length()), -1., 1.)) * 180 / M_PI;
      worst = std::max(worst, degrees);
      off += degrees > 10;
    }
    WARN("dead-end tube, " << (harmonic.direct ? "direct" : "multigrid") << " solver: " << counted << " points between z = 0.4 and 1.8, the guide " << worst
         << " degrees from the analytic gradient at worst, " << off << " more than 10 degrees off");
    CHECK(counted > 5500);
    CHECK(missing == 0);
    CHECK(off == 0);
    CHECK(dirfield::count_spurious(dirfield::find_singularities(graph, [&] {
      auto guided = field;
      for (Vertex v = 0; v != graph.number_of_vertices(); ++v) guided.set_direction(v, harmonic.guide.direction[v]);
      return guided;
    }()), ds, graph.radius()) == 0);
    if (!harmonic.direct) {  // the multigrid's parallel sums: the same potential on one thread
      const auto sequential = dirfield::harmonic_guidance<CGAL::Sequential_tag>(
          graph, field, params::discontinuities(ds).harmonic_solver(solver));
      CHECK(sequential.potential == harmonic.potential);
      CHECK(sequential.potential_low == harmonic.potential_low);
    }
  }
}

TEST_CASE("guides: the harmonic angle on the sphere is the potential's conjugate", "[guides][angle]") {
  // A point source at a and a point sink at the north pole b: by conformal invariance the potential is
  // log |s(x) - s(a)| and its conjugate arg(s(x) - s(a)), s the stereographic projection from b (which turns
  // the orientation about the outward normal over: the angle counter-clockwise about it is -arg).
  const auto samples = test::sphere_samples(20000, 21);
  const test::Point a(0.48, -0.36, -0.8), b(0, 0, 1);
  const std::vector<dirfield::Discontinuity> ds = {dirfield::Discontinuity::source(a, 0.05),
                                                   dirfield::Discontinuity::sink(b, 0.05)};
  const auto graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
  const auto field = dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm));
  const dirfield::Harmonic_angle angle = dirfield::harmonic_angle(graph, field, params::discontinuities(ds));
  CHECK(angle.direct);
  CHECK(angle.residual < 1e-20);
  CHECK(std::count(angle.solved.begin(), angle.solved.end(), 1) == std::ptrdiff_t(samples.size()));
  const auto stereographic = [](const test::Point& p) { return std::complex<double>(p.x(), p.y()) / (1 - p.z()); };
  std::vector<double> difference;  // theta minus the analytic angle, away from the discs
  double c = 0, s = 0;
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    const auto& p = graph.point(v);
    CHECK((angle.theta[v] >= 0 && angle.theta[v] < 2 * M_PI));
    if (CGAL::squared_distance(p, a) < 0.3 * 0.3 || CGAL::squared_distance(p, b) < 0.3 * 0.3) continue;
    difference.push_back(angle.theta[v] + std::arg(stereographic(p) - stereographic(a)));
    c += std::cos(difference.back());
    s += std::sin(difference.back());
  }
  const double offset = std::atan2(s, c);
  std::vector<double> error;
  for (const double d : difference) error.push_back(std::abs(std::remainder(d - offset, 2 * M_PI)) * 180 / M_PI);
  WARN("harmonic angle, sphere 20k, source at (0.48, -0.36, -0.8), sink at the north pole: "
       << test::mean(error) << " degrees from the analytic conjugate on average, "
       << *std::max_element(error.begin(), error.end()) << " at worst (beyond 0.3 of the centers); cut of "
       << angle.cut.size() << " vertices, " << angle.crossing_edges << " edges across it; h = " << graph.radius());
  // Prescribed inside the discs, the angle's singular points are the centers themselves; what is left is the
  // discretization's error, of the order of (h / rho)^2 at distance rho from a center (point vortices where
  // the cut ends, up to half an edge from the centers, turn the angle by degrees on average).
  CHECK(test::mean(error) <= 0.25);
  CHECK(*std::max_element(error.begin(), error.end()) <= CGAL::square(graph.radius() / 0.3) * 180 / M_PI);
  const std::vector<dirfield::Discontinuity> source_only = {ds[0]};
  CHECK_THROWS_AS(dirfield::harmonic_angle(graph, field, params::discontinuities(source_only)), dirfield::Invalid_input);
}

TEST_CASE("guides: the harmonic angle about the poles is the longitude from the reference direction", "[guides][angle]") {
  // Source at the north pole, sink at the south pole: theta is the longitude atan2(y, x), its zero the
  // source's reference direction (+x, projected), with no offset fitted.
  const auto samples = test::sphere_samples(20000, 22);
  const std::vector<dirfield::Discontinuity> ds = {dirfield::Discontinuity::source(test::Point(0, 0, 1), 0.1),
                                                   dirfield::Discontinuity::sink(test::Point(0, 0, -1), 0.1)};
  const auto graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
  const auto field = dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm));
  const dirfield::Harmonic_angle angle = dirfield::harmonic_angle(graph, field, params::discontinuities(ds));
  std::vector<double> error;  // degrees, beyond 0.3 of the poles
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    const auto& p = graph.point(v);
    if (std::abs(p.z()) < std::sqrt(1 - 0.3 * 0.3))
      error.push_back(std::abs(std::remainder(angle.theta[v] - std::atan2(p.y(), p.x()), 2 * M_PI)) * 180 / M_PI);
  }
  WARN("harmonic angle about the poles, sphere 20k: " << test::mean(error) << " degrees from the longitude on average, "
       << *std::max_element(error.begin(), error.end()) << " at worst");
  CHECK(test::mean(error) <= 0.25);
  CHECK(*std::max_element(error.begin(), error.end()) <= CGAL::square(graph.radius() / 0.3) * 180 / M_PI);
}

TEST_CASE("guides: the harmonic angle and the potential keep a dead end's orientation to its tip", "[guides][dead end]") {
  // The capped tube of the test above, 60 radii long, the source and the sink at its base: up it the
  // potential and its conjugate vary as exp(-z / r) (at z = 2.6, exp(-52)), far below a double's resolution of
  // their values. Their local Jacobian with respect to (arc length around, height), fitted by least squares
  // over each point's neighbors from double-double differences, must keep the orientation everywhere: the
  // map (u, theta) stays one to one up the whole dead end.
  const double r = 0.05, length = 3;
  const std::vector<Point_with_normal> tube = dead_end_tube(r, length, 13500);
  const std::vector<dirfield::Discontinuity> ds = {dirfield::Discontinuity::source(test::Point(r, 0, 0.1), 0.02),
                                                   dirfield::Discontinuity::sink(test::Point(-r, 0, 0.1), 0.02)};
  const auto graph = dirfield::build_neighborhood_graph(tube, params::point_map(pm));
  const auto field = dirfield::make_direction_field(tube, graph, params::point_map(pm).normal_map(nm));
  const auto harmonic = dirfield::harmonic_guidance(graph, field, params::discontinuities(ds));
  const auto angle = dirfield::harmonic_angle(graph, field, params::discontinuities(ds));
  const auto jacobian_sign = [&](Vertex v, bool split) {
    const auto& p = graph.point(v);
    const double phi = std::atan2(p.y(), p.x());
    double b00 = 0, b01 = 0, b10 = 0, b11 = 0;  // sum of (ds, dz) (du, dtheta)^T: its determinant's sign is J's
    for (const Vertex w : graph.neighbors(v)) {
      const auto& q = graph.point(w);
      const double arc = r * std::remainder(std::atan2(q.y(), q.x()) - phi, 2 * M_PI), dz = q.z() - p.z();
      double du = harmonic.potential[w] - harmonic.potential[v], dt = angle.theta[w] - angle.theta[v];
      if (split) {
        du += harmonic.potential_low[w] - harmonic.potential_low[v];
        dt += angle.theta_low[w] - angle.theta_low[v];
      }
      dt = std::remainder(dt, 2 * M_PI);
      b00 += arc * du, b01 += arc * dt, b10 += dz * du, b11 += dz * dt;
    }
    const double det = b00 * b11 - b01 * b10;
    return det > 0 ? 1 : det < 0 ? -1 : 0;
  };
  std::size_t counted = 0, kept = 0, rounded_undecided = 0;
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    if (graph.point(v).z() < 0.4 || graph.point(v).z() > length - 0.4) continue;
    ++counted;
    kept += jacobian_sign(v, true) > 0;
    rounded_undecided += jacobian_sign(v, false) == 0;
  }
  WARN("harmonic angle, dead-end tube of 60 radii: " << kept << " of " << counted
       << " points between z = 0.4 and 2.6 keep the orientation of (u, theta); from the values rounded to doubles "
       << rounded_undecided << " have a zero Jacobian");
  CHECK(counted > 9000);
  CHECK(kept == counted);
  CHECK(rounded_undecided > counted / 4);  // what the double-double low parts resolve
}

TEST_CASE("guides: principal curvatures of a cylinder", "[guides][curvature]") {
  // Radius 0.5 around the z axis, 1 long, uniform samples with exact outward normals.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Point_with_normal> cylinder;
  for (int i = 0; i != 8000; ++i) {
    const double t = 2 * M_PI * u(rng), z = u(rng);
    cylinder.emplace_back(test::Point(0.5 * std::cos(t), 0.5 * std::sin(t), z), test::Vector(std::cos(t), std::sin(t), 0));
  }
  const auto graph = dirfield::build_neighborhood_graph(cylinder, params::point_map(pm));
  const auto field = dirfield::make_direction_field(cylinder, graph, params::point_map(pm).normal_map(nm));
  const auto curvatures = dirfield::principal_curvatures(graph, field);
  const auto guide = curvatures.guide();
  CHECK(guide.symmetry == 2);
  std::vector<double> k_error, angle, confidence;
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    const auto& p = graph.point(v);
    if (p.z() < 0.15 || p.z() > 0.85) continue;  // away from the open ends
    // Bending away from the outward normal: k2 = -2 around, k1 = 0 along the axis.
    k_error.push_back(std::max(std::abs(curvatures.k1[v]), std::abs(curvatures.k2[v] + 2)));
    const test::Vector around(-p.y(), p.x(), 0);
    const auto& d = guide.direction[v];
    angle.push_back(std::min(test::angle_degrees(test::Vector(d.x(), d.y(), d.z()), around),
                             test::angle_degrees(test::Vector(-d.x(), -d.y(), -d.z()), around)));
    confidence.push_back(guide.confidence_of(v));
  }
  INFO("curvature error p99 " << test::quantile(k_error, 0.99) << ", direction p99 " << test::quantile(angle, 0.99)
       << " deg, confidence p1 " << test::quantile(confidence, 0.01));
  CHECK(test::quantile(k_error, 0.99) < 0.05);
  CHECK(test::quantile(angle, 0.99) < 2);
  CHECK(test::quantile(confidence, 0.01) > 0.95);
}

TEST_CASE("guides: line and cross fields on the sphere have indices in 1/N summing to 2", "[guides][symmetry]") {
  const auto samples = test::sphere_samples(20000, 3);
  const auto graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
  for (const int N : {2, 4}) {
    auto field = dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm).symmetry_order(N));
    dirfield::initialize_directions(samples, graph, field, params::random_seed(1u));
    dirfield::propagate_directions(graph, field);
    dirfield::relax_directions(graph, field, params::number_of_iterations(50));
    const auto found = dirfield::find_singularities(graph, field);
    INFO("N = " << N << ":" << describe(found, {}, graph.radius()));
    CHECK(dirfield::index_sum(found) == 2);
    // A smooth N-field on the sphere: 2N singularities of index 1/N.
    CHECK(found.size() == std::size_t(2 * N));
    for (const auto& s : found) CHECK(s.index == 1. / N);
    // all_directions: N unit tangent directions, 2 pi / N apart, the representative first.
    const auto all = field.all_directions(0);
    REQUIRE(all.size() == std::size_t(N));
    CHECK(all[0] == field.direction(0));
    for (int k = 1; k != N; ++k) {
      CHECK(all[k] * field.normal(0) == Approx(0).margin(1e-12));
      CHECK(std::acos(std::clamp(all[k] * all[0], -1., 1.)) == Approx(2 * M_PI * k / N > M_PI ? 2 * M_PI - 2 * M_PI * k / N : 2 * M_PI * k / N));
    }
  }
}

TEST_CASE("guides: the guide weight is a dial between smoothness and the bunny's curvature lines",
          "[guides][data][curvature]") {
  DIRFIELD_REQUIRE_DATA("meshes/bunny00.off");
  const auto bunny = test::bunny_with_estimated_normals();
  const auto graph = dirfield::build_neighborhood_graph(bunny, params::point_map(pm));
  auto field = dirfield::make_direction_field(bunny, graph, params::point_map(pm).normal_map(nm).symmetry_order(2));
  const auto curvatures = dirfield::principal_curvatures(graph, field);
  const auto guide = curvatures.guide();
  const auto init = dirfield::initialize_directions(bunny, graph, field, params::guide(std::cref(guide)));
  CHECK(init.from_guide == bunny.size());
  std::vector<double> energy, discrepancy;
  std::ostringstream report;
  for (const double weight : {0.1, 1., 10.}) {
    auto relaxed = field;
    dirfield::relax_directions(graph, relaxed, params::guide(std::cref(guide)).guide_weight(weight).number_of_iterations(20));
    energy.push_back(dirfield::smoothness_energy(graph, relaxed));
    discrepancy.push_back(dirfield::guide_discrepancy(relaxed, guide));
    report << " weight " << weight << ": energy " << energy.back() << ", discrepancy " << discrepancy.back() << ";";
  }
  WARN("bunny curvature line field (N = 2, 20 passes):" << report.str());
  CHECK(energy[0] < energy[1]);
  CHECK(energy[1] < energy[2]);
  CHECK(discrepancy[0] > discrepancy[1]);
  CHECK(discrepancy[1] > discrepancy[2]);
}

TEST_CASE("guides: bad input gets a clear error", "[guides][errors]") {
  const auto samples = test::sphere_samples(500, 1);
  const auto graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
  auto field = dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm));
  const std::vector<dirfield::Discontinuity> source_only = {dirfield::Discontinuity::source(test::Point(0, 0, 1), 0.2)};
  CHECK_THROWS_WITH(dirfield::harmonic_guidance(graph, field, params::discontinuities(source_only)),
                    Catch::Contains("at least one source and one sink"));
  const auto harmonic = dirfield::harmonic_guidance(graph, field, params::discontinuities(test::poles(0.2)));
  CHECK_THROWS_WITH(dirfield::relax_directions(graph, field, params::guide(std::cref(harmonic.guide)).guide_weight(-1.)),
                    Catch::Contains("guide_weight"));
  const auto other = dirfield::build_neighborhood_graph(test::sphere_samples(400, 2), params::point_map(pm));
  CHECK_THROWS_WITH(dirfield::relax_directions(other, field, params::guide(std::cref(harmonic.guide))),
                    Catch::Contains("differ"));
}
