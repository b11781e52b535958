/// \file types.h
/// dirfield's working types. Whatever the user's kernel (Epick, Epeck, Simple_cartesian<float>, ...),
/// dirfield computes in double precision on its own copies of points and vectors, and returns its per-point
/// results in these types, in the order of the user's points unless a function says otherwise.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_TYPES_H
#define DIRFIELD_TYPES_H

#include <dirfield/Large_allocator.h>

#include <CGAL/Simple_cartesian.h>

#include <cstdint>

namespace dirfield {

/// The kernel dirfield computes in.
using Work_kernel = CGAL::Simple_cartesian<double>;
/// A 3D point in double precision.
using Point = Work_kernel::Point_3;
/// A 3D vector in double precision.
using Vector = Work_kernel::Vector_3;
/// One point per input point (or per vertex of a result).
using Point_array = Large_vector<Point>;
/// One vector per input point: normals, directions.
using Vector_array = Large_vector<Vector>;
/// Point or edge indices.
using Index_array = Large_vector<std::uint32_t>;

}  // namespace dirfield

#endif  // DIRFIELD_TYPES_H
