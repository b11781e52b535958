// How good a map onto the unit sphere is, measured with the first surface's own triangles (for evaluation
// only: the map never sees them): flipped triangles against the outward orientation, and the images'
// signed and unsigned spherical areas over 4 pi (1 and 1 when they cover the sphere once). Used by the
// tests, the bunny_to_sphere example and the benchmark.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PROGRAMS_MAP_QUALITY_H
#define DIRFIELD_PROGRAMS_MAP_QUALITY_H

#include <dirfield/Discontinuity.h>
#include <dirfield/Surface_map.h>

#include <cmath>
#include <vector>

namespace dirfield_programs {

struct Sphere_cover {
  std::size_t triangles = 0, counted = 0;  ///< all, and those with three mapped corners
  std::size_t flipped = 0, flipped_outside = 0;  ///< flipped, and of those with no corner in a discontinuity
  double signed_area = 0, unsigned_area = 0;     ///< over 4 pi
};

/// `vertices[i]` is the point whose image is `m.image[i]`; `faces` index them.
template <class Point>
Sphere_cover sphere_cover(const std::vector<Point>& vertices, const std::vector<std::vector<std::size_t>>& faces,
                          const dirfield::Mapped_points& m, const std::vector<dirfield::Discontinuity>& discontinuities) {
  Sphere_cover c;
  c.triangles = faces.size();
  const auto unit = [&](std::size_t i) {
    const auto q = m.image[i] - CGAL::ORIGIN;
    return q / std::sqrt(q.squared_length());
  };
  const auto inside = [&](std::size_t i) {
    const auto p = dirfield::internal::to_work_point(vertices[i]);
    for (const auto& d : discontinuities)
      if (CGAL::squared_distance(p, d.center) <= d.radius * d.radius) return true;
    return false;
  };
  for (const auto& f : faces) {
    if (f.size() != 3 || !m.mapped[f[0]] || !m.mapped[f[1]] || !m.mapped[f[2]]) continue;
    ++c.counted;
    const auto x = unit(f[0]), y = unit(f[1]), z = unit(f[2]);
    const double det = x * CGAL::cross_product(y, z);
    const double area = 2 * std::atan2(det, 1 + x * y + y * z + z * x);  // signed spherical excess
    c.signed_area += area / (4 * M_PI);
    c.unsigned_area += std::abs(area) / (4 * M_PI);
    if (det < 0) {
      ++c.flipped;
      c.flipped_outside += !inside(f[0]) && !inside(f[1]) && !inside(f[2]);
    }
  }
  return c;
}

/// The share of the points that a round trip (m, then `back` from m's images) brings within `tolerance`.
template <class Point>
double round_trip_share(const std::vector<Point>& points, const dirfield::Mapped_points& m,
                        const dirfield::Mapped_points& back, double tolerance) {
  std::size_t close = 0;
  for (std::size_t i = 0; i != points.size(); ++i)
    close += m.mapped[i] && back.mapped[i] &&
             CGAL::squared_distance(back.image[i], dirfield::internal::to_work_point(points[i])) <= tolerance * tolerance;
  return points.empty() ? 0. : double(close) / double(points.size());
}

}  // namespace dirfield_programs

#endif  // DIRFIELD_PROGRAMS_MAP_QUALITY_H
