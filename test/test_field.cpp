// The direction field (the paper's Section 3): accuracy of the wavefront against the sphere's meridians,
// relaxation's energy, singularities (Poincare-Hopf), exactness of dist against Boost's Dijkstra,
// constraints, determinism, the bunny, and bad input.
#include "field_support.h"

#include <dirfield/compute_direction_field.h>
#include <dirfield/field_analysis.h>
#include <dirfield/initial_directions.h>
#include <dirfield/internal/field/Edge_weights.h>
#include <dirfield/propagate_directions.h>
#include <dirfield/relax_directions.h>

#include <CGAL/IO/read_points.h>
#include <CGAL/property_map.h>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <limits>

using test::mean;
using test::meridian_deviation;
using test::poles;
using test::Point_with_normal;
using Vertex = dirfield::Neighborhood_graph::Vertex;
namespace params = dirfield::parameters;

namespace {

using test::nm;
using test::pm;

/// Points with per-point vectors, addressed by index: the maps are keyed by the range's elements, indices.
struct Indexed {
  std::vector<test::Point> points;
  std::vector<test::Vector> normals, directions;
  std::vector<unsigned char> constrained;
  std::vector<std::size_t> ids;

  explicit Indexed(const std::vector<Point_with_normal>& samples) {
    for (const auto& [p, n] : samples) {
      points.push_back(p);
      normals.push_back(n);
    }
    directions.assign(points.size(), CGAL::NULL_VECTOR);
    constrained.assign(points.size(), 1);
    ids.resize(points.size());
    std::iota(ids.begin(), ids.end(), std::size_t(0));
  }
  auto np() {
    return params::point_map(CGAL::make_property_map(std::as_const(points)))
        .normal_map(CGAL::make_property_map(normals))
        .direction_map(CGAL::make_property_map(directions))
        .point_is_constrained_map(CGAL::make_property_map(std::as_const(constrained)));
  }
};

struct Sphere_run {
  dirfield::Neighborhood_graph graph;
  dirfield::Direction_field field;
  dirfield::Propagation_result wave;
};

template <class NP>
Sphere_run sphere_wavefront(const std::vector<Point_with_normal>& samples, const NP& np) {
  Sphere_run run;
  run.graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
  run.field = dirfield::make_direction_field(samples, run.graph, params::point_map(pm).normal_map(nm));
  dirfield::initialize_directions(samples, run.graph, run.field, params::discontinuities(poles(0.1)));
  run.wave = dirfield::propagate_directions(run.graph, run.field, np);
  return run;
}

/// The singularities are exactly the two poles, each of index +1.
void check_only_the_poles(const Sphere_run& run) {
  const auto singularities = dirfield::find_singularities(run.graph, run.field);
  CHECK(singularities.size() == 2);
  CHECK(dirfield::index_sum(singularities) == 2);
  CHECK(dirfield::count_spurious(singularities, poles(0.1), run.graph.radius()) == 0);
  for (const auto& s : singularities) CHECK(s.index == 1);
}

}  // namespace

TEST_CASE("field: on the unit sphere the wavefront follows the meridians", "[field][sphere]") {
  // 20k uniform random samples with exact normals, a source at the north pole and a sink at the south
  // pole (radii 0.1); three independent samplings.
  for (unsigned seed : {20u, 21u, 22u}) {
    INFO("sampling seed " << seed);
    const auto samples = test::sphere_samples(20000, seed);
    Sphere_run run = sphere_wavefront(samples, params::default_values());
    const auto deviation = meridian_deviation(run.graph, run.field);
    INFO("default wavefront: mean " << mean(deviation) << " deg, 99th percentile " << test::quantile(deviation, 0.99));
    CHECK(mean(deviation) <= 4);
    CHECK(test::quantile(deviation, 0.99) <= 12);
    CHECK(run.wave.fallbacks == 0);
    check_only_the_poles(run);

    // Relaxation (Jacobi and Gauss-Seidel): the energy never increases from one pass to the next. Block
    // Gauss-Seidel (whose entries before the last are estimates) ends below Jacobi.
    using Order = dirfield::Relaxation_order;
    double jacobi_energy = 0;
    for (auto order : {Order::jacobi, Order::gauss_seidel, Order::block_gauss_seidel}) {
      auto field = run.field;
      const auto relaxed =
          dirfield::relax_directions(run.graph, field, params::number_of_iterations(10).relaxation_order(order));
      REQUIRE(relaxed.energy.size() == 11);
      if (order == Order::block_gauss_seidel)
        CHECK(relaxed.energy.back() < jacobi_energy);
      else
        for (std::size_t k = 1; k != relaxed.energy.size(); ++k) CHECK(relaxed.energy[k] <= relaxed.energy[k - 1]);
      if (order == Order::jacobi) jacobi_energy = relaxed.energy.back();
      const auto after = meridian_deviation(run.graph, field);
      WARN("seed " << seed << (order == Order::jacobi ? " Jacobi" : order == Order::gauss_seidel ? " Gauss-Seidel" : " block Gauss-Seidel")
                   << ": after 10 passes mean " << mean(after) << " deg, energy " << relaxed.energy.back()
                   << " (wavefront " << mean(deviation) << ")");
    }

    // The variants, for the record: the paper's Eq. 2 (sum, then project) in the paper's order, and each
    // change on its own.
    using E = dirfield::Direction_estimator;
    using O = dirfield::Wavefront_order;
    struct Variant {
      const char* name;
      E estimator;
      bool transport;
      O order;
    };
    for (const Variant& variant : {Variant{"paper (Eq. 2, project, graph distance)", E::average, false, O::graph_distance},
                                   Variant{"transported average, graph distance", E::average, true, O::graph_distance},
                                   Variant{"first-order fit, graph distance", E::linear_fit, true, O::graph_distance},
                                   Variant{"transported average, smoothed distance", E::average, true, O::geodesic}}) {
      const auto other = sphere_wavefront(samples, params::direction_estimator(variant.estimator)
                                                       .transport_directions(variant.transport)
                                                       .wavefront_order(variant.order));
      const auto d = meridian_deviation(other.graph, other.field);
      WARN("seed " << seed << " " << variant.name << ": mean " << mean(d) << " deg, 99th percentile "
                   << test::quantile(d, 0.99) << " (default: " << mean(deviation) << ", "
                   << test::quantile(deviation, 0.99) << ")");
    }
  }
}

TEST_CASE("field: on a plane, Jacobi passes lower the energy every time and reach a constant field",
          "[field][relaxation]") {
  // A patch about 6 h across. (On larger patches a vortex of the random start can stay pinned by the
  // sampling for thousands of local passes: 1,500 points, 10 h across, kept one.)
  std::vector<Point_with_normal> plane;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i != 800; ++i) plane.emplace_back(test::Point(u(rng), u(rng), 0), test::Vector(0, 0, 1));
  Indexed cloud(plane);
  for (auto& d : cloud.directions) {
    const double a = u(rng) * 2 * M_PI;
    d = test::Vector(std::cos(a), std::sin(a), 0);
  }
  cloud.constrained.assign(cloud.points.size(), 0);
  const auto graph = dirfield::build_neighborhood_graph(cloud.ids, cloud.np());
  auto field = dirfield::make_direction_field(cloud.ids, graph, cloud.np());
  dirfield::initialize_directions(cloud.ids, graph, field, cloud.np());
  // Zero passes: nothing changes, and the energy of the field as it is is still reported.
  const auto before = field.directions();
  const auto none = dirfield::relax_directions(graph, field, params::number_of_iterations(0));
  CHECK(none.passes == 0);
  REQUIRE(none.energy.size() == 1);
  CHECK(none.energy.front() > 0.5);
  CHECK(field.directions() == before);
  const auto relaxed = dirfield::relax_directions(graph, field, params::number_of_iterations(400));
  for (std::size_t k = 1; k != relaxed.energy.size(); ++k)
    if (relaxed.energy[k - 1] > 1e-12) REQUIRE(relaxed.energy[k] < relaxed.energy[k - 1]);  // above rounding
  CHECK(relaxed.energy.front() > 0.5);  // random
  CHECK(relaxed.energy.back() < 1e-6);
  // Constant: every direction within a degree of the mean direction.
  test::Vector sum(0, 0, 0);
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) sum = sum + field.direction(v);
  double worst = 0;
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) worst = std::max(worst, test::angle_degrees(field.direction(v), sum));
  CHECK(worst < 1);
}

TEST_CASE("field: a torus with one constrained direction along the tube has no singularity", "[field]") {
  // Uniform samples of the torus (R = 1, r = 0.35) by rejection, with exact normals.
  std::vector<Point_with_normal> torus;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 2 * M_PI), v01(0, 1);
  const double R = 1, r = 0.35;
  while (torus.size() < 12000) {
    const double phi = u(rng), theta = u(rng);
    if (v01(rng) > (R + r * std::cos(theta)) / (R + r)) continue;  // area element
    const test::Vector n(std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi), std::sin(theta));
    torus.emplace_back(test::Point((R + r * std::cos(theta)) * std::cos(phi), (R + r * std::cos(theta)) * std::sin(phi),
                                   r * std::sin(theta)),
                       n);
  }
  // One point's direction along the tube (the toroidal direction), constrained.
  Indexed cloud(torus);
  const auto& p0 = cloud.points[0];
  cloud.directions[0] = test::Vector(-p0.y(), p0.x(), 0);
  const auto graph = dirfield::build_neighborhood_graph(cloud.ids, cloud.np());
  auto field = dirfield::make_direction_field(cloud.ids, graph, cloud.np());
  const auto init = dirfield::initialize_directions(cloud.ids, graph, field, cloud.np());
  CHECK(init.from_direction_map == 1);
  CHECK(init.random_seeds == 0);
  dirfield::propagate_directions(graph, field);
  CHECK(dirfield::find_singularities(graph, field).empty());
  dirfield::relax_directions(graph, field);
  CHECK(dirfield::find_singularities(graph, field).empty());
}

TEST_CASE("field: wavefront dist is Dijkstra's, and constrained points never change", "[field][exact]") {
  const auto samples = test::sphere_samples(8000, 30);
  for (auto order : {dirfield::Wavefront_order::geodesic, dirfield::Wavefront_order::graph_distance}) {
  Sphere_run run = sphere_wavefront(samples, params::wavefront_order(order));
  // Boost's Dijkstra on the same graph, from the same seeds.
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                                      boost::property<boost::edge_weight_t, double>>;
  Graph g(run.graph.number_of_vertices());
  for (Vertex v = 0; v != run.graph.number_of_vertices(); ++v)
    for (const Vertex w : run.graph.neighbors(v)) boost::add_edge(v, w, run.graph.edge_length(v, w), g);
  std::vector<Vertex> seeds;
  for (Vertex v = 0; v != run.graph.number_of_vertices(); ++v)
    if (run.wave.order[v] < run.wave.seeds) seeds.push_back(v);
  REQUIRE(seeds.size() == run.wave.seeds);
  std::vector<double> dist(run.graph.number_of_vertices());
  boost::dijkstra_shortest_paths(g, seeds.begin(), seeds.end(), boost::dummy_property_map(),
                                 boost::make_iterator_property_map(dist.begin(), boost::get(boost::vertex_index, g)),
                                 boost::get(boost::edge_weight, g), boost::get(boost::vertex_index, g), std::less<double>(),
                                 boost::closed_plus<double>(), std::numeric_limits<double>::infinity(), 0.,
                                 boost::default_dijkstra_visitor());
  std::size_t differ = 0;
  for (Vertex v = 0; v != run.graph.number_of_vertices(); ++v) differ += dist[v] != run.wave.dist[v];
  CHECK(differ == 0);

  // The conquest order is a permutation, seeds first; with the paper's order, dist never decreases along it
  // (no deferral or fallback here).
  std::vector<Vertex> by_order(run.graph.number_of_vertices(), Vertex(-1));
  for (Vertex v = 0; v != by_order.size(); ++v) by_order[run.wave.order[v]] = v;
  CHECK(std::count(by_order.begin(), by_order.end(), Vertex(-1)) == 0);
  CHECK(run.wave.deferrals + run.wave.fallbacks == 0);
  if (order == dirfield::Wavefront_order::graph_distance)
    for (std::size_t k = 1; k != by_order.size(); ++k) REQUIRE(run.wave.dist[by_order[k]] >= run.wave.dist[by_order[k - 1]]);
  }

  // Constrained directions are bitwise unchanged by the wavefront and by relaxation.
  Sphere_run run = sphere_wavefront(samples, params::default_values());
  auto field = dirfield::make_direction_field(samples, run.graph, params::point_map(pm).normal_map(nm));
  dirfield::initialize_directions(samples, run.graph, field, params::discontinuities(poles(0.2)));
  const auto before = field.directions();
  dirfield::propagate_directions(run.graph, field);
  dirfield::relax_directions(run.graph, field, params::number_of_iterations(5));
  dirfield::relax_directions(run.graph, field, params::number_of_iterations(5).relaxation_order(dirfield::Relaxation_order::gauss_seidel));
  dirfield::relax_directions(run.graph, field,
                             params::number_of_iterations(5).relaxation_order(dirfield::Relaxation_order::block_gauss_seidel));
  std::size_t constrained = 0;
  for (Vertex v = 0; v != run.graph.number_of_vertices(); ++v)
    if (field.is_constrained(v)) {
      ++constrained;
      REQUIRE(field.direction(v) == before[v]);
    }
  CHECK(constrained > 100);
}

TEST_CASE("field: the same seed gives the same field at 1 and 2 threads", "[field][determinism]") {
  // Two far spheres, no discontinuity: each component is seeded at a random point.
  std::vector<Point_with_normal> points = test::sphere_samples(6000, 41);
  const auto other = test::sphere_samples(4000, 42, 1, test::Point(5, 0, 0));
  points.insert(points.end(), other.begin(), other.end());
  auto run = [&](unsigned seed) {
    Indexed cloud(points);
    const auto r = dirfield::compute_direction_field(cloud.ids, cloud.np().random_seed(seed));
    CHECK(r.initialization.random_seeds == 2);
    CHECK(r.propagation.fallbacks == 0);
    return cloud.directions;
  };
  const auto reference = run(7);
  for (const auto& d : reference) REQUIRE(d.squared_length() == Approx(1));
  CHECK(run(8) != reference);
#ifdef CGAL_LINKED_WITH_TBB
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    CHECK(run(7) == reference);
  }
#endif
}

TEST_CASE("field: the parts seeded at random split exactly where the normals disagree", "[field][determinism]") {
  // A sphere whose normals point out above the equator and in below it: two parts over agreeing neighbors.
  Indexed cloud(test::sphere_samples(6000, 43));
  const dirfield::Neighborhood_graph graph = dirfield::build_neighborhood_graph(cloud.ids, cloud.np());
  dirfield::Vector_array normals;
  std::size_t upper = 0;
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    const dirfield::Vector radial = graph.point(v) - CGAL::ORIGIN;
    normals.push_back(radial.z() >= 0 ? radial : -radial);
    upper += radial.z() >= 0 ? 1 : 0;
  }
  const dirfield::Direction_field field(normals, 1);
  using dirfield::internal::agreeing_components;
  // Every edge counted: the components a breadth-first search finds, numbered by their first vertex.
  const dirfield::Graph_components all = agreeing_components<CGAL::Parallel_tag>(graph, field, -1);
  const std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> bfs(graph.number_of_vertices(), none);
  std::uint32_t parts = 0;
  for (Vertex seed = 0; seed != graph.number_of_vertices(); ++seed) {
    if (bfs[seed] != none) continue;
    std::vector<Vertex> queue{seed};
    bfs[seed] = parts;
    for (std::size_t head = 0; head != queue.size(); ++head)
      for (const Vertex w : graph.neighbors(queue[head]))
        if (bfs[w] == none) bfs[w] = parts, queue.push_back(w);
    ++parts;
  }
  CHECK(all.component_of == bfs);
  CHECK(all.count() == parts);
  CHECK(graph.connected_components().component_of == bfs);
  const dirfield::Graph_components split = agreeing_components<CGAL::Parallel_tag>(graph, field, 0.5);
  REQUIRE(split.count() == 2);
  CHECK(split.component_of[0] == 0);
  CHECK(split.size[0] == (graph.point(0).z() >= 0 ? upper : graph.number_of_vertices() - upper));
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v)
    REQUIRE((split.component_of[v] == split.component_of[0]) == ((graph.point(v).z() >= 0) == (graph.point(0).z() >= 0)));
  const dirfield::Graph_components sequential = agreeing_components<CGAL::Sequential_tag>(graph, field, 0.5);
  CHECK(sequential.component_of == split.component_of);
  CHECK(sequential.size == split.size);
}

TEST_CASE("field: the bunny from a source on the head to a sink under the feet", "[field][data]") {
  DIRFIELD_REQUIRE_DATA("meshes/bunny00.off");
  std::vector<Point_with_normal> bunny;
  REQUIRE(CGAL::IO::read_points(dirfield_data::file("meshes/bunny00.off"), std::back_inserter(bunny), CGAL::parameters::point_map(pm)));
  for (auto& p : bunny) p.second = CGAL::NULL_VECTOR;
  dirfield::estimate_normals(bunny, params::point_map(pm).normal_map(nm));
  const std::vector<dirfield::Discontinuity> discontinuities = {
      dirfield::Discontinuity::source(test::Point(-0.33, 0.296, 0.13), 0.05),
      dirfield::Discontinuity::sink(test::Point(-0.26, -0.49, 0.0), 0.05)};
  const auto graph = dirfield::build_neighborhood_graph(bunny, params::point_map(pm));
  auto field = dirfield::make_direction_field(bunny, graph, params::point_map(pm).normal_map(nm));
  dirfield::initialize_directions(bunny, graph, field, params::discontinuities(discontinuities));
  const auto wave = dirfield::propagate_directions(graph, field);
  CHECK(wave.fallbacks == 0);
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {  // every point has a unit tangent direction
    REQUIRE(field.direction(v).squared_length() == Approx(1));
    REQUIRE(std::abs(field.direction(v) * field.normal(v)) < 1e-9);
  }
  const auto first = dirfield::find_singularities(graph, field);
  dirfield::relax_directions(graph, field);
  const auto relaxed = dirfield::find_singularities(graph, field);
  CHECK(dirfield::index_sum(first) == 2);  // Poincare-Hopf on a genus-0 surface
  CHECK(dirfield::index_sum(relaxed) == 2);
  WARN("bunny: " << dirfield::count_spurious(first, discontinuities, graph.radius())
                 << " spurious singularities after the wavefront, "
                 << dirfield::count_spurious(relaxed, discontinuities, graph.radius()) << " after 10 passes");
}

TEST_CASE("field: edge weights in one byte, exp(-t) within 2^-8 up to the radius (Weight8)", "[field][exact]") {
  using dirfield::internal::Weight8;
  CHECK(sizeof(Weight8) == 1);
  CHECK(float(Weight8()) == 0.f);
  CHECK(float(Weight8(std::numeric_limits<double>::quiet_NaN())) == 0.f);
  CHECK(float(Weight8(17.)) == 0.f);  // past exp(-16.8)
  CHECK(float(Weight8(0.)) == 1.f);
  CHECK(float(Weight8(-0.5)) == 1.f);
  float previous = 1;  // decoding keeps the order
  for (double t = 0; t <= 16.8; t += 0.001) {  // t = |p_i - p|^2 / h^2: up to the radius, then the graph's extra edges
    const double w = std::exp(-t), decoded = Weight8(t);
    INFO("t " << t << ": " << w << " decoded " << decoded);
    CHECK(std::abs(decoded - w) <= w * (t <= 1 ? 0x1p-8 : 0.065));
    CHECK(decoded <= previous);
    previous = float(decoded);
  }
}

TEST_CASE("field: bad input gets a clear error", "[field][errors]") {
  using Catch::Matchers::Contains;
  auto samples = test::sphere_samples(2000, 3);
  const auto graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
  auto field = dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm));
  const std::vector<dirfield::Discontinuity> off_surface = {dirfield::Discontinuity::source(test::Point(0, 0, 3), 0.5)};
  CHECK_THROWS_WITH(dirfield::initialize_directions(samples, graph, field, params::discontinuities(off_surface)),
                    Contains("source 0") && Contains("contains no point"));
  CHECK_THROWS_WITH(dirfield::Discontinuity::sink(test::Point(0, 0, 1), -1.), Contains("radius"));
  CHECK_THROWS_WITH(dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm).symmetry_order(3)),
                    Contains("symmetry"));
  Indexed cloud(samples);
  cloud.directions[5] = cloud.normals[5];  // along the normal
  CHECK_THROWS_WITH(dirfield::initialize_directions(cloud.ids, graph, field, cloud.np()),
                    Contains("direction 5") && Contains("parallel"));
  cloud.directions[5] = test::Vector(std::nan(""), 0, 0);
  CHECK_THROWS_WITH(dirfield::initialize_directions(cloud.ids, graph, field, cloud.np()), Contains("direction 5"));
  samples[9].second = CGAL::NULL_VECTOR;
  CHECK_THROWS_WITH(dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm)), Contains("normal 9"));
  CHECK_THROWS_WITH(dirfield::propagate_directions(graph, field, params::normal_agreement_angle(0.)), Contains("normal_agreement_angle"));
  std::vector<Point_with_normal> fewer(samples.begin(), samples.begin() + 10);
  CHECK_THROWS_WITH(dirfield::write_directions(fewer, graph, field, params::direction_map(nm)), Contains("differ in size"));
}

TEST_CASE("field: compute_direction_field names and times its steps, in order", "[field]") {
  auto samples = test::sphere_samples(3000, 4);
  const std::vector<dirfield::Discontinuity> poles = {dirfield::Discontinuity::source(test::Point(0, 0, 1), 0.2),
                                                      dirfield::Discontinuity::sink(test::Point(0, 0, -1), 0.2)};
  using M = dirfield::Field_method;
  for (const auto& [method, guidance, steps] : std::vector<std::tuple<M, dirfield::Guidance, std::vector<std::string>>>{
           {M::wavefront_relaxation, dirfield::Guidance::none,
            {"graph", "normals", "initial_directions", "wavefront", "relaxation"}},
           {M::smoothest, dirfield::Guidance::harmonic,
            {"graph", "normals", "harmonic_guidance", "initial_directions", "smoothest_field"}},
           {M::wavefront_relaxation, dirfield::Guidance::curvature,
            {"graph", "normals", "principal_curvatures", "initial_directions", "wavefront", "relaxation"}},
           {M::multiresolution, dirfield::Guidance::none,
            {"graph", "normals", "initial_directions", "multiresolution_relaxation"}}}) {
    std::vector<std::string> announced;
    const auto result = dirfield::compute_direction_field(
        samples, params::point_map(pm).normal_map(nm).discontinuities(poles).field_method(method).guidance(guidance)
                     .stage_callback([&](const std::string& step) { announced.push_back(step); }));
    CHECK(announced == steps);
    REQUIRE(result.stage_seconds.size() == steps.size());
    for (std::size_t i = 0; i != steps.size(); ++i) {
      CHECK(result.stage_seconds[i].first == steps[i]);
      CHECK(result.stage_seconds[i].second >= 0);
    }
    // With or without the wavefront, dist is Eq. 1's: unguided, 0 on the discs and positive elsewhere.
    REQUIRE(result.propagation.dist.size() == samples.size());
    if (guidance == dirfield::Guidance::none)
      for (std::size_t v = 0; v != samples.size(); ++v)
        CHECK((result.propagation.dist[v] == 0) == result.field.is_constrained(dirfield::Neighborhood_graph::Vertex(v)));
  }
}

TEST_CASE("field: compute_direction_field on a graph built once gives the field it builds", "[field]") {
  auto samples = test::sphere_samples(3000, 5);
  const auto graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
  const auto np = params::point_map(pm).normal_map(nm).discontinuities(poles(0.2)).guidance(dirfield::Guidance::harmonic);
  auto again = samples;  // the first call writes the normals back made unit: the second reads the same input
  const auto built = dirfield::compute_direction_field(samples, np);
  const auto reused = dirfield::compute_direction_field(again, np.neighborhood_graph(std::cref(graph)));
  REQUIRE(reused.graph.number_of_vertices() == built.graph.number_of_vertices());
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    REQUIRE(reused.field.direction(v) == built.field.direction(v));
    REQUIRE(reused.graph.input_index(v) == built.graph.input_index(v));
  }
  // Another set of points, or the same in another order, is refused.
  auto fewer = samples;
  fewer.pop_back();
  CHECK_THROWS_WITH(dirfield::compute_direction_field(fewer, np.neighborhood_graph(std::cref(graph))),
                    Catch::Matchers::Contains("neighborhood_graph"));
  auto swapped = samples;
  std::swap(swapped[3], swapped[7]);
  CHECK_THROWS_WITH(dirfield::compute_direction_field(swapped, np.neighborhood_graph(std::cref(graph))),
                    Catch::Matchers::Contains("point 3 differs"));
}

TEST_CASE("field: a growing radius per pass, and the stop tolerance", "[field][relaxation]") {
  const auto samples = test::sphere_samples(5000, 6);
  auto run = sphere_wavefront(samples, params::default_values());
  const double h = run.graph.radius();
  auto grown = run.field;
  const auto schedule = dirfield::relax_directions(
      run.graph, grown, params::number_of_iterations(6).relaxation_radii(std::vector<double>{0.5 * h, 0.7 * h, h}));
  CHECK(schedule.passes == 6);
  for (Vertex v = 0; v != run.graph.number_of_vertices(); ++v) REQUIRE(grown.direction(v).squared_length() == Approx(1));
  CHECK(dirfield::smoothness_energy(run.graph, grown) < dirfield::smoothness_energy(run.graph, run.field));
  CHECK_THROWS_WITH(dirfield::relax_directions(run.graph, grown, params::relaxation_radii(std::vector<double>{-1.})),
                    Catch::Matchers::Contains("relaxation_radii"));
  auto tolerant = run.field;
  const auto stopped = dirfield::relax_directions(run.graph, tolerant, params::number_of_iterations(1000).energy_tolerance(1e-3));
  CHECK(stopped.converged);
  CHECK(stopped.passes < 1000);
}

TEST_CASE("field: progress and cancellation through the callback", "[field]") {
  const auto samples = test::sphere_samples(5000, 4);
  const auto graph = dirfield::build_neighborhood_graph(samples, params::point_map(pm));
  auto field = dirfield::make_direction_field(samples, graph, params::point_map(pm).normal_map(nm));
  dirfield::initialize_directions(samples, graph, field, params::discontinuities(poles(0.1)));
  std::vector<double> progress;
  const auto wave = dirfield::propagate_directions(graph, field, params::callback([&](double p) {
    progress.push_back(p);
    return true;
  }));
  CHECK(!wave.cancelled);
  CHECK(progress.size() >= 50);
  CHECK(std::is_sorted(progress.begin(), progress.end()));
  std::size_t calls = 0;
  const auto relaxed = dirfield::relax_directions(graph, field, params::number_of_iterations(10).callback([&](double) {
    return ++calls < 3;
  }));
  CHECK(relaxed.cancelled);
  CHECK(relaxed.passes == 3);
}
