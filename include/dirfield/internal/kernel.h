// Internal: the working kernel. Whatever the user's kernel (Epick, Epeck, Simple_cartesian<float>, ...),
// dirfield computes in double precision on its own copies of points and vectors, stored in the graph's
// spatial order; results are converted back to the user's types when they are written.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_KERNEL_H
#define DIRFIELD_INTERNAL_KERNEL_H

#include <dirfield/errors.h>
#include <dirfield/parameters.h>
#include <dirfield/types.h>

#include <CGAL/Kernel_traits.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/number_utils.h>
#include <boost/property_map/property_map.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

/// For the tiny vector helpers of the innermost loops: inlined whatever the size of the translation unit
/// including them (a large one, a user's or the Python module's, can exhaust the compiler's inlining budget
/// and leave a call, with its vector returned through memory, in every iteration).
#if defined(__GNUC__) || defined(__clang__)
#define DIRFIELD_HOT_INLINE inline __attribute__((always_inline))
#else
#define DIRFIELD_HOT_INLINE inline
#endif

namespace dirfield {
namespace internal {

// The public working types (types.h), under the names the internals use.
using dirfield::Index_array;
using dirfield::Large_allocator;
using dirfield::Large_vector;
using dirfield::Point;
using dirfield::Point_array;
using dirfield::Vector;
using dirfield::Vector_array;
using dirfield::Work_kernel;

template <class P>
Point to_work_point(const P& p) {
  return Point(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
}
template <class V>
Vector to_work_vector(const V& v) {
  return Vector(CGAL::to_double(v.x()), CGAL::to_double(v.y()), CGAL::to_double(v.z()));
}
/// Converts a working vector to the user's vector type `V` (a kernel's Vector_3).
template <class V>
V from_work_vector(const Vector& v) {
  using FT = typename CGAL::Kernel_traits<V>::Kernel::FT;
  return V(FT(v.x()), FT(v.y()), FT(v.z()));
}

inline bool is_finite(const Point& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}
inline bool is_finite(const Vector& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

/// The maps and kernel of a point range with its named parameters, CGAL's way.
template <class PointRange, class NP>
using Np_helper = CGAL::Point_set_processing_3_np_helper<PointRange, NP>;

/// Copies the user's points into working precision, in the user's order. Throws `Invalid_input` for an
/// empty range or a non-finite coordinate, naming the first bad index.
template <class PointRange, class NP>
Point_array copy_points(const PointRange& points, const NP& np) {
  auto point_map = Np_helper<PointRange, NP>::get_const_point_map(points, np);
  Point_array out;
  out.reserve(points.size());
  for (const auto& element : points) {
    out.push_back(to_work_point(get(point_map, element)));
    if (!is_finite(out.back()))
      throw Invalid_input("point " + std::to_string(out.size() - 1) + " has a non-finite coordinate");
  }
  if (out.empty()) throw Invalid_input("the point set is empty");
  return out;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_KERNEL_H
