// Texture synthesis: stripes follow the field on a plane and on the sphere, colors come from the exemplar,
// the same seed gives the same texture at any thread count, the accelerated search matches as well as the
// exhaustive one on the bunny, exemplar files, and bad input.
#include "field_support.h"

#include <dirfield/IO/read_exemplar.h>
#include <dirfield/internal/texture/similarity_sets.h>
#include <dirfield/compute_direction_field.h>
#include <dirfield/synthesize_texture.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <fstream>
#include <random>
#include <set>

namespace params = dirfield::parameters;
using dirfield::Texture_search;
using Vertex = dirfield::Neighborhood_graph::Vertex;

namespace {

/// Horizontal stripes, `period` rows (dark half, light half), as a width x height exemplar.
dirfield::IO::Image stripes(int width, int height, int period) {
  dirfield::IO::Image image(width, height);
  for (int y = 0; y != height; ++y)
    for (int x = 0; x != width; ++x) {
      const bool dark = (y / (period / 2)) % 2 == 1;
      const std::array<std::uint8_t, 3> c = dark ? std::array<std::uint8_t, 3>{40, 60, 30} : std::array<std::uint8_t, 3>{220, 200, 90};
      std::copy(c.begin(), c.end(), image.pixel(x, y));
    }
  return image;
}

/// A smooth, varied exemplar: overlapping color waves.
dirfield::IO::Image waves(int width, int height) {
  dirfield::IO::Image image(width, height);
  for (int y = 0; y != height; ++y)
    for (int x = 0; x != width; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      p[0] = std::uint8_t(127 + 120 * std::sin(2 * M_PI * x / width * 2));
      p[1] = std::uint8_t(127 + 120 * std::sin(2 * M_PI * (x + y) / width * 3));
      p[2] = std::uint8_t(127 + 120 * std::cos(2 * M_PI * y / height * 2));
    }
  return image;
}

/// n uniform random points on the unit square of the plane z = 0 (seeded).
std::vector<test::Point> plane_samples(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<test::Point> out(n);
  for (auto& p : out) p = test::Point(u(rng), u(rng), 0);
  return out;
}

double luminance(const std::array<std::uint8_t, 3>& c) { return 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]; }

/// The color autocorrelation at an offset: the Pearson correlation of the luminance of each vertex v that
/// `step(v)` accepts with that of the sample nearest to step(v)'s point (if within half a texel).
template <class Step>
double autocorrelation(const dirfield::Neighborhood_graph& graph, const dirfield::Texture_result& texture, const Step& step) {
  const dirfield::internal::Point_tree tree(graph.points(), CGAL::Sequential_tag());
  std::vector<std::pair<std::uint32_t, double>> found;
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, m = 0;
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    test::Point q;
    if (!step(v, q)) continue;
    found.clear();
    tree.nearest(q, 1, found);
    if (found.empty() || std::sqrt(found.front().second) > 0.5 * texture.texel_spacing) continue;
    const double a = luminance(texture.color[v]), b = luminance(texture.color[found.front().first]);
    sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b, m += 1;
  }
  REQUIRE(m > 1000);
  const double covariance = sab / m - sa / m * sb / m;
  return covariance / std::sqrt((saa / m - sa * sa / m / m) * (sbb / m - sb * sb / m / m));
}

bool in_exemplar(const dirfield::IO::Image& exemplar, const std::vector<std::array<std::uint8_t, 3>>& colors) {
  std::set<std::array<std::uint8_t, 3>> palette;
  for (int y = 0; y != exemplar.height; ++y)
    for (int x = 0; x != exemplar.width; ++x) {
      const std::uint8_t* p = exemplar.pixel(x, y);
      palette.insert({p[0], p[1], p[2]});
    }
  return std::all_of(colors.begin(), colors.end(), [&](const auto& c) { return palette.count(c) == 1; });
}

/// A plane's graph with a constant field at angle phi to +x, of symmetry N.
struct Plane {
  dirfield::Neighborhood_graph graph;
  dirfield::Direction_field field;
  test::Vector along, across;
  Plane(std::size_t n, double phi, int symmetry) : along(std::cos(phi), std::sin(phi), 0), across(-std::sin(phi), std::cos(phi), 0) {
    const auto points = plane_samples(n, 5);
    graph = dirfield::build_neighborhood_graph(points, params::default_values());
    field = dirfield::Direction_field(dirfield::internal::Vector_array(n, dirfield::internal::Vector(0, 0, 1)), symmetry);
    for (Vertex v = 0; v != n; ++v) field.set_direction(v, along);
  }
  /// The autocorrelation at `distance` along u, for vertices 0.15 or more from the square's edges.
  double correlation(const dirfield::Texture_result& texture, const test::Vector& u, double distance) const {
    return autocorrelation(graph, texture, [&](Vertex v, test::Point& q) {
      const auto& p = graph.point(v);
      q = p + u * distance;
      return p.x() > 0.15 && p.x() < 0.85 && p.y() > 0.15 && p.y() < 0.85;
    });
  }
};

/// The unit sphere, 40k samples, and its meridian field (south) or parallel one (east).
struct Texture_sphere {
  dirfield::Neighborhood_graph graph = dirfield::build_neighborhood_graph(test::sphere_samples(40000, 3), params::point_map(test::pm));
  dirfield::Direction_field field(bool along_parallels = false) const {
    dirfield::internal::Vector_array normals;
    for (Vertex v = 0; v != graph.number_of_vertices(); ++v) normals.push_back(graph.point(v) - CGAL::ORIGIN);
    dirfield::Direction_field out(normals, 1);
    for (Vertex v = 0; v != graph.number_of_vertices(); ++v)
      out.set_direction(v, along_parallels ? CGAL::cross_product(test::Vector(0, 0, 1), normals[v]) : test::Vector(0, 0, -1));
    return out;
  }
};

/// The share of the luminance gradient's energy that points east-west, over the vertices within `latitude`
/// of the equator (each one's gradient fitted by least squares to its graph neighbors): 1 where every
/// stripe's edge runs along a meridian, 0 where they all run along the parallels. It sees the stripes'
/// direction alone, not their width.
double meridian_alignment(const dirfield::Neighborhood_graph& graph, const dirfield::Texture_result& texture, double latitude) {
  double east_energy = 0, energy = 0;
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    const test::Vector p = graph.point(v) - CGAL::ORIGIN;
    if (std::abs(p.z()) > std::sin(latitude)) continue;
    const test::Vector to_east = CGAL::cross_product(test::Vector(0, 0, 1), p);
    const test::Vector east = to_east / std::sqrt(to_east.squared_length()), south = CGAL::cross_product(east, p);
    double xx = 0, xy = 0, yy = 0, xl = 0, yl = 0;  // normal equations of l = g . (x, y)
    for (const Vertex w : graph.neighbors(v)) {
      const test::Vector o = graph.point(w) - graph.point(v);
      const double x = o * east, y = o * south, l = luminance(texture.color[w]) - luminance(texture.color[v]);
      xx += x * x, xy += x * y, yy += y * y, xl += x * l, yl += y * l;
    }
    const double det = xx * yy - xy * xy;
    if (!(det > 0)) continue;
    const double g_east = (yy * xl - xy * yl) / det, g_south = (xx * yl - xy * xl) / det;
    east_energy += g_east * g_east, energy += g_east * g_east + g_south * g_south;
  }
  REQUIRE(energy > 0);
  return east_energy / energy;
}

}  // namespace

// The measure: the Pearson correlation of the luminance at pairs of samples a given offset apart. Stripes
// 8 texels wide (4 dark, 4 light) along the field make it +1 along the field at any distance and -1 across
// at half a period; noise makes it 0. Thresholds: at least 0.7 along at one period, at most -0.5 across
// at half a period.
TEST_CASE("texture: on a plane, stripes follow a constant field", "[texture]") {
  const Plane plane(20000, 0.5, 1);
  const auto exemplar = stripes(32, 32, 8);
  for (const auto search : {Texture_search::accelerated, Texture_search::exhaustive}) {
    const auto texture = dirfield::synthesize_texture(plane.graph, plane.field, exemplar, params::texture_search(search));
    const double period = 8 * texture.texel_spacing;
    const double along = plane.correlation(texture, plane.along, period), across = plane.correlation(texture, plane.across, period / 2);
    WARN((search == Texture_search::exhaustive ? "exhaustive" : "accelerated") << " search, 20k plane samples, stripes of 8 texels: "
         << "autocorrelation " << along << " along the field at one period, " << across << " across at half a period, "
         << plane.correlation(texture, plane.across, period) << " across at one period");
    CHECK(along >= 0.7);
    // The paper's search draws among the many windows that fit a two-color neighborhood equally well, and
    // the stripes' phase wanders: they follow the field but vary in width. The default search keeps them.
    if (search == Texture_search::accelerated) CHECK(across <= -0.5);
    CHECK(texture.random_choices == 1);  // the seed alone
    CHECK(in_exemplar(exemplar, texture.color));
  }
}

TEST_CASE("texture: texture_direction turns the stripes to another of the field's directions", "[texture]") {
  const Plane plane(20000, 0.5, 4);
  const auto exemplar = stripes(32, 32, 8);
  const auto texture = dirfield::synthesize_texture(plane.graph, plane.field, exemplar, params::texture_direction(1));
  const double period = 8 * texture.texel_spacing;
  // The cross field's second direction is across: the stripes now run that way.
  CHECK(plane.correlation(texture, plane.across, period) >= 0.7);
  CHECK(plane.correlation(texture, plane.along, period / 2) <= -0.5);
  CHECK_THROWS_AS(dirfield::synthesize_texture(plane.graph, plane.field, exemplar, params::texture_direction(4)), dirfield::Invalid_input);
}

TEST_CASE("texture: on the sphere, stripes follow the meridians", "[texture][sphere]") {
  const Texture_sphere sphere;
  const auto& graph = sphere.graph;
  const auto texture = dirfield::synthesize_texture(graph, sphere.field(), stripes(32, 32, 8), params::default_values());
  const double period = 8 * texture.texel_spacing;
  // From each vertex within `latitude` of the equator, along its meridian or its parallel, on the sphere.
  // Meridians converge: stripes of constant width must end on the way to the poles, and where they do the
  // correlation along them falls; within 20 degrees of the equator they narrow by at most 6%.
  const auto move = [&](bool along_meridian, double distance, double latitude = 20 * M_PI / 180) {
    return [&graph, along_meridian, distance, latitude](Vertex v, test::Point& q) {
      const test::Vector p = graph.point(v) - CGAL::ORIGIN;
      if (std::abs(p.z()) > std::sin(latitude)) return false;
      const test::Vector east = CGAL::cross_product(test::Vector(0, 0, 1), p), south = CGAL::cross_product(east, p);
      const test::Vector u = (along_meridian ? south : east) / std::sqrt((along_meridian ? south : east).squared_length());
      q = CGAL::ORIGIN + p * std::cos(distance) + u * std::sin(distance);
      return true;
    };
  };
  const double along = autocorrelation(graph, texture, move(true, period)), across = autocorrelation(graph, texture, move(false, period / 2));
  WARN("sphere, 40k samples, meridian field, stripes of 8 texels (" << texture.texel_spacing << "): autocorrelation " << along
       << " along the meridians at one period, " << across << " along the parallels at half a period, within 20 degrees "
       << "of the equator; within 45: " << autocorrelation(graph, texture, move(true, period, M_PI / 4)) << " and "
       << autocorrelation(graph, texture, move(false, period / 2, M_PI / 4)));
  // The plane's thresholds, except along the meridians: 0.5, not 0.7. The meridians part from the poles,
  // and the stripes widen between them more than new ones split off, so a stripe's edge slants against
  // its meridian (measured: 0.62 within 20 degrees of the equator, 0.58 within 45).
  // Where the synthesis starts matters: seed 0's patch lies near the equator (z = 0.10), where the stripes
  // keep their width. From near a pole they widen all the way to the equator: seeds 1, 3, 4 and 5 (patches
  // at z = 0.74 to 0.97) measured 0.92 to 0.97 along and +0.16 to +0.65 across (seed 2, z = 0.22: 0.64 and
  // -0.42): the stripes still follow the meridians (the next test), but not at their width. A known limit
  // of growing the texture from one seed (doc/design.md, "Texture synthesis").
  CHECK(along >= 0.5);
  CHECK(across <= -0.5);
}

// The direction alone, from any start: the share of the color gradient's energy that points east-west
// (`meridian_alignment`: 1 for stripes along the meridians, 0 along the parallels) within 70 degrees of
// the equator (nearer the poles the stripes must end), at seeds 0 to 5, with the parallel field as the
// control. Thresholds: at least 0.85 (measured: 0.93 to 0.96), and with the parallel field at most 0.15
// (measured: 0.04).
TEST_CASE("texture: on the sphere, stripes follow the meridians from any start", "[texture][sphere][slow]") {
  const double latitude = 70 * M_PI / 180;
  const auto exemplar = stripes(32, 32, 8);
  const Texture_sphere sphere;
  const auto meridians = sphere.field();
  for (unsigned seed = 0; seed != 6; ++seed) {
    const auto texture = dirfield::synthesize_texture(sphere.graph, meridians, exemplar, params::random_seed(seed));
    const double alignment = meridian_alignment(sphere.graph, texture, latitude);
    WARN("sphere, meridian field, seed " << seed << ": " << alignment << " of the color gradient's energy east-west");
    CHECK(alignment >= 0.85);
  }
  const auto texture = dirfield::synthesize_texture(sphere.graph, sphere.field(true), exemplar, params::default_values());
  const double alignment = meridian_alignment(sphere.graph, texture, latitude);
  WARN("sphere, parallel field: " << alignment << " of the color gradient's energy east-west");
  CHECK(alignment <= 0.15);
}

TEST_CASE("texture: colors come from the exemplar, and a seed gives the same texture at 1 and 2 threads", "[texture]") {
  auto samples = test::sphere_samples(8000, 9);
  const auto result = dirfield::compute_direction_field(
      samples, params::point_map(test::pm).normal_map(test::nm).discontinuities(test::poles(0.2)).guidance(dirfield::Guidance::harmonic));
  const auto exemplar = waves(40, 36);
  for (const auto search : {Texture_search::accelerated, Texture_search::exhaustive}) {
    std::vector<std::vector<std::array<std::uint8_t, 3>>> colors;
    for (const int threads : {1, 2}) {
#ifdef CGAL_LINKED_WITH_TBB
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
#else
      (void)threads;  // sequential either way
#endif
      const auto texture = dirfield::synthesize_texture(result.graph, result.field, exemplar, params::texture_search(search).random_seed(11));
      CHECK(in_exemplar(exemplar, texture.color));
      CHECK(texture.color.size() == samples.size());
      for (float e : texture.matching_error) REQUIRE(std::isfinite(e));
      colors.push_back(texture.color);
    }
    CHECK(colors[0] == colors[1]);
    const auto other = dirfield::synthesize_texture(result.graph, result.field, exemplar, params::texture_search(search).random_seed(12));
    CHECK(other.color != colors[0]);
  }
}

// The two window errors: the k-coherence candidates' (8-bit, exact, Packed_grid) and the exhaustive sweep's
// (float) agree at every window, for grids of 3 x 3 to 31 x 31 with any cells empty, on an exemplar whose
// size is no multiple of anything and whose windows wrap around its edges (the sanitizers' CI run reads
// the last window's last chunk, which runs past the exemplar's last row).
TEST_CASE("texture: the packed window error equals the exhaustive sweep's", "[texture]") {
  dirfield::IO::Image image;
  image.width = 37, image.height = 23;
  std::mt19937 random(5);
  for (int k = 0; k != 37 * 23 * 3; ++k) image.rgb.push_back(std::uint8_t(random() % 256));
  for (const int size : {3, 7, 9, 31}) {
    const dirfield::internal::Exemplar_torus exemplar(image, size / 2);
    for (const double share : {1., 0.6, 0.1}) {  // of the cells assigned
      std::vector<std::uint32_t> pixel_of(std::size_t(size * size));
      std::vector<dirfield::internal::Grid_cell> cells;
      for (int c = 0; c != size * size; ++c) {
        const bool assigned = c != size * size / 2 && double(random() % 1000) < share * 1000;
        pixel_of[std::size_t(c)] = assigned ? std::uint32_t(random() % exemplar.pixels()) : dirfield::internal::Exemplar_torus::no_pixel;
        if (assigned) cells.push_back({exemplar.color(pixel_of[std::size_t(c)]), exemplar.cell_offset(c % size - size / 2, c / size - size / 2)});
      }
      if (cells.empty()) continue;
      dirfield::internal::Packed_grid packed;
      exemplar.pack(size, [&](int c) { return pixel_of[std::size_t(c)]; }, packed);
      CHECK(packed.cells == cells.size());
      std::vector<float> sweep;
      exemplar.all_window_errors<CGAL::Sequential_tag>(cells, sweep);
      double worst = 0;
      for (std::uint32_t p = 0; p != exemplar.pixels(); ++p) worst = std::max(worst, std::abs(double(exemplar.window_error(packed, p)) - double(sweep[p])));
      INFO(size << " x " << size << ", " << cells.size() << " cells assigned: largest difference " << worst);
      CHECK(worst < 1e-6);
    }
  }
}

// The search of the whole exemplar (the accelerated search's fallback where no k-coherence candidate fits):
// a grid copied from a window, whole or with half its cells empty, finds that window.
TEST_CASE("texture: a grid cut from the exemplar finds its window in PCA coordinates", "[texture]") {
  const auto image = waves(40, 36);
  const int radius = 3, size = 2 * radius + 1;
  const dirfield::internal::Exemplar_torus exemplar(image, radius);
  const dirfield::internal::Window_pca pca(exemplar, radius, CGAL::Sequential_tag());
  std::size_t whole = 0, half = 0, tried = 0;
  for (std::uint32_t p = 0; p < exemplar.pixels(); p += 7, ++tried) {
    const int x = int(p % 40), y = int(p / 40);
    std::vector<dirfield::internal::Texel> colors(std::size_t(size * size));
    for (int c = 0; c != size * size; ++c) colors[std::size_t(c)] = exemplar.color(exemplar.pixel(x + c % size - radius, y - (c / size - radius)));
    for (const bool causal : {false, true}) {
      // The causal half: the rows before the center's (as a first pass sees them once it has moved on).
      const auto point = pca.project([&](int c) { return c == size * size / 2 || (causal && c / size > radius) ? nullptr : &colors[std::size_t(c)]; });
      std::vector<std::uint32_t> found;
      pca.nearest(point, 1, 0, dirfield::internal::search_approximation, [](std::uint32_t) { return true; }, found);
      REQUIRE(found.size() == 1);
      // The nearest window, or (the center left out, the approximate search) one a pixel away on a smooth exemplar.
      const int dx = std::abs(int(found[0] % 40) - x), dy = std::abs(int(found[0] / 40) - y);
      (causal ? half : whole) += std::min(dx, 40 - dx) <= 1 && std::min(dy, 36 - dy) <= 1;
    }
  }
  WARN("grids cut from a 40 x 36 exemplar, 7 x 7: " << whole << " of " << tried << " found their window (within a pixel), " << half
                                                    << " with half their cells empty");
  CHECK(whole >= tried * 95 / 100);
  CHECK(half >= tried * 80 / 100);
}

// k-coherence similarity sets, from the kd-tree's approximate search (set_approximation): against every
// pair of windows on a real exemplar (wood1.pat, 48 x 48), each pixel's k windows lie about as near as the
// true k nearest (their distance in PCA coordinates, on average), none within a pixel of it, none twice.
TEST_CASE("texture: similarity sets hold windows nearly as close as the nearest", "[texture][data]") {
  DIRFIELD_REQUIRE_DATA("patterns/wood1.pat");
  const auto image = dirfield::IO::crop(dirfield::IO::read_exemplar(dirfield_data::file("patterns/wood1.pat")), 0, 0, 48, 48);
  const int radius = 3;
  const std::size_t k = 4;
  const dirfield::internal::Exemplar_torus exemplar(image, radius);
  const dirfield::internal::Window_pca pca(exemplar, radius, CGAL::Sequential_tag());
  const auto sets = dirfield::internal::similarity_sets<CGAL::Sequential_tag>(exemplar, pca, k);
  const auto distance = [&](std::uint32_t a, std::uint32_t b) {
    double sum = 0;
    for (int d = 0; d != dirfield::internal::reduced_dimension; ++d) {
      const double x = pca.window(a).coordinates[std::size_t(d)] - pca.window(b).coordinates[std::size_t(d)];
      sum += x * x;
    }
    return std::sqrt(sum);
  };
  const auto near = [&](std::uint32_t a, std::uint32_t b) {
    const int dx = std::abs(int(a % 48) - int(b % 48)), dy = std::abs(int(a / 48) - int(b / 48));
    return std::min(dx, 48 - dx) <= 1 && std::min(dy, 48 - dy) <= 1;
  };
  double found = 0, nearest = 0;
  std::size_t bad = 0;
  std::vector<double> all;
  for (std::uint32_t p = 0; p != exemplar.pixels(); ++p) {
    all.clear();
    for (std::uint32_t q = 0; q != exemplar.pixels(); ++q)
      if (!near(p, q)) all.push_back(distance(p, q));
    std::partial_sort(all.begin(), all.begin() + std::ptrdiff_t(k), all.end());
    const std::set<std::uint32_t> distinct(sets.of(p), sets.of(p) + k);
    bad += distinct.size() != k;
    for (std::size_t m = 0; m != k; ++m) {
      nearest += all[m];
      found += distance(p, sets.of(p)[m]);
      bad += near(p, sets.of(p)[m]);
    }
  }
  WARN("similarity sets of wood1.pat 48 x 48, 4 each: mean distance " << found / nearest << " times the true 4 nearest's");
  CHECK(bad == 0);
  CHECK(found <= 1.05 * nearest);
}

// Windows that repeat exactly: 256 x 256 stripes of 8 rows have 8 distinct windows, 8,192 pixels each. The
// kd-tree takes `max_repeats_in_tree` of each (all of them made building it quadratic: seconds at this
// size, hours at the largest exemplar; benchmark/texture --repeats times it), and each pixel's similarity
// set still holds 4 distinct pixels with its own window (the same row of the period), none within a pixel.
TEST_CASE("texture: windows that repeat exactly keep the kd-tree small and the similarity sets exact", "[texture]") {
  const int width = 256, height = 256, period = 8, radius = 3;
  const dirfield::internal::Exemplar_torus exemplar(stripes(width, height, period), radius);
  const dirfield::internal::Window_pca pca(exemplar, radius, CGAL::Parallel_if_available_tag());
  CHECK(pca.tree_size() == std::size_t(period) * dirfield::internal::max_repeats_in_tree);
  const std::size_t k = 4;
  const auto sets = dirfield::internal::similarity_sets<CGAL::Parallel_if_available_tag>(exemplar, pca, k);
  std::size_t bad = 0;
  for (std::uint32_t p = 0; p != exemplar.pixels(); ++p) {
    const std::set<std::uint32_t> distinct(sets.of(p), sets.of(p) + k);
    bad += distinct.size() != k;
    for (std::size_t m = 0; m != k; ++m) {
      const std::uint32_t q = sets.of(p)[m];
      const int dx = std::abs(int(q % width) - int(p % width)), dy = std::abs(int(q / width) - int(p / width));
      bad += (std::min(dx, width - dx) <= 1 && std::min(dy, height - dy) <= 1) || (q / width) % period != (p / width) % period;
    }
  }
  CHECK(bad == 0);
  CHECK(dirfield::internal::typical_match_error(exemplar, radius, sets) == 0);
}

// Matching error: per vertex, the smallest mean squared RGB difference between its whole final grid and any
// window of the exemplar (texture_matching_error), averaged over the vertices. The exemplar is the
// benchmark's (wood1.pat cropped to 64 x 64) and pine.pat (64 x 56), where k-coherence alone came out 36%
// above (the search of the whole exemplar where no candidate fits brought it below). The accelerated search
// with its default refinement passes, and in one pass as the exhaustive search (refinement_passes(0)), the
// configuration benchmark/texture times against it. Times are in the benchmark.
TEST_CASE("texture: on the bunny the accelerated search matches within 15% of the exhaustive one", "[texture][data]") {
  DIRFIELD_REQUIRE_DATA("meshes/bunny00.off");
  DIRFIELD_REQUIRE_DATA("patterns/wood1.pat");
  DIRFIELD_REQUIRE_DATA("patterns/pine.pat");
  auto bunny = test::bunny_with_estimated_normals();
  const auto result = dirfield::compute_direction_field(
      bunny, params::point_map(test::pm).normal_map(test::nm).discontinuities(test::bunny_head_to_feet).guidance(dirfield::Guidance::harmonic));
  // The mean matching error of one synthesis, whose colors must all come from the exemplar.
  const auto mean_error = [&](const dirfield::IO::Image& exemplar, const auto& np, std::size_t* searched = nullptr) {
    const auto texture = dirfield::synthesize_texture(result.graph, result.field, exemplar, np);
    CHECK(in_exemplar(exemplar, texture.color));
    if (searched) *searched = texture.searched;
    const auto matching = dirfield::texture_matching_error(result.graph, result.field, exemplar, texture);
    return std::accumulate(matching.begin(), matching.end(), 0.) / double(matching.size());
  };
  struct Errors {
    double accelerated, one_pass, exhaustive;
    std::size_t searched;  // vertices for which the accelerated search searched the whole exemplar
  };
  const auto errors = [&](const dirfield::IO::Image& exemplar) {
    Errors e{};
    e.accelerated = mean_error(exemplar, params::texture_search(Texture_search::accelerated), &e.searched);
    e.one_pass = mean_error(exemplar, params::texture_search(Texture_search::accelerated).refinement_passes(0));
    e.exhaustive = mean_error(exemplar, params::texture_search(Texture_search::exhaustive));
    return e;
  };
  const Errors wood = errors(dirfield::IO::crop(dirfield::IO::read_exemplar(dirfield_data::file("patterns/wood1.pat")), 0, 0, 64, 64));
  const Errors pine = errors(dirfield::IO::read_exemplar(dirfield_data::file("patterns/pine.pat")));
  WARN("bunny, 7 x 7, mean matching error accelerated / in one pass / exhaustive: wood1.pat 64 x 64 " << wood.accelerated << " / "
       << wood.one_pass << " / " << wood.exhaustive << " (searched at " << wood.searched << " vertices); pine.pat 64 x 56 "
       << pine.accelerated << " / " << pine.one_pass << " / " << pine.exhaustive << " (searched at " << pine.searched << ")");
  for (const Errors& e : {wood, pine}) {
    CHECK(e.accelerated <= 1.15 * e.exhaustive);
    CHECK(e.one_pass <= 1.15 * e.exhaustive);
  }
}

// The grids are built from the neighbors within a reach that holds every cell's closest one nearly always,
// and again from a wider one where it might not (near holes and edges): the same as a search of every point.
TEST_CASE("texture: each grid cell holds its closest flattened neighbor within 2 spacings", "[texture]") {
  using dirfield::internal::Vector;
  std::vector<test::Point> points;
  dirfield::internal::Vector_array normals;
  for (const auto& p : plane_samples(6000, 3)) {
    // Holes: a large one, and small ones (about 3 texels across) where a cell's closest may lie beyond the
    // first reach, on the hole's far side.
    if (CGAL::squared_distance(p, test::Point(0.5, 0.5, 0)) < 0.15 * 0.15) continue;
    const test::Point hole(0.1 + 0.2 * std::floor(p.x() * 5), 0.1 + 0.2 * std::floor(p.y() * 5), 0);
    if (CGAL::squared_distance(p, hole) < 0.035 * 0.035) continue;
    points.push_back(test::Point(p.x(), p.y(), 0.1 * std::sin(6 * p.x())));           // curved along x
    const Vector normal(-0.6 * std::cos(6 * p.x()), 0, 1);
    normals.push_back(normal / std::sqrt(normal.squared_length()));
  }
  const auto graph = dirfield::build_neighborhood_graph(points, params::default_values());
  const dirfield::Direction_field field(normals, 1);
  dirfield::internal::Vector_array axis;
  for (const auto& n : normals) axis.push_back(dirfield::internal::tangent_unit(Vector(1, 0.3 * n.x(), 0.2), n));
  const dirfield::internal::Point_tree tree(graph.points(), CGAL::Sequential_tag());
  const double spacing = 2 * dirfield::internal::average_spacing<CGAL::Sequential_tag>(graph.points(), tree);
  const int size = 7, r = size / 2;
  const auto grids = dirfield::internal::texture_grids<CGAL::Parallel_if_available_tag>(graph, tree, field, axis, size, spacing);
  std::size_t cells = 0, assigned = 0, differ = 0;
  std::vector<std::uint32_t> near;
  for (Vertex v = 0; v < graph.number_of_vertices(); v += 3) {
    const dirfield::internal::Flattening flatten(graph.point(v), normals[v], axis[v], spacing);
    // Every point a cell could take lies within r sqrt(2) + 2 spacings; these are more.
    near.clear();
    tree.points_in_ball(graph.point(v), 2 * (r + 2) * spacing, near);
    std::sort(near.begin(), near.end());
    for (int c = 0; c != size * size; ++c, ++cells) {
      const int i = c % size - r, j = c / size - r;
      double best = 4;
      std::uint32_t who = dirfield::internal::no_cell;
      for (const std::uint32_t q : near) {
        if (i == 0 && j == 0) break;
        dirfield::internal::Planar f;
        if (q == v || normals[q] * normals[v] <= 0 || !flatten(graph.point(q), f)) continue;
        const double d2 = (f.x - i) * (f.x - i) + (f.y - j) * (f.y - j);
        if (d2 < best) best = d2, who = q;
      }
      const std::uint32_t got = grids.of(v)[c];
      assigned += got != dirfield::internal::no_cell;
      if (got == who) continue;
      // The grids flatten in float: a different choice only where the two are as close to the cell.
      dirfield::internal::Planar f;
      const bool tie = got != dirfield::internal::no_cell && who != dirfield::internal::no_cell && flatten(graph.point(got), f) &&
                       std::abs((f.x - i) * (f.x - i) + (f.y - j) * (f.y - j) - best) < 1e-5;
      differ += !tie;
    }
  }
  WARN("grids of a third of " << graph.number_of_vertices() << " points around holes, 7 x 7: " << assigned << " of " << cells
                              << " cells assigned, " << differ << " differ from a search of every point within reach");
  CHECK(differ == 0);
  CHECK(assigned > cells * 8 / 10);
}

// The first pass runs by levels (internal::texture_levels): each vertex comes after every vertex it sees
// (its cells' vertices before it in the visiting order), so the vertices of a level can choose at once and
// each still sees exactly what the order shows it; the levels are few enough to run in parallel.
TEST_CASE("texture: the first pass's levels put every vertex after what it sees", "[texture]") {
  const Plane plane(20000, 0.5, 1);
  const auto& graph = plane.graph;
  const dirfield::internal::Point_tree tree(graph.points(), CGAL::Sequential_tag());
  const double spacing = 2 * dirfield::internal::average_spacing<CGAL::Sequential_tag>(graph.points(), tree);
  const int size = 7;
  const auto order = dirfield::internal::texture_order(graph, tree, (size / 2) * spacing, 3);
  dirfield::internal::Vector_array axis;
  dirfield::internal::texture_axes(graph, plane.field, order, 0, axis);
  const auto grids = dirfield::internal::texture_grids<CGAL::Sequential_tag>(graph, tree, plane.field, axis, size, spacing);
  const auto levels = dirfield::internal::texture_levels(order, grids);
  const std::size_t n = graph.number_of_vertices(), count = levels.start.size() - 1;
  REQUIRE(levels.start.front() == 0);
  REQUIRE(levels.start.back() == n);
  std::vector<std::size_t> level_of(n, n);
  for (std::size_t l = 0; l != count; ++l)
    for (std::size_t k = levels.start[l]; k != levels.start[l + 1]; ++k) {
      REQUIRE(level_of[levels.vertices[k]] == n);  // each vertex once
      level_of[levels.vertices[k]] = l;
      if (k > levels.start[l]) CHECK(order.rank[levels.vertices[k - 1]] < order.rank[levels.vertices[k]]);  // in the order
    }
  std::size_t seen = 0, late = 0;
  for (Vertex v = 0; v != n; ++v) {
    const std::uint32_t center = order.patch_center[v];
    if (center != dirfield::internal::no_cell) {
      late += center == v ? level_of[v] != 0 : level_of[v] <= level_of[center];
      continue;
    }
    for (int c = 0; c != size * size; ++c) {
      const std::uint32_t w = grids.of(v)[c];
      if (w == dirfield::internal::no_cell || order.rank[w] > order.rank[v]) continue;
      ++seen;
      late += level_of[w] >= level_of[v];
    }
  }
  WARN("plane, 20k samples, 7 x 7: " << count << " levels, " << double(n) / double(count) << " vertices each on average; "
                                      << seen << " cells seen in the first pass");
  CHECK(late == 0);
  CHECK(seen > n * 10);
  CHECK(count * 10 < n);
}

TEST_CASE("texture: disconnected parts, undirected points and an empty graph", "[texture]") {
  auto points = plane_samples(4000, 1);
  for (const auto& p : plane_samples(4000, 2)) points.push_back(test::Point(p.x() + 3, p.y(), 0));
  const auto graph = dirfield::build_neighborhood_graph(points, params::default_values());
  REQUIRE(graph.connected_components().count() == 2);
  dirfield::Direction_field field(dirfield::internal::Vector_array(points.size(), dirfield::internal::Vector(0, 0, 1)), 1);
  const auto texture = dirfield::synthesize_texture(graph, field, waves(32, 32));
  CHECK(texture.seeds == 2);
  CHECK(texture.undirected == points.size());
  CHECK(texture.color.size() == points.size());
  for (const auto& a : texture.axis) CHECK(std::abs(a.squared_length() - 1) < 1e-9);
  CHECK(in_exemplar(waves(32, 32), texture.color));

  const dirfield::Neighborhood_graph empty;
  const auto none = dirfield::synthesize_texture(empty, dirfield::Direction_field({}, 1), waves(8, 8));
  CHECK(none.color.empty());

  // The callback sees the progress grow and can stop the synthesis: every vertex still gets an exemplar color.
  std::vector<double> progress;
  const auto stopped = dirfield::synthesize_texture(graph, field, waves(32, 32), params::callback([&](double p) {
    progress.push_back(p);
    return p < 0.2;  // within the first pass (a third of the work): the vertices not reached take pixel 0
  }));
  CHECK(stopped.cancelled);
  CHECK(std::is_sorted(progress.begin(), progress.end()));
  CHECK(progress.size() >= 20);
  CHECK(progress.back() < 0.21);
  CHECK(stopped.color.size() == points.size());
  CHECK(in_exemplar(waves(32, 32), stopped.color));
}

TEST_CASE("texture: bad parameters get a clear error", "[texture]") {
  const Plane plane(2000, 0, 1);
  const auto exemplar = waves(16, 16);
  const auto fails = [&](const auto& np, const std::string& words) {
    CHECK_THROWS_WITH(dirfield::synthesize_texture(plane.graph, plane.field, exemplar, np), Catch::Contains(words));
  };
  fails(params::texture_neighborhood(6), "texture_neighborhood must be odd");
  fails(params::texture_neighborhood(1), "texture_neighborhood must be odd");
  fails(params::texture_neighborhood(33), "texture_neighborhood must be odd");
  fails(params::texel_spacing(-1.), "texel_spacing must be positive");
  fails(params::texel_spacing(std::nan("")), "texel_spacing must be positive");
  fails(params::refinement_passes(-1), "refinement_passes");
  fails(params::coherence_candidates(-2), "coherence_candidates");
  fails(params::pca_candidates(65), "pca_candidates");
  fails(params::color_deviation(0.), "color_deviation");
  fails(params::texture_direction(1), "texture_direction must be from 0 to 0");
  CHECK_THROWS_WITH(dirfield::synthesize_texture(plane.graph, plane.field, dirfield::IO::Image()), Catch::Contains("empty"));
  CHECK_THROWS_WITH(dirfield::synthesize_texture(plane.graph, plane.field, dirfield::IO::Image(2048, 1024)),
                    Catch::Contains("2048 x 1024 pixels: at most 1048576"));
  CHECK_THROWS_AS(dirfield::synthesize_texture(plane.graph, dirfield::Direction_field({}, 1), exemplar), dirfield::Invalid_input);
}

TEST_CASE("texture: GIMP patterns and PNG exemplars", "[texture][io]") {
  const std::string dir = test::scratch_folder("exemplars");
  // A 3 x 2 RGB pattern and a 2 x 1 gray one, written by hand in GIMP's format.
  const auto write_pattern = [&](const std::string& name, std::uint32_t width, std::uint32_t height, std::uint32_t depth,
                                 const std::vector<std::uint8_t>& pixels, std::size_t cut = 0) {
    std::vector<std::uint8_t> bytes;
    const std::string title = "test";
    const auto word = [&](std::uint32_t w) {
      for (int s = 24; s >= 0; s -= 8) bytes.push_back(std::uint8_t(w >> s));
    };
    word(std::uint32_t(24 + title.size() + 1)), word(1), word(width), word(height), word(depth);
    for (char c : std::string("GPAT") + title) bytes.push_back(std::uint8_t(c));
    bytes.push_back(0);
    bytes.insert(bytes.end(), pixels.begin(), pixels.end());
    bytes.resize(bytes.size() - cut);
    std::ofstream(dir + "/" + name, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return dir + "/" + name;
  };
  const auto rgb = dirfield::IO::read_exemplar(write_pattern("rgb.pat", 3, 2, 3, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18}));
  REQUIRE((rgb.width == 3 && rgb.height == 2));
  CHECK(rgb.pixel(2, 1)[2] == 18);
  CHECK(rgb.pixel(0, 1)[0] == 10);
  const auto gray = dirfield::IO::read_exemplar(write_pattern("gray.PAT", 2, 1, 2, {50, 255, 60, 255}));
  CHECK((gray.pixel(1, 0)[0] == 60 && gray.pixel(1, 0)[2] == 60));

  const auto fails = [](const std::string& file, const std::string& words) {
    CHECK_THROWS_WITH(dirfield::IO::read_exemplar(file), Catch::Contains(words));
  };
  fails(write_pattern("short.pat", 3, 2, 3, std::vector<std::uint8_t>(18, 0), 5), "truncated");
  fails(write_pattern("depth.pat", 3, 2, 7, std::vector<std::uint8_t>(42, 0)), "bytes per pixel");
  fails(write_pattern("zero.pat", 0, 2, 3, {}), "0 x 2 pixels");
  test::write_text(dir + "/text.pat", "not a pattern at all, just some text");
  fails(dir + "/text.pat", "no GPAT magic");
  fails(dir + "/missing.pat", "cannot open");
  fails(dir + "/image.jpg", "unknown exemplar format");
  test::write_text(dir + "/broken.png", "not a PNG");
  fails(dir + "/broken.png", "cannot read PNG");

  dirfield::IO::write_PNG(dir + "/waves.png", waves(20, 10));
  const auto png = dirfield::IO::read_exemplar(dir + "/waves.png");
  CHECK(png.rgb == waves(20, 10).rgb);

  DIRFIELD_REQUIRE_DATA("patterns/leopard.pat");
  const auto leopard = dirfield::IO::read_exemplar(dirfield_data::file("patterns/leopard.pat"));
  CHECK((leopard.width == 64 && leopard.height == 62));
}
