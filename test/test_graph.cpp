// The neighborhood graph: exact against brute force, symmetric, identical at any thread count, its
// components, its default radius, and its errors.
#include "support.h"

#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/search/Point_tree.h>

#include <CGAL/compute_average_spacing.h>
#include <CGAL/IO/read_points.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <numeric>
#include <set>

using dirfield::Neighborhood_graph;
namespace params = dirfield::parameters;

namespace {

/// Every pair within h, found by a sweep along x (every pair closer than h in x is tested).
std::vector<std::set<std::size_t>> brute_force_radius(const std::vector<test::Point>& points, double h) {
  std::vector<std::size_t> by_x(points.size());
  std::iota(by_x.begin(), by_x.end(), std::size_t(0));
  std::sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) { return points[a].x() < points[b].x(); });
  std::vector<std::set<std::size_t>> sets(points.size());
  for (std::size_t a = 0; a != by_x.size(); ++a)
    for (std::size_t b = a + 1; b != by_x.size() && points[by_x[b]].x() - points[by_x[a]].x() <= h; ++b)
      if (CGAL::squared_distance(points[by_x[a]], points[by_x[b]]) <= h * h) {
        sets[by_x[a]].insert(by_x[b]);
        sets[by_x[b]].insert(by_x[a]);
      }
  return sets;
}

/// i's k nearest others, ties broken by index.
std::vector<std::size_t> brute_force_nearest(const std::vector<test::Point>& points, std::size_t i, unsigned k) {
  std::vector<std::pair<double, std::size_t>> all;
  for (std::size_t j = 0; j != points.size(); ++j)
    if (j != i) all.emplace_back(CGAL::squared_distance(points[i], points[j]), j);
  std::sort(all.begin(), all.end());
  std::vector<std::size_t> out;
  for (unsigned r = 0; r != k && r != all.size(); ++r) out.push_back(all[r].second);
  return out;
}

#ifdef CGAL_LINKED_WITH_TBB  // compared across thread counts
bool same_arrays(const Neighborhood_graph& a, const Neighborhood_graph& b) {
  if (a.number_of_vertices() != b.number_of_vertices() || a.number_of_edges() != b.number_of_edges() ||
      a.radius() != b.radius())
    return false;
  for (Neighborhood_graph::Vertex v = 0; v != a.number_of_vertices(); ++v) {
    if (a.input_index(v) != b.input_index(v) || a.point(v) != b.point(v)) return false;
    if (!std::equal(a.neighbors(v).begin(), a.neighbors(v).end(), b.neighbors(v).begin(), b.neighbors(v).end()))
      return false;
  }
  return true;
}
#endif

}  // namespace

TEST_CASE("radius graph: neighbor lists equal a brute-force radius search on 2k random points", "[graph]") {
  const auto points = test::cube_samples(2000, 7);
  for (double h : {0.05, 0.12}) {
    const auto graph = dirfield::build_neighborhood_graph(points, params::neighbor_radius(h).minimum_neighbors(0));
    CHECK(graph.radius() == h);
    CHECK(test::neighbor_sets(graph) == brute_force_radius(points, h));
  }
}

// 30k points are searched in 4 groups of 8 blocks (Neighborhood_graph.h), their lists appended in order.
TEST_CASE("radius graph: on 30k points the lists equal a brute-force search and hold no spare capacity", "[graph]") {
  const auto points = test::cube_samples(30000, 11);
  const auto graph = dirfield::build_neighborhood_graph(points, params::neighbor_radius(0.06).minimum_neighbors(0));
  CHECK(test::neighbor_sets(graph) == brute_force_radius(points, 0.06));
  // Reserved from sampled degrees (the mean plus 3 standard errors): within 5% of the edges. Fewer than
  // 32,768 vertices: every list is in 16 bits (internal/search/Neighbor_lists.h).
  const double n = double(graph.number_of_vertices());
  const double exact = n * (sizeof(test::Point) + sizeof(std::uint32_t)) + 2 * (n + 1) * sizeof(std::uint32_t) +
                       double(graph.number_of_edges()) * sizeof(std::int16_t);
  const double mean_degree = double(graph.number_of_edges()) / n;
  INFO("mean degree " << mean_degree << ", graph " << graph.memory_bytes() << " bytes, exact " << exact);
  CHECK(mean_degree > 15);
  CHECK(double(graph.memory_bytes()) >= exact);
  CHECK(double(graph.memory_bytes()) <= exact + 0.05 * double(graph.number_of_edges()) * sizeof(std::int16_t));
}

// Lists are kept as 16-bit differences from their vertex where every neighbor is within 32,767 of it, and as
// 32-bit vertices otherwise; both must read back exactly, also when blocks of lists are appended.
TEST_CASE("graph: neighbor lists read back exactly in 16 and 32 bits", "[graph]") {
  using Lists = dirfield::internal::Neighbor_lists;
  const std::uint32_t n = 70000;
  std::vector<std::vector<std::uint32_t>> given(n);
  given[0] = {1, 32767};             // the largest difference in 16 bits
  given[1] = {0, 32769};             // one more: 32 bits
  given[40000] = {7232, 40001, 69999};  // -32,768: 32 bits
  given[40001] = {7234, 40000};      // -32,767: 16 bits
  given[69999] = {40000};
  for (std::uint32_t v = 100; v != 30000; ++v) given[v] = {v - 1, v + 1, v + 30000};
  Lists whole;
  for (const auto& list : given) whole.append(list.begin(), list.end());
  Lists first(0), second(40000), joined;
  for (std::uint32_t v = 0; v != 40000; ++v) first.append(given[v].begin(), given[v].end());
  for (std::uint32_t v = 40000; v != n; ++v) second.append(given[v].begin(), given[v].end());
  joined.append(first);
  joined.append(second);
  std::size_t edges = 0;
  for (const Lists* lists : {&whole, &joined}) {
    REQUIRE(lists->vertices() == n);
    edges = 0;
    for (std::uint32_t v = 0; v != n; ++v) {
      const auto range = lists->neighbors(v);
      CHECK(lists->first_edge(v) == edges);
      CHECK(lists->degree(v) == given[v].size());
      CHECK(std::vector<std::uint32_t>(range.begin(), range.end()) == given[v]);
      for (std::size_t i = 0; i != range.size(); ++i) CHECK(range[i] == given[v][i]);
      edges += given[v].size();
    }
    CHECK(lists->edges() == edges);
  }
  // Two of the lists are wide (vertices 1 and 40000, 5 neighbors), every other one narrow.
  Lists exact;
  exact.reserve(n, edges - 5);
  for (const auto& list : given) exact.append(list.begin(), list.end());
  exact.shrink_to_fit();
  CHECK(exact.memory_bytes() == 2 * (n + 1) * sizeof(std::uint32_t) + (edges - 5) * 2 + 5 * 4);
  CHECK_THROWS_AS(Lists(5).append(Lists(0)), dirfield::Invalid_input);

  // A graph large enough for wide lists reads the same back through the CSR constructor.
  const auto samples = test::sphere_samples(100000, 12);
  std::vector<test::Point> points;
  for (const auto& s : samples) points.push_back(s.first);
  const auto graph = dirfield::build_neighborhood_graph(points, params::minimum_neighbors(0));
  dirfield::internal::Index_array offsets(1, 0), targets, order;
  dirfield::internal::Point_array copy(graph.points());
  std::size_t wide = 0;
  for (Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    order.push_back(std::uint32_t(graph.input_index(v)));
    for (const auto w : graph.neighbors(v)) {
      targets.push_back(w);
      wide += std::abs(std::int64_t(w) - std::int64_t(v)) > 32767;
    }
    offsets.push_back(std::uint32_t(targets.size()));
  }
  INFO("edges " << targets.size() << ", of which " << wide << " more than 32,767 vertices apart");
  CHECK(wide > 0);
  CHECK(test::neighbor_sets(graph) == brute_force_radius(points, graph.radius()));
  const Neighborhood_graph again(std::move(copy), std::move(order), offsets, targets, graph.radius());
  CHECK(test::neighbor_sets(again) == test::neighbor_sets(graph));
  // About 2 bytes per neighbor (4 before the lists were encoded), and 36 per point.
  const double bytes_per_edge = (double(again.memory_bytes()) - 36. * double(points.size())) / double(targets.size());
  INFO(again.memory_bytes() << " bytes");
  CHECK(bytes_per_edge < 2.2);
}

// The search bins points in cubes of side h (internal/search/Cell_grid.h), or takes the kd-tree where the extent
// spans more than 2^20 of them; both must give the exact lists, on a cube's faces too.
TEST_CASE("radius graph: exact on a lattice at spacing h, on a plane, and with a radius tiny against the extent", "[graph]") {
  std::vector<test::Point> lattice;  // distances of exactly h, and points on the cubes' faces
  for (int i = 0; i != 12; ++i)
    for (int j = 0; j != 12; ++j)
      for (int k = 0; k != 12; ++k) lattice.emplace_back(0.25 * i, 0.25 * j, 0.25 * k);
  const auto on_lattice = dirfield::build_neighborhood_graph(lattice, params::neighbor_radius(0.25).minimum_neighbors(0));
  CHECK(test::neighbor_sets(on_lattice) == brute_force_radius(lattice, 0.25));
  CHECK(on_lattice.number_of_edges() == 6 * 12 * 12 * 11);  // each of 3 axes: 12 x 12 lines of 11 edges, both ways

  std::vector<test::Point> plane, far_apart;
  for (const auto& p : test::cube_samples(3000, 12)) {
    plane.emplace_back(p.x(), p.y(), 0.5);
    far_apart.push_back(p);
    far_apart.emplace_back(p.x() + 3e6, p.y(), p.z());  // 6e7 radii away: the kd-tree's search
  }
  CHECK(test::neighbor_sets(dirfield::build_neighborhood_graph(plane, params::neighbor_radius(0.04).minimum_neighbors(0))) ==
        brute_force_radius(plane, 0.04));
  CHECK(test::neighbor_sets(dirfield::build_neighborhood_graph(far_apart, params::neighbor_radius(0.05).minimum_neighbors(0))) ==
        brute_force_radius(far_apart, 0.05));
}

TEST_CASE("radius graph: sparse points are joined to their nearest neighbors, both ways", "[graph]") {
  // With h = 0.05 most of the 2k points have fewer than 6 neighbors within h.
  const auto points = test::cube_samples(2000, 8);
  const double h = 0.05;
  const unsigned m = 6;
  const auto graph = dirfield::build_neighborhood_graph(points, params::neighbor_radius(h).minimum_neighbors(m));
  auto expected = brute_force_radius(points, h);
  const auto within_h = expected;
  for (std::size_t i = 0; i != points.size(); ++i)
    if (within_h[i].size() < m)
      for (std::size_t j : brute_force_nearest(points, i, m)) {
        expected[i].insert(j);
        expected[j].insert(i);
      }
  CHECK(test::neighbor_sets(graph) == expected);
  for (Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v) CHECK(graph.degree(v) >= m);
}

TEST_CASE("k-nearest graph: the symmetric union of brute-force k nearest neighbors", "[graph]") {
  const auto points = test::cube_samples(2000, 9);
  const unsigned k = 10;
  const auto graph = dirfield::build_neighborhood_graph(points, params::neighbor_count(k));
  std::vector<std::set<std::size_t>> expected(points.size());
  double longest = 0;
  for (std::size_t i = 0; i != points.size(); ++i)
    for (std::size_t j : brute_force_nearest(points, i, k)) {
      expected[i].insert(j);
      expected[j].insert(i);
      longest = std::max(longest, std::sqrt(CGAL::squared_distance(points[i], points[j])));
    }
  CHECK(test::neighbor_sets(graph) == expected);
  CHECK(graph.radius() == Approx(longest).epsilon(1e-12));
}

// Points that coincide: 20,000 copies of one point (as scanners write invalid returns at (0, 0, 0)) made
// CGAL's kd-tree peel them off one at a time and overflow the stack; the tree now holds a few of each
// position and reports the rest with them. Against brute force: the nearest (their squared distances, and
// that all copies come first at the copies' point), counts and points in balls.
TEST_CASE("kd-tree: 20,000 copies of one point answer as if all were in the tree", "[graph]") {
  auto points = test::cube_samples(2000, 17);
  const test::Point spot(0.5, 0.5, 0.5);
  points.insert(points.end(), 20000, spot);
  dirfield::internal::Point_array work;
  for (const auto& p : points) work.push_back(dirfield::internal::Point(p.x(), p.y(), p.z()));
  const dirfield::internal::Point_tree tree(work, CGAL::Parallel_if_available_tag());
  std::size_t bad = 0;
  std::vector<std::pair<std::uint32_t, double>> found;
  for (const unsigned k : {10u, 20030u}) {
    found.clear();
    tree.nearest(work.back(), k, found);
    REQUIRE(found.size() == k);
    std::set<std::uint32_t> distinct;
    for (std::size_t r = 0; r != found.size(); ++r) {
      distinct.insert(found[r].first);
      bad += r < 20000 && (found[r].second != 0 || found[r].first < 2000);
    }
    bad += distinct.size() != k;
    // Beyond the copies, the nearest others by brute force.
    std::vector<double> others;
    for (std::size_t j = 0; j != 2000; ++j) others.push_back(CGAL::squared_distance(points[j], spot));
    std::sort(others.begin(), others.end());
    for (std::size_t r = 20000; r < found.size(); ++r) bad += found[r].second != Approx(others[r - 20000]);
  }
  for (std::size_t i = 0; i < 2000; i += 97) {
    const auto nearest = brute_force_nearest(points, i, 5);  // not i itself: the tree reports it first
    found.clear();
    tree.nearest(work[i], 6, found);
    REQUIRE(found.size() == 6);
    for (std::size_t r = 0; r != 5; ++r)
      bad += found[r + 1].second != Approx(CGAL::squared_distance(points[i], points[nearest[r]]));
  }
  for (const double radius : {0.01, 0.1}) {
    std::vector<std::uint32_t> in_ball;
    tree.points_in_ball(work.back(), radius, in_ball);
    std::set<std::uint32_t> expected, got(in_ball.begin(), in_ball.end());
    for (std::uint32_t j = 0; j != points.size(); ++j)
      if (CGAL::squared_distance(points[j], spot) <= radius * radius) expected.insert(j);
    bad += got != expected || in_ball.size() != expected.size() || tree.count_in_ball(work.back(), radius) != expected.size();
  }
  CHECK(bad == 0);
}

TEST_CASE("graph: symmetric, sorted, no self loops, edge lengths within the radius", "[graph]") {
  const auto samples = test::sphere_samples(5000, 3);
  std::vector<test::Point> points;
  for (const auto& s : samples) points.push_back(s.first);
  const auto graph = dirfield::build_neighborhood_graph(points, params::minimum_neighbors(0));
  for (Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    const auto list = graph.neighbors(v);
    CHECK(std::is_sorted(list.begin(), list.end()));
    CHECK(std::adjacent_find(list.begin(), list.end()) == list.end());
    for (auto w : list) {
      CHECK(w != v);
      CHECK(graph.edge_length(v, w) <= graph.radius());
      const auto back = graph.neighbors(w);
      CHECK(std::binary_search(back.begin(), back.end(), v));
    }
  }
}

TEST_CASE("graph: the same arrays at 1 and 2 threads, and sequentially", "[graph][determinism]") {
  const auto samples = test::sphere_samples(60000, 4);
  std::vector<test::Point> points;
  for (const auto& s : samples) points.push_back(s.first);
  const auto sequential = dirfield::build_neighborhood_graph<CGAL::Sequential_tag>(points);
  const auto knn_sequential = dirfield::build_neighborhood_graph<CGAL::Sequential_tag>(points, params::neighbor_count(8));
#ifdef CGAL_LINKED_WITH_TBB
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    INFO("threads: " << threads);
    CHECK(same_arrays(dirfield::build_neighborhood_graph<CGAL::Parallel_tag>(points), sequential));
    CHECK(same_arrays(dirfield::build_neighborhood_graph<CGAL::Parallel_tag>(points, params::neighbor_count(8)),
                      knn_sequential));
  }
#else
  WARN("built without TBB: only the sequential graph was built");
#endif
}

TEST_CASE("graph: the default radius is 4 times CGAL's average spacing", "[graph]") {
  // Up to 20k points the spacing is CGAL's, exactly; the bunny (37,706 points) is estimated from 20k queries.
  const auto samples = test::sphere_samples(15000, 5);
  std::vector<test::Point> points;
  for (const auto& s : samples) points.push_back(s.first);
  const double cgal = CGAL::compute_average_spacing<CGAL::Sequential_tag>(points, 6);
  CHECK(dirfield::build_neighborhood_graph(points).radius() == Approx(4 * cgal).epsilon(1e-12));
  CHECK(dirfield::build_neighborhood_graph(points, params::spacing_factor(2)).radius() ==
        Approx(2 * cgal).epsilon(1e-12));
  const std::vector<test::Point> far_points{test::Point(40, 0, 0), test::Point(0, -25, 3), test::Point(0, -25, 3.5)};
  std::vector<test::Point> strays = points;
  strays.insert(strays.end(), far_points.begin(), far_points.end());
  const double strays_cgal = CGAL::compute_average_spacing<CGAL::Sequential_tag>(strays, 6);
  CHECK(strays_cgal > 1.001 * cgal);
  CHECK(dirfield::build_neighborhood_graph(strays).radius() == Approx(4 * strays_cgal).epsilon(1e-12));
  {
    // From 100,000 points on, the spacing's 7 nearest are found in the radius search's cubes, ring by ring
    // (at 1 spacing they lie a few cubes out; at a quarter, and around stray points, beyond the 3 rings
    // searched, so the kd-tree is asked): the same spacing as the kd-tree's, to the last bit, on the same
    // 20,000 queries.
    std::vector<test::Point> many;
    for (const auto& s : test::sphere_samples(120000, 6)) many.push_back(s.first);
    many.insert(many.end(), far_points.begin(), far_points.end());
    for (const double factor : {4., 1., 0.25}) {
      const auto graph = dirfield::build_neighborhood_graph(many, params::spacing_factor(factor));
      const dirfield::internal::Point_tree tree(graph.points(), CGAL::Sequential_tag());
      CHECK(graph.radius() == factor * dirfield::internal::average_spacing<CGAL::Sequential_tag>(graph.points(), tree));
    }
  }

  DIRFIELD_REQUIRE_DATA("meshes/bunny00.off");
  std::vector<test::Point> bunny;
  REQUIRE(CGAL::IO::read_points(dirfield_data::file("meshes/bunny00.off"), std::back_inserter(bunny)));
  const double bunny_cgal = CGAL::compute_average_spacing<CGAL::Sequential_tag>(bunny, 6);
  const auto graph = dirfield::build_neighborhood_graph(bunny);
  CHECK(graph.radius() == Approx(4 * bunny_cgal).epsilon(0.01));
  // The bunny's vertices include stray points far from the rest: they are joined to their nearest neighbors.
  CHECK(graph.connected_components().count() == 1);
  CHECK(dirfield::build_neighborhood_graph(bunny, params::minimum_neighbors(0)).connected_components().count() > 1);
}

TEST_CASE("graph: connected components of two far spheres and a stray point", "[graph]") {
  std::vector<test::Point> points;
  for (const auto& s : test::sphere_samples(3000, 1)) points.push_back(s.first);
  for (const auto& s : test::sphere_samples(2000, 2, 1, test::Point(10, 0, 0))) points.push_back(s.first);
  points.emplace_back(0, 0, 5);  // nearer the first sphere (4) than the second (10.2)
  const auto graph = dirfield::build_neighborhood_graph(points, params::minimum_neighbors(0));
  const auto components = graph.connected_components();
  REQUIRE(components.count() == 3);
  std::vector<std::size_t> sizes = components.size;
  std::sort(sizes.begin(), sizes.end());
  CHECK(sizes == std::vector<std::size_t>{1, 2000, 3000});
  // Components agree with the geometry: same component iff same sphere.
  const auto vertex = graph.vertex_of_input();
  for (std::size_t i = 0; i < points.size(); i += 97)
    CHECK((components.component_of[vertex[i]] == components.component_of[vertex[0]]) == (i < 3000));
  // With the default minimum degree the stray point joins the nearest sphere.
  CHECK(dirfield::build_neighborhood_graph(points).connected_components().count() == 2);
}

TEST_CASE("graph: bad input gets a clear error", "[graph][errors]") {
  using Catch::Matchers::Contains;
  std::vector<test::Point> empty;
  CHECK_THROWS_WITH(dirfield::build_neighborhood_graph(empty), Contains("empty"));
  auto points = test::cube_samples(100, 1);
  points[42] = test::Point(0, std::nan(""), 0);
  CHECK_THROWS_AS(dirfield::build_neighborhood_graph(points), dirfield::Invalid_input);
  CHECK_THROWS_WITH(dirfield::build_neighborhood_graph(points), Contains("point 42") && Contains("non-finite"));
  points[42] = test::Point(0, std::numeric_limits<double>::infinity(), 0);
  CHECK_THROWS_WITH(dirfield::build_neighborhood_graph(points), Contains("point 42"));
  points[42] = test::Point(0.5, 0.5, 0.5);
  CHECK_THROWS_WITH(dirfield::build_neighborhood_graph(points, params::neighbor_radius(0.)), Contains("positive"));
  CHECK_THROWS_WITH(dirfield::build_neighborhood_graph(points, params::neighbor_radius(-1.)), Contains("positive"));
  CHECK_THROWS_WITH(dirfield::build_neighborhood_graph(points, params::spacing_factor(std::nan(""))),
                    Contains("spacing_factor"));
  CHECK_THROWS_WITH(dirfield::build_neighborhood_graph(points, params::neighbor_count(0)), Contains("neighbor_count"));
  const std::vector<test::Point> one = {test::Point(1, 2, 3)};
  CHECK_THROWS_WITH(dirfield::build_neighborhood_graph(one), Contains("one point"));
  CHECK(dirfield::build_neighborhood_graph(one, params::neighbor_radius(1.)).number_of_edges() == 0);
  const std::vector<test::Point> same(50, test::Point(1, 2, 3));
  CHECK_THROWS_WITH(dirfield::build_neighborhood_graph(same), Contains("coincide"));
}

TEST_CASE("graph: a radius that would not fit in memory is refused at once", "[graph][errors]") {
  const auto points = test::cube_samples(100000, 2);
  // All 10^10 pairs: about 20 GB of neighbor lists.
  CHECK_THROWS_AS(dirfield::build_neighborhood_graph(points, params::neighbor_radius(10.)), dirfield::Resource_error);
  CHECK_THROWS_WITH(dirfield::build_neighborhood_graph(points, params::neighbor_radius(10.)),
                    Catch::Matchers::Contains("smaller radius"));
  CHECK_THROWS_AS(dirfield::build_neighborhood_graph(points, params::neighbor_radius(0.2).maximum_graph_bytes(1e6)),
                  dirfield::Resource_error);
  // A k-nearest graph too: 100,000 points with 100,000 neighbors each are refused before any search.
  CHECK_THROWS_AS(dirfield::build_neighborhood_graph(points, params::neighbor_count(100000u)), dirfield::Resource_error);
  CHECK_THROWS_AS(dirfield::build_neighborhood_graph(points, params::neighbor_count(16u).maximum_graph_bytes(1e6)),
                  dirfield::Resource_error);
}
