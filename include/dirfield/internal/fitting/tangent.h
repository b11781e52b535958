// Internal: tangent planes, frames and transport of tangent vectors between neighboring points.
//
// A direction at a point is a unit vector in its tangent plane. To compare or average neighbors' directions
// at a point p, each neighbor's direction is brought into p's tangent plane, either by the paper's
// projection or by the smallest rotation taking the neighbor's normal to p's (a discrete Levi-Civita
// transport), and expressed in p's tangent frame (e1, e2 = n x e1) as a 2D vector z. An N-symmetric
// direction (N = 1, 2, 4) is handled through its N-th power z^N, which is the same for all N equivalent
// directions.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_TANGENT_H
#define DIRFIELD_INTERNAL_TANGENT_H

#include <dirfield/internal/kernel.h>

#include <cmath>

namespace dirfield {
namespace internal {

/// A 2D vector in a tangent frame (also read as a complex number x + iy).
struct Planar {
  double x = 0, y = 0;
  Planar operator+(const Planar& o) const { return {x + o.x, y + o.y}; }
  Planar operator*(double s) const { return {x * s, y * s}; }
  Planar& operator+=(const Planar& o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  double squared_length() const { return x * x + y * y; }
};

inline Planar complex_product(const Planar& a, const Planar& b) { return {a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x}; }

/// z^N for N = 1, 2, 4 (and any N > 0, by repeated products).
inline Planar power(const Planar& z, int n) {
  Planar r = z;
  for (int i = 1; i < n; ++i) r = complex_product(r, z);
  return r;
}

/// A unit N-th root of w: the representative with angle arg(w)/N in (-pi/N, pi/N]. w must not be zero.
inline Planar unit_root(const Planar& w, int n) {
  if (n == 1) {
    const double l = std::sqrt(w.squared_length());
    return {w.x / l, w.y / l};
  }
  const double a = std::atan2(w.y, w.x) / n;
  return {std::cos(a), std::sin(a)};
}

/// A tangent frame: e1, e2 = n x e1, chosen deterministically from the unit normal n.
struct Frame {
  Vector n, e1, e2;

  explicit Frame(const Vector& normal) : n(normal) {
    // Cross with the axis least aligned with n: well conditioned for every n.
    const double ax = std::abs(n.x()), ay = std::abs(n.y()), az = std::abs(n.z());
    const Vector axis = ax <= ay && ax <= az ? Vector(1, 0, 0) : ay <= az ? Vector(0, 1, 0) : Vector(0, 0, 1);
    const Vector e = CGAL::cross_product(n, axis);
    e1 = e / std::sqrt(e.squared_length());
    e2 = CGAL::cross_product(n, e1);
  }
  Planar coordinates(const Vector& v) const { return {v * e1, v * e2}; }
  Vector vector(const Planar& z) const { return e1 * z.x + e2 * z.y; }
};

/// The tangent vector d at a point with normal `from`, brought to the tangent plane of a point with normal
/// `to`: by the smallest rotation taking `from` to `to` (needs from . to > -1), or by projection.
DIRFIELD_HOT_INLINE Vector transport(const Vector& d, const Vector& from, const Vector& to) {
  return d - (from + to) * ((d * to) / (1 + from * to));
}
DIRFIELD_HOT_INLINE Vector project(const Vector& d, const Vector& normal) { return d - normal * (d * normal); }

/// How a neighbor's direction is brought into a point's tangent plane.
inline Vector bring(const Vector& d, const Vector& from, const Vector& to, bool use_transport) {
  return use_transport ? transport(d, from, to) : project(d, to);
}

/// A unit vector in the plane normal to n, or zero if v has no tangential part.
DIRFIELD_HOT_INLINE Vector tangent_unit(const Vector& v, const Vector& n) {
  const Vector t = project(v, n);
  const double l2 = t.squared_length();
  return l2 > 1e-24 ? t / std::sqrt(l2) : Vector(0, 0, 0);
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_TANGENT_H
