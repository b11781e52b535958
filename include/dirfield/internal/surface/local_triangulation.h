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
#include <dirfield/internal/fitting/tangent.h>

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
/// v's nearest neighbor. Without trigonometry: with a = acos(c), the rise's sine |nv . d| / |d| is compared
/// with sin(a + 30 degrees) = c / 2 + sin(a) sqrt(3) / 2 (always within when a + 30 degrees reaches 90).
inline bool same_sheet(const Vector& nv, const Vector& nw, const Vector& d, double min_cos) {
  const double c = nv * nw;
  if (c < min_cos) return false;
  if (c <= 0.5) return true;
  const double length = std::sqrt(d.squared_length());
  const double sine = std::sqrt(std::max(0., 1 - c * c));
  return std::abs(nv * d) <= (0.5 * c + 0.5 * std::sqrt(3.) * sine) * length;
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
    candidates_.clear();
    for (const auto w : graph.neighbors(v)) {
      const Vector d = graph.point(w) - graph.point(v);
      if (!same_sheet(field.normal(v), field.normal(w), d, min_cos_)) continue;
      const Planar x = frame.coordinates(d);
      candidates_.push_back({x.x * x.x + x.y * x.y, w, x});
    }
    // Nearest first (ties by vertex: deterministic). A point farther from v than twice the circumradius of
    // every triangle of v's closed star lies in none of their circumcircles (each passes through v), so it
    // leaves the star as it is: the insertion stops there, with the star of the whole neighborhood's
    // triangulation.
    std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
      return a.distance2 != b.distance2 ? a.distance2 < b.distance2 : a.w < b.w;
    });
    dt_.clear();
    const auto center = dt_.insert(K::Point_2(0, 0));
    center->info() = v;
    std::size_t next = 0, check = first_check;
    while (next != candidates_.size()) {
      const Candidate& c = candidates_[next++];
      const auto handle = dt_.insert(K::Point_2(c.x.x, c.x.y));
      if (handle != center) handle->info() = c.w;  // a point projected onto v itself is dropped
      if (next == check && next != candidates_.size()) {
        if (star_settles(center, candidates_[next].distance2)) break;
        check += check_step;
      }
    }  if (dt_.dimension() < 2) return triangles_;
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
  struct Candidate {
    double distance2;
    Neighborhood_graph::Vertex w;
    Planar x;
  };
  static constexpr std::size_t first_check = 10, check_step = 4;

  // Whether the star of `center` is closed and every point at squared distance `distance2` or more lies
  // outside all its triangles' circumcircles.
  bool star_settles(Delaunay::Vertex_handle center, double distance2) const {
    if (dt_.dimension() < 2) return false;
    auto face = dt_.incident_faces(center), done = face;
    double reach2 = 0;  // (2 R)^2, the largest over the star
    do {
      if (dt_.is_infinite(face)) return false;
      const int i = face->index(center);
      const auto& a = face->vertex(Delaunay::ccw(i))->point();
      const auto& b = face->vertex(Delaunay::cw(i))->point();
      // 2 R = |a| |b| |a - b| / |a x b| for the triangle (0, a, b).
      const double cross = a.x() * b.y() - a.y() * b.x();
      if (!(std::abs(cross) > 0)) return false;
      const double ab2 = CGAL::square(a.x() - b.x()) + CGAL::square(a.y() - b.y());
      reach2 = std::max(reach2, (a.x() * a.x() + a.y() * a.y()) * (b.x() * b.x() + b.y() * b.y()) * ab2 / (cross * cross));
    } while (++face != done);
    return distance2 > reach2 * (1 + 1e-9);
  }

  double min_cos_;
  Delaunay dt_;
  std::vector<Candidate> candidates_;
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
