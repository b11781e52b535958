// The exact smoothest field and multiresolution relaxation: against analytic solutions (a line field on a
// strip, the meridians of the sphere), against each other and a direct solve, determinism, the soft guide
// term, and bad input.
#include "field_support.h"

#include <dirfield/compute_direction_field.h>
#include <dirfield/field_analysis.h>
#include <dirfield/initial_directions.h>
#include <dirfield/propagate_directions.h>
#include <dirfield/relax_directions.h>
#include <dirfield/smoothest_field.h>

#include <dirfield/internal/solvers/Smoothness_system.h>

#include <CGAL/property_map.h>

#include <Eigen/Eigenvalues>

#include <utility>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

using test::Point_with_normal;
using Vertex = dirfield::Neighborhood_graph::Vertex;
namespace params = dirfield::parameters;

namespace {

using test::nm;
using test::pm;

/// Random points on the strip [0, 1] x [0, 0.3] of the plane z = 0.
std::vector<Point_with_normal> strip(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Point_with_normal> out;
  for (std::size_t i = 0; i != n; ++i) out.emplace_back(test::Point(u(rng), 0.3 * u(rng), 0), test::Vector(0, 0, 1));
  return out;
}

double max_angle_degrees(const dirfield::Direction_field& a, const dirfield::Direction_field& b) {
  double worst = 0;
  for (Vertex v = 0; v != a.size(); ++v) worst = std::max(worst, test::angle_degrees(a.direction(v), b.direction(v)));
  return worst;
}

/// Sphere samples with the poles' directions only.
struct Poles_sphere {
  std::vector<Point_with_normal> samples;
  dirfield::Neighborhood_graph graph;
  dirfield::Direction_field initial;  ///< the poles' directions only
  explicit Poles_sphere(std::size_t n, unsigned seed = 3) : samples(test::sphere_samples(n, seed)) {
    graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
    initial = dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm));
    dirfield::initialize_directions(samples, graph, initial, params::discontinuities(test::poles(0.1)));
  }
};

/// Mean and largest angle, in degrees, between the strip's line field and `expected(x)` (radians), over the
/// points between the two constrained bands. A line: theta and theta + pi are the same.
template <class Expected>
std::pair<double, double> strip_line_errors(const dirfield::Neighborhood_graph& graph, const dirfield::Direction_field& field,
                                            const Expected& expected) {
  double worst = 0, sum = 0;
  std::size_t count = 0;
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    const double x = graph.point(v).x();
    if (x < 0.05 || x > 0.95) continue;
    const auto& d = field.direction(v);
    double error = std::fmod(std::abs(std::atan2(d.y(), d.x()) - expected(x)), M_PI);
    error = std::min(error, M_PI - error) * 180 / M_PI;
    worst = std::max(worst, error);
    sum += error;
    ++count;
  }
  return {sum / double(count), worst};
}

void check_constraints_kept(const dirfield::Direction_field& initial, const dirfield::Direction_field& field) {
  std::size_t changed = 0;
  for (Vertex v = 0; v != field.size(); ++v)
    if (initial.is_constrained(v) && !(field.direction(v) == initial.direction(v))) ++changed;
  CHECK(changed == 0);
}

}  // namespace

TEST_CASE("optimum: on a strip between two constrained line directions, the smoothest line fields are the analytic ones",
          "[optimum][exact]") {
  // Lines at 0 degrees for x < 0.05 and at 60 degrees for x > 0.95 (N = 2). The quadratic energy's minimizer is
  // harmonic in z = exp(2 i theta): constant across the strip and linear along it between the two bands (the
  // long sides are free), so theta(x) = arg((1 - s) + s exp(i 120 deg)) / 2 with s = (x - 0.05) / 0.9.
  const auto samples = strip(6000, 11);
  const auto graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
  auto field = dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm).symmetry_order(2));
  const double end_angle = M_PI / 3;
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    const double x = graph.point(v).x();
    if (x < 0.05 || x > 0.95) {
      const double a = x < 0.05 ? 0 : end_angle;
      field.set_direction(v, test::Vector(std::cos(a), std::sin(a), 0));
      field.set_constrained(v, true);
    }
  }
  const auto initial = field;
  const auto result = dirfield::smoothest_field(graph, field);
  CHECK(result.converged);
  CHECK(result.residual <= 1e-6);
  CHECK(result.levels >= 2);
  CHECK(result.vanishing == 0);
  CHECK(result.unconstrained_components == 0);
  check_constraints_kept(initial, field);
  const auto [mean, worst] = strip_line_errors(graph, field, [&](double x) {
    const double s = (x - 0.05) / 0.9;
    return std::atan2(s * std::sin(2 * end_angle), 1 - s + s * std::cos(2 * end_angle)) / 2;
  });
  INFO("degrees from the analytic line field: mean " << mean << ", max " << worst);
  // Measured 0.61 mean, 3.5 max: the random sampling's density varies, and the Gaussian weights smear the
  // bands' edges over h.
  CHECK(mean < 1);
  CHECK(worst < 5);
  // The multigrid solve agrees with Eigen's sparse LDLT of the whole system.
  auto direct = initial;
  const auto direct_result = dirfield::smoothest_field(graph, direct, params::multiresolution(false));
  CHECK(direct_result.levels == 1);
  CHECK(direct_result.residual < 1e-9);
  CHECK(max_angle_degrees(direct, field) < 0.01);
  CHECK(result.lower_bound <= result.energy);

  // Multiresolution relaxation (block Gauss-Seidel passes over 3 levels) from the constraints alone: the
  // smoothest unit line field, whose angle grows linearly along the strip (the quadratic's normalized
  // minimizer above is not a unit field's minimum: relaxation ends below its energy).
  auto relaxed = initial;
  const auto relaxation = dirfield::relax_directions(
      graph, relaxed, params::multiresolution(true).coarsest_level_points(1000).number_of_iterations(10));
  CHECK(relaxation.levels == 3);
  check_constraints_kept(initial, relaxed);
  const auto [relaxed_mean, relaxed_worst] =
      strip_line_errors(graph, relaxed, [&](double x) { return (x - 0.05) / 0.9 * end_angle; });
  INFO("relaxed: degrees from the linear angle: mean " << relaxed_mean << ", max " << relaxed_worst
                                                       << "; energy " << relaxation.energy.back() << " (exact "
                                                       << result.energy << ")");
  // Measured 1.34 mean, 3.2 max (Jacobi passes: 1.22, 2.9, at a 0.5% higher energy).
  CHECK(relaxed_mean < 1.5);
  CHECK(relaxed_worst < 4);
  CHECK(relaxation.energy.back() < result.energy);
}

TEST_CASE("optimum: on the sphere the exact field is close to the meridian field, and multiresolution relaxation reaches it",
          "[optimum]") {
  const Poles_sphere sphere(100000);
  auto exact = sphere.initial;
  const auto result = dirfield::smoothest_field(sphere.graph, exact);
  CHECK(result.converged);
  CHECK(result.levels >= 4);
  check_constraints_kept(sphere.initial, exact);
  const auto deviation = test::meridian_deviation(sphere.graph, exact);
  INFO("exact: degrees from the meridians: mean " << test::mean(deviation) << ", max "
                                                  << *std::max_element(deviation.begin(), deviation.end()));
  // Measured 1.76 mean, 8.7 max (the wavefront with 10 passes: 0.96 mean, at a 0.2% higher energy): on random
  // samples the energy's optimum is not exactly the meridian field, the sampling's density varies.
  CHECK(test::mean(deviation) < 2);
  CHECK(*std::max_element(deviation.begin(), deviation.end()) < 10);
  CHECK(result.energy == Approx(dirfield::smoothness_energy(sphere.graph, exact)));
  const auto singularities = dirfield::find_singularities(sphere.graph, exact);
  CHECK(singularities.size() == 2);
  CHECK(dirfield::count_spurious(singularities, test::poles(0.1), sphere.graph.radius()) == 0);

  // The paper's wavefront and relaxation: within 1% of the optimum, and above the quadratic lower bound.
  auto paper = sphere.initial;
  dirfield::propagate_directions(sphere.graph, paper);
  const auto relaxed = dirfield::relax_directions(sphere.graph, paper);
  INFO("energies: exact " << result.energy << ", lower bound " << result.lower_bound << ", wavefront + 10 passes "
                          << relaxed.energy.back());
  CHECK(relaxed.energy.back() >= result.lower_bound);
  CHECK(relaxed.energy.back() <= 1.01 * result.energy);

  // Multiresolution from the initial directions alone (no wavefront on the 100k points).
  auto multilevel = sphere.initial;
  const auto multi = dirfield::relax_directions(sphere.graph, multilevel, params::multiresolution(true));
  INFO("multiresolution: " << multi.energy.back() << " after " << multi.levels << " levels");
  CHECK(multi.levels >= 3);
  CHECK(multi.energy.back() >= result.lower_bound);
  CHECK(multi.energy.back() <= 1.01 * result.energy);
  check_constraints_kept(sphere.initial, multilevel);
  const auto multi_singularities = dirfield::find_singularities(sphere.graph, multilevel);
  CHECK(multi_singularities.size() == 2);
  CHECK(dirfield::count_spurious(multi_singularities, test::poles(0.1), sphere.graph.radius()) == 0);
  // The faster setting benchmark/scaling times beside the default, 5 passes per level: within 1% as well;
  // and Jacobi passes instead of the default block Gauss-Seidel end farther from the optimum (measured 0.9996
  // and 1.0023 of its energy).
  auto fast = sphere.initial, fast_jacobi = sphere.initial;
  const auto fast_result = dirfield::relax_directions(sphere.graph, fast, params::multiresolution(true).number_of_iterations(5));
  const auto jacobi_result = dirfield::relax_directions(
      sphere.graph, fast_jacobi,
      params::multiresolution(true).number_of_iterations(5).relaxation_order(dirfield::Relaxation_order::jacobi));
  INFO("multiresolution, 5 passes per level: " << fast_result.energy.back() << ", with Jacobi passes "
                                               << jacobi_result.energy.back());
  CHECK(fast_result.energy.back() <= 1.01 * result.energy);
  CHECK(std::abs(fast_result.energy.back() - result.energy) < std::abs(jacobi_result.energy.back() - result.energy));
  CHECK(dirfield::count_spurious(dirfield::find_singularities(sphere.graph, fast), test::poles(0.1), sphere.graph.radius()) == 0);
  WARN("100k sphere, 5 passes per level, over the exact energy: block Gauss-Seidel " << fast_result.energy.back() / result.energy
       << ", Jacobi " << jacobi_result.energy.back() / result.energy);
  // Without the levels, ten passes from the initial directions reach only a few neighborhoods past the caps.
  auto single = sphere.initial;
  dirfield::relax_directions(sphere.graph, single);
  std::size_t undirected = 0;
  for (Vertex v = 0; v != single.size(); ++v) undirected += !single.is_directed(v);
  CHECK(undirected > single.size() / 2);
}

TEST_CASE("optimum: the exact solve and multiresolution give the same field at 1 and 2 threads", "[optimum][determinism]") {
  const Poles_sphere sphere(30000, 5);
  auto run = [&] {
    auto exact = sphere.initial, multilevel = sphere.initial;
    dirfield::smoothest_field(sphere.graph, exact);
    dirfield::relax_directions(sphere.graph, multilevel, params::multiresolution(true));
    return std::make_pair(exact.directions(), multilevel.directions());
  };
  const auto reference = run();
#ifdef CGAL_LINKED_WITH_TBB
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    CHECK(run() == reference);
  }
#endif
  // compute_direction_field's field methods give the same fields.
  auto samples = sphere.samples;
  for (const auto method : {dirfield::Field_method::smoothest, dirfield::Field_method::multiresolution}) {
    const auto r = dirfield::compute_direction_field(
        samples, params::point_map(pm).normal_map(nm).discontinuities(test::poles(0.1)).field_method(method));
    const auto& expected = method == dirfield::Field_method::smoothest ? reference.first : reference.second;
    double worst = 0;
    for (Vertex v = 0; v != r.field.size(); ++v) worst = std::max(worst, test::angle_degrees(r.field.direction(v), expected[v]));
    CHECK(worst < 1e-4);  // not bit-equal: compute_direction_field normalizes the normals once more
    CHECK(r.smoothest.has_value() == (method == dirfield::Field_method::smoothest));
    CHECK(r.propagation.order.empty());
  }
  // The callback follows the finest level's solve and can stop it.
  std::vector<double> progress;
  auto followed = sphere.initial, stopped = sphere.initial;
  const auto full = dirfield::smoothest_field(sphere.graph, followed, params::callback([&](double p) {
    progress.push_back(p);
    return true;
  }));
  CHECK_FALSE(full.cancelled);
  CHECK(progress.size() + 1 == full.iterations);  // after every iteration but the converged one
  CHECK(std::is_sorted(progress.begin(), progress.end()));
  CHECK(followed.directions() == reference.first);
  const auto cut = dirfield::smoothest_field(sphere.graph, stopped, params::callback([](double) { return false; }));
  CHECK(cut.cancelled);
  CHECK(cut.iterations == 1);
  CHECK_FALSE(cut.converged);
}

TEST_CASE("optimum: the guide as a soft term, and a component without constraint gets the least eigenvector", "[optimum]") {
  const auto samples = strip(3000, 12);
  const auto graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
  const auto blank = dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm));
  SECTION("no constraint, no guide: on the plane the least eigenvector is a parallel field") {
    auto field = blank;
    const auto r = dirfield::smoothest_field(graph, field, params::coarsest_level_points(500));
    CHECK(r.unconstrained_components == 1);
    CHECK(r.free_vertices == graph.number_of_vertices());
    CHECK(r.levels > 1);
    double worst = 0;
    for (Vertex v = 0; v != graph.number_of_vertices(); ++v)
      worst = std::max(worst, test::angle_degrees(field.direction(v), field.direction(0)));
    CHECK(worst < 0.1);
    CHECK(r.energy < 1e-6);
  }
  SECTION("no constraint and a point far from the rest (no weight to anyone): unit directions, no error") {
    auto lonely = samples;
    lonely.emplace_back(test::Point(20, 20, 0), test::Vector(0, 0, 1));
    const auto g = dirfield::build_neighborhood_graph(lonely, params::point_map(pm));
    auto field = dirfield::make_direction_field(lonely, g, params::point_map(pm).normal_map(nm));
    const auto r = dirfield::smoothest_field(g, field, params::coarsest_level_points(500));
    CHECK(r.unconstrained_components >= 2);
    for (Vertex v = 0; v != field.size(); ++v) REQUIRE(field.direction(v).squared_length() == Approx(1));
  }
  SECTION("a constant guide alone is followed exactly; against a constraint it is a dial") {
    dirfield::Guide guide;
    guide.direction.assign(graph.number_of_vertices(), test::Vector(1, 1, 0) / std::sqrt(2.));
    auto field = blank;
    const auto r = dirfield::smoothest_field(graph, field, params::guide(std::cref(guide)));
    CHECK(r.unconstrained_components == 0);
    CHECK(r.free_vertices == graph.number_of_vertices());
    double worst = 0;
    for (Vertex v = 0; v != graph.number_of_vertices(); ++v)
      worst = std::max(worst, test::angle_degrees(field.direction(v), guide.direction[v]));
    CHECK(worst < 1e-4);
    // Constrain the left end along x: a light guide leaves the field near x, a heavy one near the guide.
    auto constrained = blank;
    for (Vertex v = 0; v != graph.number_of_vertices(); ++v)
      if (graph.point(v).x() < 0.05) {
        constrained.set_direction(v, test::Vector(1, 0, 0));
        constrained.set_constrained(v, true);
      }
    auto mean_angle_to_x = [&](double weight) {
      auto f = constrained;
      dirfield::smoothest_field(graph, f, params::guide(std::cref(guide)).guide_weight(weight));
      double sum = 0;
      for (Vertex v = 0; v != graph.number_of_vertices(); ++v) sum += test::angle_degrees(f.direction(v), test::Vector(1, 0, 0));
      return sum / double(graph.number_of_vertices());
    };
    const double light = mean_angle_to_x(1e-4), heavy = mean_angle_to_x(10);
    INFO("mean angle to x: guide weight 1e-4 " << light << ", 10 " << heavy);
    CHECK(light < 10);
    CHECK(heavy > 40);
  }
}

TEST_CASE("optimum: without constraints the exact field on the sphere is the least eigenvector (index sum 2)", "[optimum]") {
  const auto samples = test::sphere_samples(1000, 5);
  const auto graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
  for (const int symmetry : {1, 4}) {
    const auto blank = dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm).symmetry_order(symmetry));
    // The dense generalized eigenproblem A x = lambda D x of the same system.
    const auto system = dirfield::internal::Smoothness_system::build(graph, blank, 0.5, nullptr, 0, CGAL::Sequential_tag());
    const Eigen::Index n = Eigen::Index(graph.number_of_vertices());
    Eigen::MatrixXcd a = Eigen::MatrixXcd::Zero(n, n), d = a;
    for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
      a(v, v) = d(v, v) = system.diagonal(v);
      std::size_t e = graph.first_edge(v);
      for (const Vertex w : graph.neighbors(v)) a(v, w) -= system.coefficient(e++);
    }
    const Eigen::VectorXd lambda =
        Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXcd>(a, d, Eigen::EigenvaluesOnly).eigenvalues();
    for (const std::size_t coarsest : {std::size_t(2000), std::size_t(300)}) {
      auto field = blank;
      const auto r = dirfield::smoothest_field(graph, field, params::coarsest_level_points(coarsest));
      INFO("symmetry " << symmetry << ", levels " << r.levels << ": lower bound " << r.lower_bound << ", least eigenvalues "
                       << lambda[0] << " " << lambda[1]);
      if (r.levels == 1)
        CHECK(std::abs(r.lower_bound - lambda[0]) <= 1e-6 * lambda[0]);  // converged: the least eigenvalue
      else
        CHECK((r.lower_bound >= lambda[0] * (1 - 1e-6) && r.lower_bound < lambda[1]));  // in the least eigenspace
      CHECK(dirfield::index_sum(dirfield::find_singularities(graph, field)) == Approx(2));
      for (Vertex v = 0; v != graph.number_of_vertices(); ++v) REQUIRE(field.direction(v).squared_length() == Approx(1));
    }
  }
}

TEST_CASE("optimum: every method and symmetry writes unit tangent directions, with and without constraints", "[optimum]") {
  auto samples = test::sphere_samples(3000, 8);
  const auto np = params::point_map(pm).normal_map(nm);
  for (const auto method : {dirfield::Field_method::wavefront_relaxation, dirfield::Field_method::multiresolution,
                            dirfield::Field_method::smoothest})
    for (const int symmetry : {1, 2, 4})
      for (const bool constrained : {false, true}) {
        const auto ds = constrained ? test::poles(0.1) : std::vector<dirfield::Discontinuity>();
        const auto result = dirfield::compute_direction_field(
            samples, np.field_method(method).symmetry_order(symmetry).discontinuities(ds).coarsest_level_points(500));
        INFO("method " << int(method) << ", symmetry " << symmetry << (constrained ? ", poles" : ", no constraint"));
        double worst_length = 0, worst_normal = 0;
        for (Vertex v = 0; v != result.field.size(); ++v) {
          const auto d = result.field.direction(v);
          worst_length = std::max(worst_length, std::abs(std::sqrt(d.squared_length()) - 1));  // NaN fails below
          if (!(std::abs(std::sqrt(d.squared_length()) - 1) < 1)) worst_length = 1;
          worst_normal = std::max(worst_normal, std::abs(d * result.field.normal(v)));
        }
        CHECK(worst_length < 1e-9);
        CHECK(worst_normal < 1e-9);
      }
}

TEST_CASE("optimum: bad input gets a clear error", "[optimum][errors]") {
  const Poles_sphere sphere(2000);
  auto field = sphere.initial;
  CHECK_THROWS_WITH(dirfield::smoothest_field(sphere.graph, field, params::solver_tolerance(0.)),
                    Catch::Contains("solver_tolerance"));
  CHECK_THROWS_WITH(dirfield::relax_directions(sphere.graph, field,
                                               params::multiresolution(true).relaxation_radii(std::vector<double>{0.1})),
                    Catch::Contains("multiresolution"));
  dirfield::Direction_field other(dirfield::internal::Vector_array(10, test::Vector(0, 0, 1)), 1);
  CHECK_THROWS_AS(dirfield::smoothest_field(sphere.graph, other), dirfield::Invalid_input);
  // A line guide on a vector field where nothing is directed yet adds nothing: every component unconstrained,
  // solved by its least eigenvector.
  dirfield::Guide lines;
  lines.symmetry = 2;
  lines.direction.assign(sphere.graph.number_of_vertices(), test::Vector(0, 0, 0));
  auto blank = dirfield::make_direction_field(sphere.samples, sphere.graph, params::point_map(pm).normal_map(nm));
  const auto r = dirfield::smoothest_field(sphere.graph, blank, params::guide(std::cref(lines)));
  CHECK(r.unconstrained_components >= 1);
  CHECK(r.free_vertices == sphere.graph.number_of_vertices());
  for (Vertex v = 0; v != blank.size(); ++v) REQUIRE(blank.direction(v).squared_length() == Approx(1));
}
