// Test support for fields: the sphere's poles and meridians, and the Stanford meshes' own vertex normals.
#ifndef DIRFIELD_TEST_FIELD_SUPPORT_H
#define DIRFIELD_TEST_FIELD_SUPPORT_H

#include "support.h"

#include <dirfield/Direction_field.h>
#include <dirfield/Discontinuity.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/estimate_normals.h>

#include <CGAL/IO/OFF.h>

#include <numeric>

namespace test {

/// A source at the north pole of the unit sphere and a sink at the south pole.
inline std::vector<dirfield::Discontinuity> poles(double radius) {
  return {dirfield::Discontinuity::source(Point(0, 0, 1), radius), dirfield::Discontinuity::sink(Point(0, 0, -1), radius)};
}

/// Deviations (degrees) of the field's directions from the meridian field (pointing south) of the unit
/// sphere, outside 0.3 rad of the poles.
inline std::vector<double> meridian_deviation(const dirfield::Neighborhood_graph& graph,
                                              const dirfield::Direction_field& field) {
  std::vector<double> out;
  for (dirfield::Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    const auto& p = graph.point(v);
    const double colatitude = std::acos(std::clamp(p.z(), -1., 1.));
    if (colatitude < 0.3 || colatitude > M_PI - 0.3) continue;
    const Vector south = Vector(0, 0, -1) + (p - CGAL::ORIGIN) * p.z();
    const auto& d = field.direction(v);
    out.push_back(angle_degrees(Vector(d.x(), d.y(), d.z()), south));
  }
  return out;
}

inline double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.) / double(v.size()); }

/// The vertices of an OFF mesh with its area-weighted vertex normals (the Stanford meshes' triangles are
/// oriented outward), for evaluation only.
inline std::vector<Point_with_normal> mesh_with_normals(const std::string& file) {
  std::vector<Point> vertices;
  std::vector<std::vector<std::size_t>> faces;
  REQUIRE(CGAL::IO::read_OFF(file, vertices, faces));
  std::vector<Point_with_normal> out;
  for (const auto& v : vertices) out.emplace_back(v, Vector(0, 0, 0));
  for (const auto& f : faces) {
    const Vector n = CGAL::cross_product(vertices[f[1]] - vertices[f[0]], vertices[f[2]] - vertices[f[0]]);
    for (std::size_t v : f) out[v].second = out[v].second + n;
  }
  return out;
}

/// bunny00.off's vertices with normals estimated by dirfield (the mesh's own are ignored).
inline std::vector<Point_with_normal> bunny_with_estimated_normals() {
  auto bunny = mesh_with_normals(dirfield_data::file("meshes/bunny00.off"));
  for (auto& p : bunny) p.second = CGAL::NULL_VECTOR;
  dirfield::estimate_normals(bunny, dirfield::parameters::point_map(pm).normal_map(nm));
  return bunny;
}

/// A source on the bunny's head and a sink under its front feet.
inline const std::vector<dirfield::Discontinuity> bunny_head_to_feet = {
    dirfield::Discontinuity::source(Point(-0.33, 0.296, 0.13), 0.05),
    dirfield::Discontinuity::sink(Point(-0.26, -0.49, 0.0), 0.05)};

}  // namespace test

#endif  // DIRFIELD_TEST_FIELD_SUPPORT_H
