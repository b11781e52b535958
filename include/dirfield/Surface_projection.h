// dirfield: the SurfaceProjection concept, and the point on a surface it returns.
//
// A model of SurfaceProjection projects a point near a point cloud onto the cloud's surface:
//
//   std::optional<dirfield::Surface_point> operator()(const dirfield::internal::Point& q) const;
//
// returns the foot point on the surface and the unit surface normal there (oriented as the cloud's normals),
// or nothing when no surface is near q (fewer samples than the fit needs within its support). Calls are
// const and thread-safe, and the same q always gives the same result. Models: `MLS_projection` (Levin's
// moving least squares, as in Alexa et al., "Point Set Surfaces", 2001) and `Jet_projection` (CGAL's
// `Monge_via_jet_fitting`).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_SURFACE_PROJECTION_H
#define DIRFIELD_SURFACE_PROJECTION_H

#include <dirfield/internal/kernel.h>

namespace dirfield {

/// A point on the surface with its unit normal.
struct Surface_point {
  internal::Point point;    ///< the foot point on the surface
  internal::Vector normal;  ///< the unit surface normal there, oriented as the cloud's normals
};

}  // namespace dirfield

#endif  // DIRFIELD_SURFACE_PROJECTION_H
