// Test support: synthetic inputs generated in the tests, angle measures, and the data-skip rule.
#ifndef DIRFIELD_TEST_SUPPORT_H
#define DIRFIELD_TEST_SUPPORT_H

#include <dirfield/Neighborhood_graph.h>
#include <dirfield_data.h>
#include <sphere_samples.h>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/property_map.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace test {

using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Vector = K::Vector_3;
using Point_with_normal = std::pair<Point, Vector>;

/// The maps of a Point_with_normal.
inline const auto pm = CGAL::First_of_pair_property_map<Point_with_normal>();
inline const auto nm = CGAL::Second_of_pair_property_map<Point_with_normal>();

/// The neighbors of each input point, as input indices.
inline std::vector<std::set<std::size_t>> neighbor_sets(const dirfield::Neighborhood_graph& graph) {
  std::vector<std::set<std::size_t>> sets(graph.number_of_vertices());
  for (dirfield::Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v)
    for (auto w : graph.neighbors(v)) sets[graph.input_index(v)].insert(graph.input_index(w));
  return sets;
}

/// Tests that need the real data skip (with a message) only when the data folder is missing.
#define DIRFIELD_REQUIRE_DATA(relative)                                                              \
  if (!dirfield_data::available(relative)) {                                                        \
    WARN("skipped: " << dirfield_data::file(relative) << " is missing (run scripts/get-data.sh)"); \
    return;                                                                                          \
  }

/// n points uniformly distributed on the sphere of radius r around c (seeded), with exact outward normals.
inline std::vector<Point_with_normal> sphere_samples(std::size_t n, unsigned seed, double r = 1,
                                                     Point c = Point(0, 0, 0)) {
  return dirfield_programs::sphere_samples<Point, Vector>(n, seed, r, c);
}

/// n points uniform in the cube [0, side]^3 (seeded).
inline std::vector<Point> cube_samples(std::size_t n, unsigned seed, double side = 1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, side);
  std::vector<Point> out(n);
  for (Point& p : out) p = Point(u(rng), u(rng), u(rng));
  return out;
}

inline double angle_degrees(const Vector& a, const Vector& b) {
  const double c = a * b / std::sqrt(a.squared_length() * b.squared_length());
  return std::acos(std::clamp(c, -1., 1.)) * 180 / M_PI;
}

/// The q-quantile (0..1) of `values`.
inline double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, std::size_t(q * double(values.size())))];
}

/// A fresh, empty folder for one test's files.
inline std::string scratch_folder(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("dirfield_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline void write_text(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  REQUIRE(f);
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
}

}  // namespace test

#endif  // DIRFIELD_TEST_SUPPORT_H
