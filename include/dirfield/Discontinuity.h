// dirfield: sources and sinks, the user's discontinuities of the field.
//
// A source (or sink) is a center, which need not be a sample, and a radius r: every point within r of the
// center gets the direction away from (toward) it, projected onto its tangent plane, and keeps it
// (constrained) unless the discontinuity is made free. An optional reference tangent direction fixes where
// polar angles around it start.
//
//   auto top = dirfield::Discontinuity::source(Point(0, 0, 1), 0.1);
//   auto bottom = dirfield::Discontinuity::sink(Point(0, 0, -1), 0.1).with_reference(Vector(1, 0, 0));
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_DISCONTINUITY_H
#define DIRFIELD_DISCONTINUITY_H

#include <dirfield/errors.h>
#include <dirfield/internal/kernel.h>

#include <cmath>
#include <optional>
#include <sstream>
#include <string>

namespace dirfield {

/// A source or a sink of the field: a center (not necessarily a sample) and a radius; the points within the
/// radius get the direction away from (toward) the center and, unless the discontinuity is `free()`, keep it.
struct Discontinuity {
  /// Whether the directions point away from the center (source) or toward it (sink).
  enum class Kind { source, sink };

  Kind kind = Kind::source;  ///< source or sink
  Point center;    ///< the center, which need not be a sample
  double radius = 0;         ///< positive: the points within this distance of the center are directed
  std::optional<Vector> reference;  ///< a tangent direction where polar angles start
  bool constrained = true;                    ///< whether the points inside keep their direction

  /// A constrained source with no reference direction.
  /// \tparam Point a `Point_3` of any CGAL kernel (converted to double precision)
  /// \param center the center \param radius the radius
  /// \returns the source
  /// \throws Invalid_input if the center is not finite or the radius is not positive and finite
  template <class Point>
  static Discontinuity source(const Point& center, double radius) {
    return make(Kind::source, center, radius);
  }
  /// A constrained sink with no reference direction.
  /// \tparam Point a `Point_3` of any CGAL kernel (converted to double precision)
  /// \param center the center \param radius the radius
  /// \returns the sink
  /// \throws Invalid_input if the center is not finite or the radius is not positive and finite
  template <class Point>
  static Discontinuity sink(const Point& center, double radius) {
    return make(Kind::sink, center, radius);
  }
  /// A copy with a reference direction, where polar angles about the center start.
  /// \tparam Vector a `Vector_3` of any CGAL kernel (converted to double precision)
  /// \param direction the reference direction; it is projected onto the tangent plane at the center, so
  ///   it must not be normal to the surface there
  /// \returns the copy
  template <class Vector>
  Discontinuity with_reference(const Vector& direction) const {
    Discontinuity d = *this;
    d.reference = internal::to_work_vector(direction);
    return d;
  }
  /// A copy whose points inside are initialized but not constrained: they may change in relaxation.
  /// \returns the copy
  Discontinuity free() const {
    Discontinuity d = *this;
    d.constrained = false;
    return d;
  }

  /// The direction the discontinuity gives at a point, not yet projected onto its tangent plane.
  /// \param p a point
  /// \returns `p - center` for a source, `center - p` for a sink
  Vector direction_at(const Point& p) const {
    return kind == Kind::source ? p - center : center - p;
  }

  /// The discontinuity in words, for messages.
  /// \param index its index among the discontinuities
  /// \returns for instance "source 0 at (0, 0, 1) with radius 0.1"
  std::string describe(std::size_t index) const {
    std::ostringstream s;
    s << (kind == Kind::source ? "source " : "sink ") << index << " at (" << center.x() << ", " << center.y()
      << ", " << center.z() << ") with radius " << radius;
    return s.str();
  }

 private:
  template <class Point>
  static Discontinuity make(Kind kind, const Point& center, double radius) {
    Discontinuity d;
    d.kind = kind;
    d.center = internal::to_work_point(center);
    d.radius = radius;
    if (!internal::is_finite(d.center) || !(radius > 0) || !std::isfinite(radius))
      throw Invalid_input(d.describe(0) + ": the center must be finite and the radius positive");
    return d;
  }
};

}  // namespace dirfield

#endif  // DIRFIELD_DISCONTINUITY_H
