// dirfield: iso-contours around a source or a sink, the paper's Figure 5.
//
//   dirfield::Iso_contours c = dirfield::iso_contours(sample, project, discontinuity, M, K, np);
//
// M streamlines leave the discontinuity at equal angles (from its reference direction, as the polar
// coordinates measure them, see polar_parameterization.h): each starts on the circle of 1.01 times its radius
// around the center's projection and runs away from the center (forward from a source, backward from a
// sink), with the named parameters of `trace_streamline` (give `discontinuities` to stop at the others).
// The K distances are equally spaced between the radius and the shortest streamline's reach, exclusive; contour k joins, in angle order, the points of the
// M streamlines at distance r_k from the center (along the way): a closed polyline, or open pieces where a
// streamline ended short of r_k.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_ISO_CONTOURS_H
#define DIRFIELD_ISO_CONTOURS_H

#include <dirfield/Discontinuity.h>
#include <dirfield/errors.h>
#include <dirfield/polar_parameterization.h>
#include <dirfield/trace_streamline.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace dirfield {

/// A polyline on the surface, open or closed.
struct Polyline {
  std::vector<Point> points;  ///< its vertices, in order
  bool closed = false;  ///< the last point joins the first
};

/// What `iso_contours` returns: the M streamlines leaving a source or a sink at equal angles, and the
/// contours joining their points at K distances from the center (the paper's Figure 5).
struct Iso_contours {
  std::vector<Streamline> streamlines;  ///< the M radial streamlines, in angle order
  std::vector<double> distances;        ///< the K distances from the center
  std::vector<std::vector<Polyline>> contours;  ///< per distance: one closed polyline, or open pieces
};

/// The iso-contours around `center` (the paper's Figure 5): `angles` (M, at least 3) streamlines leaving it at
/// equal angles and running away from its center, traced with the named parameters of `trace_streamline`,
/// and the contours at `distances` (K, at least 1) distances equally spaced between its radius and the
/// shortest streamline's reach (the longest's, where even the shortest barely leaves the circle).
///
/// \tparam FieldSampler a model of \ref FieldSampler
/// \tparam SurfaceProjection a model of \ref SurfaceProjection
/// \tparam NamedParameters a sequence of named parameters
/// \param sample the field \param project the projection onto the surface
/// \param center the source or sink the contours go around
/// \param angles M, the number of streamlines, at least 3
/// \param distances K, the number of contours, at least 1
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{step_length, integrator, maximum_length}
///     \cgalParamDescription{as in `trace_streamline` (the streamlines run away from the center: `backward`
///       is not read)}
///     \cgalParamType{as there}
///     \cgalParamDefault{`sample.radius() / 4`; `Integrator::euler`; `10000 * step_length`}
///   \cgalParamNEnd
///   \cgalParamNBegin{discontinuities}
///     \cgalParamDescription{the streamlines stop where they enter one of them (give the others, to stop
///       there)}
///     \cgalParamType{`std::vector<Discontinuity>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the M streamlines in angle order, the K distances and per distance its contour: one closed
///   polyline, or open pieces where streamlines end short of it
/// \throws Invalid_input if M or K is too small, the center is not near the surface or its reference
///   direction is normal to it, the circle the streamlines start from leaves the surface, or
///   `trace_streamline` throws
template <class FieldSampler, class SurfaceProjection, class NamedParameters = parameters::Default_named_parameters>
Iso_contours iso_contours(const FieldSampler& sample, const SurfaceProjection& project, const Discontinuity& center,
                          std::size_t angles, std::size_t distances,
                          const NamedParameters& np = parameters::default_values()) {
  if (angles < 3) throw Invalid_input("iso_contours: at least 3 angles are needed");
  if (distances < 1) throw Invalid_input("iso_contours: at least 1 distance is needed");
  const internal::Polar_frame frame(center, project);
  Iso_contours out;
  const bool backward = center.kind == Discontinuity::Kind::sink;
  for (std::size_t m = 0; m != angles; ++m) {
    const double a = 2 * M_PI * double(m) / double(angles);
    const auto start = project(frame.point(a, 1.01 * center.radius));
    if (!start) throw Invalid_input("iso_contours: the circle around the discontinuity leaves the surface");
    out.streamlines.push_back(trace_streamline(sample, project, start->point, parameters::extend(np).backward(backward)));
  }
  // Distance from the center along streamline m at its k-th point.
  const auto offset = [&](const Streamline& s) { return s.points.empty() ? 0. : frame.distance(s.points.front()); };
  double reach = std::numeric_limits<double>::infinity();
  for (const Streamline& s : out.streamlines) reach = std::min(reach, offset(s) + s.length());
  double longest = 0;
  for (const Streamline& s : out.streamlines) longest = std::max(longest, offset(s) + s.length());
  // Equally spaced over the shortest reach; where even that is too short, over the longest (pieces open).
  const double end = reach > 1.05 * center.radius ? reach : longest;
  for (std::size_t k = 0; k != distances; ++k)
    out.distances.push_back(center.radius + (end - center.radius) * double(k + 1) / double(distances + 1));

  for (const double r : out.distances) {
    std::vector<Polyline> pieces(1);
    bool all = true;
    for (const Streamline& s : out.streamlines) {
      const double target = r - offset(s);
      const auto it = std::lower_bound(s.arc_length.begin(), s.arc_length.end(), target);
      if (s.points.empty() || target < 0 || it == s.arc_length.end()) {  // this streamline ends short of r
        all = false;
        if (!pieces.back().points.empty()) pieces.emplace_back();
        continue;
      }
      const std::size_t j = std::size_t(it - s.arc_length.begin());
      Point p = s.points[j];
      if (j > 0 && s.arc_length[j] > s.arc_length[j - 1]) {  // between points j - 1 and j
        const double u = (target - s.arc_length[j - 1]) / (s.arc_length[j] - s.arc_length[j - 1]);
        p = s.points[j - 1] + (s.points[j] - s.points[j - 1]) * u;
        if (const auto on = project(p)) p = on->point;
      }
      pieces.back().points.push_back(p);
    }
    if (pieces.back().points.empty()) pieces.pop_back();
    if (all && pieces.size() == 1) {
      pieces.front().closed = true;
    } else if (pieces.size() > 1 && !out.streamlines.empty() && !pieces.front().points.empty()) {
      // The first and last pieces meet across angle 0 if the first and last streamlines both reach r.
      const Streamline& first = out.streamlines.front();
      const Streamline& last = out.streamlines.back();
      if (offset(first) + first.length() >= r && offset(last) + last.length() >= r) {
        pieces.back().points.insert(pieces.back().points.end(), pieces.front().points.begin(), pieces.front().points.end());
        pieces.erase(pieces.begin());
      }
    }
    out.contours.push_back(std::move(pieces));
  }
  return out;
}

}  // namespace dirfield

#endif  // DIRFIELD_ISO_CONTOURS_H
