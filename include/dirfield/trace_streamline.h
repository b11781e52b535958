// dirfield: streamlines on the point-set surface, the paper's "travel on the surface".
//
//   dirfield::Field_sampler sample(graph, field);
//   dirfield::MLS_projection project(graph, field.normals());
//   dirfield::Streamline s = dirfield::trace_streamline(sample, project, start,
//       dirfield::parameters::step_length(e).integrator(dirfield::Integrator::rk4).discontinuities(ds));
//
// The field comes from a model of FieldSampler (its page is in Field_sampler.h), such as `Field_sampler`.
// From the projection of `start`, steps of length e (`step_length`, default a quarter of the sampler's
// radius) along the field (`backward(true)`: against it), each projected back onto the surface by the
// SurfaceProjection (see Surface_projection.h): `Integrator::euler` (the paper: x' = P(x + e v(x))) or
// `Integrator::rk4` (the classical fourth-order scheme, every stage projected). For line and cross fields
// the direction is, at each step, the one of the N nearest the direction of travel. Tracing ends when
//  - the streamline enters the sphere of one of the `discontinuities` (`Streamline::discontinuity` says which;
//    a sphere the start lies in counts once the streamline has left it),
//  - the surface ends (the projection finds no samples: a border or a hole),
//  - the field vanishes or turns by more than 90 degrees in one step (a singularity),
//  - it comes back within e / 2 of its start after going at least 2 e away (a closed loop; the start is
//    appended to close it), or
//  - its length reaches `maximum_length` (default 10,000 steps).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_TRACE_STREAMLINE_H
#define DIRFIELD_TRACE_STREAMLINE_H

#include <dirfield/Discontinuity.h>
#include <dirfield/Field_sampler.h>
#include <dirfield/Surface_projection.h>
#include <dirfield/errors.h>
#include <dirfield/parameters.h>

#include <cmath>
#include <optional>
#include <vector>

namespace dirfield {

/// How `trace_streamline` steps (named parameter `integrator`): `euler`, the paper's x' = P(x + e v(x))
/// (default), or `rk4`, the classical fourth-order scheme with every stage projected onto the surface.
enum class Integrator { euler, rk4 };

/// Why a streamline ended.
enum class Streamline_end { discontinuity, left_surface, singularity, closed_loop, maximum_length };

/// Why a streamline ended, in words, for messages.
/// \param end the reason
/// \returns a static string such as "left the surface"
inline const char* to_string(Streamline_end end) {
  switch (end) {
    case Streamline_end::discontinuity: return "discontinuity";
    case Streamline_end::left_surface: return "left the surface";
    case Streamline_end::singularity: return "singularity";
    case Streamline_end::closed_loop: return "closed loop";
    case Streamline_end::maximum_length: return "maximum length";
  }
  return "";
}

/// A streamline traced on the surface by `trace_streamline`: a polyline with the surface normals at its
/// points, and why it ended.
struct Streamline {
  std::vector<Point> points;    ///< on the surface, the projected start first
  std::vector<Vector> normals;  ///< the surface normals there
  std::vector<double> arc_length;         ///< from the start, along the polyline
  Streamline_end end = Streamline_end::left_surface;  ///< why tracing ended
  int discontinuity = -1;                 ///< with Streamline_end::discontinuity: its index in `discontinuities`

  /// \returns the length of the polyline (0 if it is empty)
  double length() const { return arc_length.empty() ? 0 : arc_length.back(); }
};

/// Traces the streamline of the field from `start_point`, steps along the field each projected back onto
/// the surface. For a line or cross field each step follows the one of the N directions nearest the
/// direction of travel. Tracing ends where the streamline enters one of the `discontinuities`, leaves the
/// surface (the projection finds no samples), meets a singularity (the field vanishes or turns by more than
/// 90 degrees in one step), closes a loop (back within half a step of its start after going two steps away;
/// the start is appended) or reaches `maximum_length`.
///
/// \tparam FieldSampler a model of \ref FieldSampler
/// \tparam SurfaceProjection a model of \ref SurfaceProjection
/// \tparam StartPoint a `Point_3` of any CGAL kernel (converted to double precision)
/// \tparam NamedParameters a sequence of named parameters
/// \param sample the field
/// \param project the projection onto the surface
/// \param start_point where to start; the streamline starts at its projection
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{step_length}
///     \cgalParamDescription{e, the length of a step before its projection}
///     \cgalParamType{`double`, positive and finite}
///     \cgalParamDefault{`sample.radius() / 4`}
///   \cgalParamNEnd
///   \cgalParamNBegin{integrator}
///     \cgalParamDescription{the scheme of a step: the paper's Euler step or the classical fourth-order
///       Runge-Kutta scheme, every stage projected}
///     \cgalParamType{`Integrator`}
///     \cgalParamDefault{`Integrator::euler`}
///   \cgalParamNEnd
///   \cgalParamNBegin{backward}
///     \cgalParamDescription{whether to travel against the field (for a vector field; a line or cross field
///       has no sign)}
///     \cgalParamType{`bool`}
///     \cgalParamDefault{`false`}
///   \cgalParamNEnd
///   \cgalParamNBegin{maximum_length}
///     \cgalParamDescription{tracing ends once the streamline is this long}
///     \cgalParamType{`double`, nonnegative}
///     \cgalParamDefault{10,000 steps: `10000 * step_length`}
///   \cgalParamNEnd
///   \cgalParamNBegin{discontinuities}
///     \cgalParamDescription{tracing ends where the streamline enters the sphere of one of them (a sphere
///       the start lies in once the streamline has left it)}
///     \cgalParamType{`std::vector<Discontinuity>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the streamline and why it ended; an empty streamline (ending with
///   `Streamline_end::left_surface`) if `start_point` is not near the surface
/// \throws Invalid_input if `step_length` is not positive and finite or `maximum_length` is negative
template <class FieldSampler, class SurfaceProjection, class StartPoint,
          class NamedParameters = parameters::Default_named_parameters>
Streamline trace_streamline(const FieldSampler& sample, const SurfaceProjection& project, const StartPoint& start_point,
                            const NamedParameters& np = parameters::default_values()) {
  const double e = parameters::value_or(np, internal_np::step_length, sample.radius() / 4);
  const Integrator integrator = parameters::value_or(np, internal_np::integrator, Integrator::euler);
  const double sign = parameters::value_or(np, internal_np::backward, false) ? -1. : 1.;
  const double maximum = parameters::value_or(np, internal_np::maximum_length, 10000 * e);
  const std::vector<Discontinuity> discontinuities =
      parameters::value_or(np, internal_np::discontinuities, std::vector<Discontinuity>());
  if (!(e > 0) || !std::isfinite(e)) throw Invalid_input("trace_streamline: step_length must be positive");
  if (!(maximum >= 0)) throw Invalid_input("trace_streamline: maximum_length must not be negative");

  const Point start = internal::to_work_point(start_point);
  Streamline line;
  const auto inside = [&](const Point& p, std::size_t i) {
    return CGAL::squared_distance(p, discontinuities[i].center) <= discontinuities[i].radius * discontinuities[i].radius;
  };
  const auto add = [&](const Surface_point& s) {
    line.arc_length.push_back(line.points.empty() ? 0 : line.length() + std::sqrt(CGAL::squared_distance(s.point, line.points.back())));
    line.points.push_back(s.point);
    line.normals.push_back(s.normal);
  };
  const std::optional<Surface_point> first = project(start);
  if (!first) return line;  // not near the surface
  add(*first);
  // The field where the streamline is, signed for travel, aligned with `along` (zero at the start).
  const auto velocity = [&](const Surface_point& s, const Vector& along) {
    const Vector v = sample(s.point, s.normal, along);
    return along == CGAL::NULL_VECTOR || sample.symmetry() == 1 ? v * sign : v;
  };
  Vector travel = CGAL::NULL_VECTOR;
  bool went_away = false;
  // The spheres the start lies in do not stop the streamline until it has left them.
  std::vector<std::uint8_t> armed(discontinuities.size());
  for (Surface_point here = *first;;) {
    for (std::size_t i = 0; i != discontinuities.size(); ++i) {
      const bool in = inside(here.point, i);
      if (in && armed[i]) {
        line.discontinuity = int(i);
        line.end = Streamline_end::discontinuity;
        return line;
      }
      armed[i] = armed[i] || !in;
    }
    if (line.length() >= maximum) {
      line.end = Streamline_end::maximum_length;
      return line;
    }
    const Vector k1 = velocity(here, travel);
    if (k1 == CGAL::NULL_VECTOR || (travel != CGAL::NULL_VECTOR && k1 * travel < 0)) {
      line.end = Streamline_end::singularity;
      return line;
    }
    std::optional<Surface_point> next;
    if (integrator == Integrator::euler) {
      next = project(here.point + k1 * e);
    } else {  // classical RK4, each stage evaluated on the surface
      const auto stage = [&](const Vector& k, double h) -> Vector {
        const std::optional<Surface_point> s = project(here.point + k * h);
        return s ? velocity(*s, k1) : CGAL::NULL_VECTOR;
      };
      const Vector k2 = stage(k1, e / 2);
      const Vector k3 = k2 == CGAL::NULL_VECTOR ? k2 : stage(k2, e / 2);
      const Vector k4 = k3 == CGAL::NULL_VECTOR ? k3 : stage(k3, e);
      if (k4 == CGAL::NULL_VECTOR) {
        line.end = Streamline_end::singularity;
        return line;
      }
      next = project(here.point + (k1 + k2 * 2 + k3 * 2 + k4) * (e / 6));
    }
    if (!next) {
      line.end = Streamline_end::left_surface;
      return line;
    }
    const Vector moved = next->point - here.point;
    if (!(moved.squared_length() > 0)) {
      line.end = Streamline_end::singularity;
      return line;
    }
    travel = moved / std::sqrt(moved.squared_length());
    add(*next);
    here = *next;
    const double from_start = CGAL::squared_distance(here.point, line.points.front());
    went_away = went_away || from_start > 4 * e * e;
    if (went_away && from_start < e * e / 4) {
      add(Surface_point{line.points.front(), line.normals.front()});
      line.end = Streamline_end::closed_loop;
      return line;
    }
  }
}

}  // namespace dirfield

#endif  // DIRFIELD_TRACE_STREAMLINE_H
