// Uses the installed dirfield headers: builds a neighborhood graph and estimates normals on a sphere.
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/estimate_normals.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/property_map.h>

#include <cmath>
#include <iostream>

int main() {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Point_with_normal = std::pair<K::Point_3, K::Vector_3>;
  std::vector<Point_with_normal> points;
  for (int i = 0; i != 2000; ++i) {  // a Fibonacci sphere
    const double z = 1 - (i + 0.5) / 1000, r = std::sqrt(1 - z * z), phi = i * 2.399963229728653;
    points.emplace_back(K::Point_3(r * std::cos(phi), r * std::sin(phi), z), K::Vector_3(0, 0, 0));
  }
  const auto np = dirfield::parameters::point_map(CGAL::First_of_pair_property_map<Point_with_normal>())
                      .normal_map(CGAL::Second_of_pair_property_map<Point_with_normal>());
  const auto graph = dirfield::build_neighborhood_graph(points, np);
  dirfield::estimate_normals(points, np);
  std::size_t outward = 0;
  for (const auto& [p, n] : points) outward += n * (p - CGAL::ORIGIN) > 0.99;
  std::cout << "consumer: " << graph.number_of_vertices() << " points, " << graph.mean_degree()
            << " neighbors each, " << outward << " outward normals\n";
  return outward == points.size() && graph.connected_components().count() == 1 ? 0 : 1;
}
