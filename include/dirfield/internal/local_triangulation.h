// Internal: a point's umbrella, the triangles around it in the Delaunay triangulation of the point and its
// graph neighbors projected onto its tangent plane (CGAL's Delaunay_triangulation_2). Umbrellas give the
// point-cloud Laplacian its cotangent weights and the fields their piecewise-linear gradients; different
// points' umbrellas need not agree exactly, so weights are symmetrized by whoever uses them.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_LOCAL_TRIANGULATION_H
#define DIRFIELD_INTERNAL_LOCAL_TRIANGULATION_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/tangent.h>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace dirfield {
namespace internal {

/// A triangle (v, a, b) of v's umbrella, counter-clockwise about v's normal; positions in v's tangent frame.
struct Umbrella_triangle {
  Neighborhood_graph::Vertex a, b;
  Planar pa, pb;
};

/// Whether neighbor w (at offset d from v) lies on v's sheet of the surface: their normals agree
/// (cos >= min_cos) and d rises out of v's tangent plane by at most the angle between the normals plus 30
/// degrees. Along an arc whose normal turns by a, the chord rises by about a / 2 (exactly, on a circle); a
/// point that projects near v but lies far above or below it is on another sheet with the same facing (the
/// top of the lower lip under the top of the upper one), and would enter the projected triangulation as
/// v's nearest neighbor.
inline bool same_sheet(const Vector& nv, const Vector& nw, const Vector& d, double min_cos) {
  const double c = nv * nw;
  if (c < min_cos) return false;
  const double length = std::sqrt(d.squared_length());
  if (!(length > 0)) return true;
  const double rise = std::asin(std::min(1., std::abs(nv * d) / length));
  return rise <= std::acos(std::clamp(c, -1., 1.)) + M_PI / 6;
}

/// Builds umbrellas, reusing its triangulation between calls (one builder per thread).
class Umbrella_builder {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb>;
  using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;

 public:
  /// Umbrellas over the graph neighbors on the point's sheet (`same_sheet` with min_normal_cos).
  explicit Umbrella_builder(double min_normal_cos) : min_cos_(min_normal_cos) {}

  /// v's umbrella; `closed` is false when v lies on the border of its projected neighborhood (an open
  /// umbrella: a boundary of the cloud, or no neighbors on one side).
  const std::vector<Umbrella_triangle>& build(const Neighborhood_graph& graph, const Direction_field& field,
                                              Neighborhood_graph::Vertex v, bool& closed) {
    triangles_.clear();
    closed = false;
    const Frame frame(field.normal(v));
    dt_.clear();
    const auto center = dt_.insert(K::Point_2(0, 0));
    center->info() = v;
    for (const auto w : graph.neighbors(v)) {  // in the graph's order: deterministic
      const Vector d = graph.point(w) - graph.point(v);
      if (!same_sheet(field.normal(v), field.normal(w), d, min_cos_)) continue;
      const Planar x = frame.coordinates(d);
      const auto handle = dt_.insert(K::Point_2(x.x, x.y));
      if (handle != center) handle->info() = w;  // a point projected onto v itself is dropped
    }
    if (dt_.dimension() < 2) return triangles_;
    closed = true;
    auto face = dt_.incident_faces(center), done = face;
    do {
      if (dt_.is_infinite(face)) {
        closed = false;
        continue;
      }
      const int i = face->index(center);
      const auto a = face->vertex(Delaunay::ccw(i)), b = face->vertex(Delaunay::cw(i));
      triangles_.push_back({a->info(), b->info(), {a->point().x(), a->point().y()}, {b->point().x(), b->point().y()}});
    } while (++face != done);
    return triangles_;
  }

 private:
  double min_cos_;
  Delaunay dt_;
  std::vector<Umbrella_triangle> triangles_;
};

/// cot of the angle at c in the triangle (a, b, c) of the plane.
inline double cotangent(const Planar& a, const Planar& b, const Planar& c) {
  const double ux = a.x - c.x, uy = a.y - c.y, vx = b.x - c.x, vy = b.y - c.y;
  const double cross = ux * vy - uy * vx;
  return (ux * vx + uy * vy) / std::max(std::abs(cross), 1e-300);
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_LOCAL_TRIANGULATION_H
