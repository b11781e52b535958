// Internal: a discontinuity's center on the surface with the frame its polar angles are measured in.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_POLAR_FRAME_H
#define DIRFIELD_INTERNAL_POLAR_FRAME_H

#include <dirfield/Discontinuity.h>
#include <dirfield/errors.h>
#include <dirfield/internal/kernel.h>

#include <cmath>
#include <string>

namespace dirfield {
namespace internal {

/// The reference direction a discontinuity's angles start from at a point of normal `normal`: its own, or by
/// default +x, or +y where +x is within 25 degrees of the normal (not yet projected onto the tangent plane).
inline Vector reference_direction(const Discontinuity& d, const Vector& normal) {
  if (d.reference) return *d.reference;
  return std::abs(normal.x()) < std::cos(25 * M_PI / 180) ? Vector(1, 0, 0) : Vector(0, 1, 0);
}

/// A discontinuity's center on the surface with its polar frame: the reference direction e1 and n x e1.
struct Polar_frame {
  Point center;
  Vector normal, e1, e2;

  template <class SurfaceProjection>
  Polar_frame(const Discontinuity& d, const SurfaceProjection& project) {
    const auto s = project(d.center);
    const std::string what = d.kind == Discontinuity::Kind::source ? "a source" : "a sink";
    if (!s) throw Invalid_input(what + " center is not near the surface (no samples around it)");
    center = s->point;
    normal = s->normal;
    Vector reference = reference_direction(d, normal);
    reference = reference - normal * (reference * normal);
    if (!(reference.squared_length() > 1e-24))
      throw Invalid_input(what + " reference direction is normal to the surface");
    e1 = reference / std::sqrt(reference.squared_length());
    e2 = CGAL::cross_product(normal, e1);
  }
  double distance(const Point& p) const { return std::sqrt(CGAL::squared_distance(p, center)); }
  double angle(const Point& p) const {
    const Vector u = p - center;
    const double a = std::atan2(u * e2, u * e1);
    return a < 0 ? a + 2 * M_PI : a;
  }
  /// The point at `distance` from the center in the direction at `angle`, in the tangent plane.
  Point point(double angle, double distance) const {
    return center + (e1 * std::cos(angle) + e2 * std::sin(angle)) * distance;
  }
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_POLAR_FRAME_H
