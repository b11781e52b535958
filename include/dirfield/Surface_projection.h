// dirfield: the SurfaceProjection concept (its page below), and the point on a surface it returns.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_SURFACE_PROJECTION_H
#define DIRFIELD_SURFACE_PROJECTION_H

#include <dirfield/internal/kernel.h>

namespace dirfield {

/// A point on the surface with its unit normal.
struct Surface_point {
  Point point;    ///< the foot point on the surface
  Vector normal;  ///< the unit surface normal there, oriented as the cloud's normals
};

/// \page SurfaceProjection SurfaceProjection
///
/// A model of SurfaceProjection projects a point near a point cloud onto the cloud's surface. The
/// algorithms that move on the surface take one: `trace_streamline`, `polar_parameterization`,
/// `iso_contours`, `Streamline_fan` (and through it `Surface_map`).
///
/// \section SurfaceProjection_requirements Requirements
///
/// For `project` a const object of a model and `q` a `dirfield::Point`:
///
/// | expression | type | meaning |
/// |---|---|---|
/// | `project(q)` | `std::optional<dirfield::Surface_point>` | the foot point of `q` on the surface and the unit surface normal there, oriented as the cloud's normals; nothing when no surface is near `q` (fewer samples within the support than the fit needs, or `q` not finite) |
///
/// Calls are const and thread-safe (the algorithms trace streamlines in parallel), and the same `q` always
/// gives the same result. `Streamline_fan` keeps a pointer to its projection, which must outlive the fan.
///
/// \section SurfaceProjection_models Models
///
/// - `MLS_projection`: Levin's moving least squares, as in Alexa et al., "Point Set Surfaces" (2001).
/// - `Jet_projection`: a jet fitted by CGAL's `Monge_via_jet_fitting`.

}  // namespace dirfield

#endif  // DIRFIELD_SURFACE_PROJECTION_H
