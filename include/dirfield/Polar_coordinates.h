/// \file Polar_coordinates.h
/// Polar coordinates about sources and sinks, as `polar_parameterization` (traced streamlines) and
/// `harmonic_polar_coordinates` (two sparse solves) give them.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_POLAR_COORDINATES_H
#define DIRFIELD_POLAR_COORDINATES_H

#include <dirfield/Large_allocator.h>

#include <cstddef>
#include <vector>

namespace dirfield {

/// Per vertex, the source and sink its streamline joins and its polar coordinates r (distance from the
/// source), theta (angle at the source, in [0, 2 pi)) and t (in [0, 1]).
struct Polar_coordinates {
  ///@{
  std::vector<int> source, sink;                   ///< per vertex: the discontinuities reached, or -1
  ///@}
  ///@{
  Large_vector<float> r, theta, t;       ///< per vertex (graph order); 0 where there is none
  ///@}
  ///@{
  std::size_t without_source = 0, without_sink = 0;  ///< vertices whose streamline reached no source (no sink)
  ///@}
  std::size_t traced_points = 0;  ///< vertices whose own streamlines were traced
  bool cancelled = false;         ///< the callback stopped it (the vertices not reached have no source nor sink)

  /// \param v a vertex \pre `v < source.size()`
  /// \returns whether the streamline of `v` reached a source (r, theta and t are 0 where not)
  bool has_source(std::size_t v) const { return source[v] >= 0; }
  /// \param v a vertex \pre `v < sink.size()`
  /// \returns whether the streamline of `v` reached a sink (t is 0 where not)
  bool has_sink(std::size_t v) const { return sink[v] >= 0; }
};

}  // namespace dirfield

#endif  // DIRFIELD_POLAR_COORDINATES_H
