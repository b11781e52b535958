// dirfield: fans of streamlines from the sources, traced once, giving polar coordinates anywhere on the
// surface and the point at given coordinates (what a map between surfaces needs, see Surface_map.h).
//
//   dirfield::Field_sampler sample(graph, field);
//   dirfield::MLS_projection project(graph, field.normals());
//   dirfield::Streamline_fan fan(sample, project, dirfield::parameters::discontinuities(ds));
//   dirfield::Fan_coordinates c = fan.locate(p);                  // p's source, sink, theta, t
//   std::optional<dirfield::Surface_point> q = fan.point_at(c);   // back onto the surface
//
// From each source, streamlines leave the circle of its radius around its center's projection (the
// discontinuities are re-centered there, so that every sphere meets the surface in a circle of its radius)
// at `fan_angles` (default 64) equal angles and run forward with trace_streamline's named parameters
// (`Integrator::rk4` unless `integrator` says otherwise). A streamline's angle coordinate theta is read
// where it crosses the reading circle about the center, in the frame polar_parameterization.h uses: at
// three times the source's radius, or at its radius plus twice the sampler's if that is farther. Not at
// the rim: there the discretization error of the field around the constrained disc is magnified by
// 1 / distance. In units of the radius: where the other discontinuities bend the streamlines, two surfaces
// agree on the angles only where they read them at the same share of the way, and a reading circle at a
// fixed distance (the sampler's radius, which follows each sampling) lies at different shares on two
// samplings. Its progress runs from 0 where it
// leaves the source's sphere to 1 where it enters a sink's: the fraction of its length, or, given a scalar
// that grows along the streamlines (`line_progress`, a callable `double(const Point&)` such as a
// Scalar_sampler of the harmonic potential), that scalar, mapped affinely per source and sink to 0 and 1
// at the rims' means and corrected near the ends to be exactly 0 and 1 on each streamline.
// Where two neighbors end at different sinks (or one at none), or their points at equal progress lie
// farther apart than `fan_spacing` (default a quarter of the sampler's radius), a streamline is added at
// the middle start angle, until neighbors are less than 1e-5 radians apart; `maximum_fan_lines` (default
// `default_maximum_fan_lines`, far more than smooth fields need) bounds the total, and `complete()` says
// whether refinement finished within it. CGAL's `callback`
// is called after every few dozen streamlines with the share of that bound traced; when it returns false
// the refinement stops there (`cancelled()`). A source's
// `sectors` are its runs of streamlines that reach one sink; one narrower than 1e-3 rad (streamlines that
// passed a saddle within the tracing's noise) is shared by its neighbors.
//
// `locate(p)` answers without tracing from p: inside a source's sphere, the angle coordinate of the
// streamlines leaving beside p's own angle, and its distance; inside a sink's sphere, p's angle about the
// sink and the source angle of the fan streamline entering the sink there (interpolated); elsewhere the
// two fan streamlines beside p, interpolated by p's lateral distances from them. A point with no fan
// streamline within the sampler's radius plus the spacing, or whose streamlines reach no sink, gets
// `Fan_region::none`. `point_at` is the inverse, projected onto the surface. The fan keeps references to
// the sampler, the projection and the progress scalar; they must outlive it.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_STREAMLINE_FAN_H
#define DIRFIELD_STREAMLINE_FAN_H

#include <dirfield/Discontinuity.h>
#include <dirfield/Surface_projection.h>
#include <dirfield/errors.h>
#include <dirfield/internal/search/Point_tree.h>
#include <dirfield/internal/field/Polar_frame.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/parameters.h>
#include <dirfield/trace_streamline.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

namespace dirfield {

/// The default of `maximum_fan_lines`: how many streamlines a fan traces at most, over all its sources.
constexpr std::size_t default_maximum_fan_lines = 20000;

/// Where a point lies: inside a source's sphere, on the way from a source to a sink, inside a sink's
/// sphere, or nowhere the fan reaches.
enum class Fan_region { none, source, way, sink };

/// A point's polar coordinates in a fan.
struct Fan_coordinates {
  Fan_region region = Fan_region::none;  ///< where the point lies; `Fan_region::none`: it has no coordinates
  ///@{
  int source = -1, sink = -1;  ///< indices in the discontinuities (-1: none)
  ///@}
  double theta = 0;            ///< the angle at the source, in [0, 2 pi)
  double t = 0;                ///< distance from the source's center / (that + distance to the sink's), along the way
  /// In a source's or sink's sphere: the distance to its center / its radius. On the way: the progress
  /// along the streamline between the two spheres (`Fan_line::progress`: the fraction of its length, or of
  /// the growth of the fan's progress scalar).
  double along = 0;
  double sink_angle = 0;  ///< in a sink's sphere: the angle about the sink's center (in its own frame)
};

/// One streamline of a fan, from the circle around its source to where it enters a sink's sphere.
struct Fan_line {
  double start_angle = 0;  ///< the angle about the source's center where it leaves the source's sphere
  double theta = 0;        ///< its angle coordinate: about the source's center where it crosses the reading circle
  int sink = -1;     ///< the sink it reaches, or -1
  Streamline streamline;  ///< the traced streamline; one that reaches a sink ends on its sphere
  double up = 0;          ///< from the source's center to the start, straight
  double down = 0;        ///< from the end to the sink's center, straight
  double sink_angle = 0;  ///< where it enters the sink's sphere, about the sink's center

  /// Per vertex, from 0 at the start to 1 at the end, never decreasing: the fraction of the length, or of
  /// the growth of the fan's `progress` scalar.
  std::vector<double> progress;

  /// \returns the length from the source's center to the sink's: `up` plus the streamline's length plus
  ///   `down`
  double total() const { return up + streamline.length() + down; }
  /// The polar coordinate t at a progress.
  /// \param along a progress in [0, 1] (clamped)
  /// \returns the distance from the source's center to the point at progress `along`, along the line,
  ///   divided by `total()` (0 if that is 0)
  double t(double along) const {
    const auto [j, u] = segment(along);
    const auto& s = streamline.arc_length;
    return total() > 0 ? (up + (j == 0 ? 0 : s[j - 1] + (s[j] - s[j - 1]) * u)) / total() : 0;
  }
  /// \param along a progress in [0, 1] (clamped) \pre the streamline is not empty
  /// \returns the point at progress `along` (linear between the vertices)
  Point at(double along) const {
    const auto [j, u] = segment(along);
    if (j == 0) return streamline.points.front();
    return streamline.points[j - 1] + (streamline.points[j] - streamline.points[j - 1]) * u;
  }
  /// Where a progress lies on the polyline.
  /// \param along a progress in [0, 1] (clamped)
  /// \returns (j, u): `along` lies at share u of the way from vertex j - 1 to vertex j (j = 0: at the start)
  std::pair<std::size_t, double> segment(double along) const {
    const double target = std::clamp(along, 0., 1.);
    std::size_t j = std::size_t(std::lower_bound(progress.begin(), progress.end(), target) - progress.begin());
    if (j == 0 || progress.size() < 2) return {0, 0.};
    if (j == progress.size()) return {j - 1, 1.};  // the last vertex
    return {j, progress[j] > progress[j - 1] ? (target - progress[j - 1]) / (progress[j] - progress[j - 1]) : 0.};
  }
};

/// A sector of a source's fan: the streamlines from angle `begin` counter-clockwise to `end` all reach
/// `sink` (the whole circle when a source has one sector; then begin == end == 0).
struct Fan_sector {
  int sink = -1;  ///< the sink the sector's streamlines reach (its index in the discontinuities)
  ///@{
  double begin = 0, end = 0;  ///< the angle coordinates (theta) it spans, counter-clockwise, in [0, 2 pi)
  ///@}
};

namespace internal {

/// b - a in [0, 2 pi).
inline double ccw_angle(double a, double b) {
  const double d = std::fmod(b - a, 2 * M_PI);
  return d < 0 ? d + 2 * M_PI : d;
}
inline double normalized_angle(double a) { return ccw_angle(0, a); }
/// The angle at share w of the shorter way from a to b.
inline double angle_between(double a, double b, double w) {
  const double d = ccw_angle(a, b);
  return normalized_angle(a + (d > M_PI ? d - 2 * M_PI : d) * w);
}

}  // namespace internal

/// Fans of streamlines from the sources, traced once: the polar coordinates (`Fan_coordinates`) of any point
/// on the surface, and the point at given coordinates, which is what a map between surfaces needs.
/// \tparam FieldSampler a model of \ref FieldSampler
/// \tparam SurfaceProjection a model of \ref SurfaceProjection
template <class FieldSampler, class SurfaceProjection>
class Streamline_fan {
 public:
  using Point = dirfield::Point;    ///< the library's 3D point type
  using Vector = dirfield::Vector;  ///< the library's 3D vector type
  /// Neighbors closer in angle than this are not split further (the resolution of a separatrix).
  static constexpr double minimum_angle = 1e-5;
  /// The reading circle's radius in source radii (at least the radius plus twice the sampler's).
  static constexpr double reading_radii = 3;

  /// Traces the fans of the sources among the `discontinuities`, refined until neighbors agree (see the
  /// header comment), and indexes them for `locate`.
  ///
  /// \tparam NamedParameters a sequence of named parameters
  /// \param sample the field; it must outlive the fan
  /// \param project the projection onto the surface; it must outlive the fan
  /// \param np an optional sequence of named parameters among the ones listed below
  ///
  /// \cgalNamedParamsBegin
  ///   \cgalParamNBegin{discontinuities}
  ///     \cgalParamDescription{the sources and sinks; the fan re-centers each on its center's projection
  ///       onto the surface, and traces from the sources}
  ///     \cgalParamType{`std::vector<Discontinuity>`}
  ///     \cgalParamDefault{none (an empty fan)}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{fan_angles}
  ///     \cgalParamDescription{the number of streamlines each source starts with, at equal angles}
  ///     \cgalParamType{`std::size_t`, at least 3}
  ///     \cgalParamDefault{64}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{fan_spacing}
  ///     \cgalParamDescription{neighboring streamlines whose points at equal progress lie farther apart
  ///       than this get a streamline between them}
  ///     \cgalParamType{`double`, positive and finite}
  ///     \cgalParamDefault{`sample.radius() / 4`}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{maximum_fan_lines}
  ///     \cgalParamDescription{the number of streamlines traced at most, over all sources; refinement stops
  ///       there (`complete()` is then false)}
  ///     \cgalParamType{`std::size_t`}
  ///     \cgalParamDefault{`default_maximum_fan_lines` (20,000)}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{line_progress}
  ///     \cgalParamDescription{a scalar that grows along the streamlines (such as a `Scalar_sampler` of the
  ///       harmonic potential): progress is measured by it, mapped per source and sink onto [0, 1]; it is
  ///       copied into the fan (an object passed by `std::cref` must outlive the fan)}
  ///     \cgalParamType{a callable `double(const dirfield::Point&)`}
  ///     \cgalParamDefault{none: progress is the fraction of each streamline's length}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{integrator}
  ///     \cgalParamDescription{as in `trace_streamline`}
  ///     \cgalParamType{`Integrator`}
  ///     \cgalParamDefault{`Integrator::rk4`}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{step_length}
  ///     \cgalParamDescription{as in `trace_streamline`}
  ///     \cgalParamType{`double`, positive and finite}
  ///     \cgalParamDefault{`sample.radius() / 4`}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{maximum_length}
  ///     \cgalParamDescription{as in `trace_streamline` (the streamlines always run forward: `backward` is
  ///       not read)}
  ///     \cgalParamType{`double`, nonnegative}
  ///     \cgalParamDefault{`10000 * step_length`}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{callback}
  ///     \cgalParamDescription{called on this thread after every 32 streamlines with the share of
  ///       `maximum_fan_lines` traced; returning false stops the refinement (`cancelled()`)}
  ///     \cgalParamType{`std::function<bool(double)>`}
  ///     \cgalParamDefault{none}
  ///   \cgalParamNEnd
  /// \cgalNamedParamsEnd
  ///
  /// \throws Invalid_input if `fan_spacing` is not positive and finite, `fan_angles` is below 3, a
  ///   discontinuity's center is not near the surface or its reference direction is normal to it, or
  ///   `trace_streamline` throws
  template <class NamedParameters = parameters::Default_named_parameters>
  Streamline_fan(const FieldSampler& sample, const SurfaceProjection& project,
                 const NamedParameters& np = parameters::default_values())
      : sample_(&sample), project_(&project) {
    discontinuities_ = parameters::value_or(np, internal_np::discontinuities, std::vector<Discontinuity>());
    spacing_ = parameters::value_or(np, internal_np::fan_spacing, sample.radius() / 4);
    reading_margin_ = 2 * sample.radius();
    if constexpr (!parameters::is_default_parameter<NamedParameters, internal_np::line_progress_t>::value)
      progress_ = parameters::get_parameter(np, internal_np::line_progress);
    const std::size_t initial = parameters::value_or(np, internal_np::fan_angles, std::size_t(64));
    const std::size_t budget = parameters::value_or(np, internal_np::maximum_fan_lines, default_maximum_fan_lines);
    if (!(spacing_ > 0) || !std::isfinite(spacing_)) throw Invalid_input("Streamline_fan: fan_spacing must be positive");
    if (initial < 3) throw Invalid_input("Streamline_fan: fan_angles must be at least 3");
    for (Discontinuity& d : discontinuities_) {
      frames_.emplace_back(d, project);
      d.center = frames_.back().center;
    }
    const auto trace_np = parameters::extend(np)
                              .integrator(parameters::value_or(np, internal_np::integrator, Integrator::rk4))
                              .discontinuities(discontinuities_)
                              .backward(false);
    lines_.resize(discontinuities_.size());
    theta_offset_.assign(discontinuities_.size(), 0);
    sinks_.resize(discontinuities_.size());
    std::vector<std::pair<std::size_t, double>> wanted;  // (source, angle)
    for (std::size_t i = 0; i != discontinuities_.size(); ++i)
      if (is_source(i))
        for (std::size_t m = 0; m != initial; ++m) wanted.emplace_back(i, 2 * M_PI * double(m) / double(initial));
    const std::function<bool(double)> callback = parameters::progress_callback(np);
    std::size_t total = 0;
    while (!wanted.empty()) {
      if (total + wanted.size() > budget) {
        wanted.resize(budget - std::min(budget, total));
        complete_ = false;
      }
      // In chunks, the callback asked between them (on this thread): a chunk of a few dozen streamlines
      // takes a fraction of a second even on one core, and the lines do not depend on the chunking.
      constexpr std::size_t chunk = 32;
      for (std::size_t first = 0; first < wanted.size() && !cancelled_; first += chunk) {
        const std::size_t last = std::min(wanted.size(), first + chunk);
        std::vector<Fan_line> traced(last - first);
        internal::for_each_block<CGAL::Parallel_if_available_tag>(
            traced.size(), 1, [&](std::size_t, std::size_t begin, std::size_t end) {
              for (std::size_t k = begin; k != end; ++k)
                traced[k] = trace(wanted[first + k].first, wanted[first + k].second, trace_np);
            });
        total += traced.size();
        for (std::size_t k = 0; k != traced.size(); ++k) lines_[wanted[first + k].first].push_back(std::move(traced[k]));
        cancelled_ = callback && !callback(std::min(1., double(total) / double(budget)));
      }
      complete_ = complete_ && !cancelled_;
      wanted.clear();
      for (auto& lines : lines_)
        std::sort(lines.begin(), lines.end(), [](const Fan_line& a, const Fan_line& b) { return a.start_angle < b.start_angle; });
      if (!complete_) break;
      for (std::size_t i = 0; i != lines_.size(); ++i) {
        const auto& lines = lines_[i];
        for (std::size_t k = 0; k != lines.size(); ++k) {
          const Fan_line &a = lines[k], &b = lines[(k + 1) % lines.size()];
          const double gap = lines.size() == 1 ? 2 * M_PI : internal::ccw_angle(a.start_angle, b.start_angle);
          if (gap > 2 * minimum_angle && should_split(a, b))
            wanted.emplace_back(i, internal::normalized_angle(a.start_angle + gap / 2));
        }
      }
    }
    for (std::size_t i = 0; i != lines_.size(); ++i) read_angles(i);
    if (progress_) {
      rescale_progress();
    }
    for (std::size_t i = 0; i != lines_.size(); ++i)
      if (!lines_[i].empty())
        theta_offset_[i] = std::size_t(std::min_element(lines_[i].begin(), lines_[i].end(), [](const Fan_line& a, const Fan_line& b) {
                                         return a.theta < b.theta;
                                       }) - lines_[i].begin());
    index();
  }

  Streamline_fan(const Streamline_fan&) = delete;
  Streamline_fan& operator=(const Streamline_fan&) = delete;
  /// Moves a fan.
  Streamline_fan(Streamline_fan&&) = default;
  /// Move-assigns a fan. \returns `*this`
  Streamline_fan& operator=(Streamline_fan&&) = default;

  /// \returns the discontinuities, re-centered on the surface, in the order given
  const std::vector<Discontinuity>& discontinuities() const { return discontinuities_; }
  /// \param i an index in `discontinuities()` \pre `i < discontinuities().size()`
  /// \returns whether discontinuity `i` is a source (else a sink)
  bool is_source(std::size_t i) const { return discontinuities_[i].kind == Discontinuity::Kind::source; }
  /// \param source an index in `discontinuities()` \pre `source < discontinuities().size()`
  /// \returns the streamlines of `source` in the order of their start angles (none for a sink)
  const std::vector<Fan_line>& lines(std::size_t source) const { return lines_[source]; }
  /// \returns the number of streamlines, over all sources
  std::size_t number_of_lines() const {
    std::size_t n = 0;
    for (const auto& lines : lines_) n += lines.size();
    return n;
  }
  /// \returns whether refinement finished within `maximum_fan_lines`
  bool complete() const { return complete_; }
  /// \returns whether the `callback` stopped the refinement (the fan is then not complete either)
  bool cancelled() const { return cancelled_; }
  /// \returns whether some source's angle coordinates are the angles on its rim, its streamlines' readings
  ///   on the reading circle being inconsistent (they do not turn once around the source)
  bool angles_read_at_rim() const { return angles_at_rim_; }
  /// \returns the `fan_spacing`: neighbors farther apart than this at equal progress got a streamline
  ///   between them
  double spacing() const { return spacing_; }
  /// \returns the radius of the field sampler's support, the scale of the field's resolution
  double sampler_radius() const { return sample_->radius(); }
  /// \returns the surface projection the fan was built with
  const SurfaceProjection& projection() const { return *project_; }

  /// A source's sectors in angle order, from the streamlines that reach a sink (the others are skipped:
  /// where they leave, the neighbors' sectors meet). A sector narrower than `minimum_sector_angle` is
  /// shared by its neighbors.
  /// \param source an index in `discontinuities()` \pre `source < discontinuities().size()`
  /// \returns the sectors: none if no streamline of `source` reaches a sink, one (the whole circle, begin
  ///   and end 0) if all reach one sink
  std::vector<Fan_sector> sectors(std::size_t source) const {
    std::vector<const Fan_line*> reaching;
    for (const Fan_line& l : lines_[source])
      if (l.sink >= 0) reaching.push_back(&l);
    std::vector<Fan_sector> out;
    if (reaching.empty()) return out;
    // Rotate so that a run of equal sinks starts at index 0.
    std::size_t first = 0;
    while (first != reaching.size() && reaching[first]->sink == reaching[(first + reaching.size() - 1) % reaching.size()]->sink) ++first;
    if (first == reaching.size()) return {Fan_sector{reaching.front()->sink, 0, 0}};
    std::rotate(reaching.begin(), reaching.begin() + std::ptrdiff_t(first), reaching.end());
    const auto middle = [](const Fan_line* a, const Fan_line* b) {
      return internal::normalized_angle(a->theta + internal::ccw_angle(a->theta, b->theta) / 2);
    };
    for (std::size_t k = 0; k != reaching.size(); ++k) {
      const Fan_line* next = reaching[(k + 1) % reaching.size()];
      if (out.empty() || reaching[k]->sink != out.back().sink) out.push_back({reaching[k]->sink, 0, 0});
      if (next->sink != reaching[k]->sink) out.back().end = middle(reaching[k], next);
    }
    for (std::size_t s = 0; s != out.size(); ++s) out[s].begin = out[(s + out.size() - 1) % out.size()].end;
    // A sector narrower than minimum_sector_angle is streamlines that passed a saddle within the tracing's
    // noise (they alternate between its two sinks), not a way to a sink of its own: its neighbors share it.
    while (out.size() > 1) {
      const auto width = [&](std::size_t s) { return internal::ccw_angle(out[s].begin, out[s].end); };
      std::size_t narrow = 0;
      for (std::size_t s = 1; s != out.size(); ++s)
        if (width(s) < width(narrow)) narrow = s;
      if (width(narrow) >= minimum_sector_angle) break;
      const std::size_t before = (narrow + out.size() - 1) % out.size(), after = (narrow + 1) % out.size();
      if (out[before].sink == out[after].sink) {  // before, narrow, after become one sector
        if (before == after) return {Fan_sector{out[before].sink, 0, 0}};
        out[before].end = out[after].end;
        out.erase(out.begin() + std::ptrdiff_t(std::max(narrow, after)));
        out.erase(out.begin() + std::ptrdiff_t(std::min(narrow, after)));
        if (out.size() == 1) return {Fan_sector{out.front().sink, 0, 0}};
      } else {  // the neighbors meet in its middle
        const double middle_angle = internal::normalized_angle(out[narrow].begin + width(narrow) / 2);
        out[before].end = out[after].begin = middle_angle;
        out.erase(out.begin() + std::ptrdiff_t(narrow));
      }
    }
    return out;
  }

  /// Sectors narrower than this (radians) are merged into their neighbors (see `sectors`).
  static constexpr double minimum_sector_angle = 1e-3;

  /// The saddle that source i's separatrix at angle theta (a sector boundary, see `sectors`) runs into:
  /// where the nearest fan streamlines on either side of theta that reach a sink (two different sinks)
  /// have parted by twice the fan spacing at equal progress, their midpoint, projected onto the surface.
  /// Past a saddle its two outgoing separatrices leave in opposite directions, and points at equal
  /// progress lie symmetrically on them, so the midpoint is the saddle up to their curvature.
  /// \param source an index in `discontinuities()` \param theta an angle coordinate of `source`, in
  ///   [0, 2 pi) \pre `source < discontinuities().size()`
  /// \returns the saddle on the surface; nothing if both streamlines reach the same sink, or they never part
  std::optional<Surface_point> saddle_at(std::size_t source, double theta) const {
    const Bracket near = bracket(source, theta);
    if (!near.a) return std::nullopt;
    const Fan_line *a, *b;  // not structured bindings: the lambda below captures them
    std::tie(a, b) = nearest_beside(source, near, [](int sink) { return sink >= 0; });
    if (!a || !b || a->sink == b->sink) return std::nullopt;
    const double parted = 2 * spacing_;
    const auto gap = [&](double along) { return std::sqrt(CGAL::squared_distance(a->at(along), b->at(along))) - parted; };
    // The first of a's vertices where they have parted, then bisection on the progress before it.
    const auto& progress = a->progress;
    std::size_t v = 0;
    while (v != progress.size() && gap(progress[v]) <= 0) ++v;
    if (v == 0 || v == progress.size()) return std::nullopt;
    double low = progress[v - 1], high = progress[v];
    for (int step = 0; step != 30; ++step) {
      const double middle = (low + high) / 2;
      (gap(middle) > 0 ? high : low) = middle;
    }
    const Point pa = a->at(high), pb = b->at(high);
    return (*project_)(pa + (pb - pa) / 2);
  }

  /// A point's polar coordinates, without tracing from it (see the header comment).
  /// \param p a point on (or near) the surface
  /// \returns its coordinates; region `Fan_region::none` if no fan streamline that reaches a sink lies
  ///   within the sampler's radius plus the spacing
  Fan_coordinates locate(const Point& p) const {
    Fan_coordinates c;
    for (std::size_t i = 0; i != discontinuities_.size(); ++i) {
      const double d = frames_[i].distance(p), r = discontinuities_[i].radius;
      if (d > r) continue;
      c.along = d / r;
      if (is_source(i)) {
        c.region = Fan_region::source;
        c.source = int(i);
        const auto [a, b, w] = bracket(i, frames_[i].angle(p), true);
        if (!a) return Fan_coordinates{};
        c.theta = internal::angle_between(a->theta, b->theta, w);
        c.sink = w < 0.5 || b->sink < 0 ? a->sink : b->sink;
        c.t = d / (a->total() * (1 - w) + b->total() * w);
      } else {
        c.region = Fan_region::sink;
        c.sink = int(i);
        c.sink_angle = frames_[i].angle(p);
        const auto entry = source_angle_at_sink(i, c.sink_angle);
        if (!entry) return Fan_coordinates{};
        c.source = entry->first;
        c.theta = entry->second;
        const auto [a, b, w] = bracket(std::size_t(c.source), c.theta);
        c.t = 1 - d / (a->total() * (1 - w) + b->total() * w);
      }
      return c;
    }
    if (!tree_) return c;
    std::vector<std::pair<std::uint32_t, double>> nearest;
    tree_->nearest(p, 1, nearest);
    if (nearest.empty()) return c;
    const std::size_t source = line_of_vertex_[nearest.front().first].first;
    const auto& lines = lines_[source];
    const std::size_t n = lines.size();
    // The nearest vertex's line need not be the nearest line: walk to it across the neighbors.
    std::size_t k = line_of_vertex_[nearest.front().first].second;
    Foot foot = nearest_point(lines[k], p, vertex_index_[nearest.front().first]);
    for (std::size_t steps = 0; steps != n; ++steps) {
      bool moved = false;
      for (const std::size_t j : {(k + 1) % n, (k + n - 1) % n}) {
        const Foot f = nearest_point(lines[j], p, guess_vertex(lines[j], foot.along));
        if (f.distance < foot.distance) {
          k = j, foot = f, moved = true;
          break;
        }
      }
      if (!moved) break;
    }
    // A streamline that reaches no sink (it stopped at a saddle, say) gives no coordinates: the nearest of
    // the few beside it that do, if any is near.
    if (lines[k].sink < 0) {
      const std::size_t beside = std::min<std::size_t>(8, n / 2);
      std::size_t best = k;
      Foot best_foot;
      best_foot.distance = std::numeric_limits<double>::infinity();
      for (std::size_t d = 1; d <= beside; ++d)
        for (const std::size_t j : {(k + d) % n, (k + n - d) % n}) {
          if (lines[j].sink < 0) continue;
          const Foot f = nearest_point(lines[j], p, guess_vertex(lines[j], foot.along));
          if (f.distance < best_foot.distance) best = j, best_foot = f;
        }
      k = best;
      foot = best_foot;
    }
    const Fan_line& line = lines[k];
    if (line.sink < 0 || foot.distance > sample_->radius() + spacing_) return c;
    // The neighbor on p's side of the line, and p's share of the way to it by the two lateral distances.
    const auto lateral = [&](const Foot& f) { return (p - f.point) * CGAL::cross_product(f.normal, f.tangent); };
    const double offset = lateral(foot);
    double share = 0;
    const Fan_line* other = nullptr;
    double other_along = foot.along;
    for (const std::size_t j : {(k + 1) % n, (k + n - 1) % n}) {
      if (j == k) continue;
      const Foot f = nearest_point(lines[j], p, guess_vertex(lines[j], foot.along));
      const double their = (f.point - foot.point) * CGAL::cross_product(foot.normal, foot.tangent);
      if (their == 0 || (their > 0) != (offset > 0)) continue;
      other = &lines[j];
      other_along = f.along;
      const double mine = std::abs(offset), theirs = std::abs(lateral(f));
      share = mine + theirs > 0 ? mine / (mine + theirs) : 0;
      break;
    }
    c.region = Fan_region::way;
    c.source = int(source);
    c.sink = line.sink;
    if (!other || other->sink != line.sink) {  // beside a separatrix (or the only line): the nearest line's values
      c.theta = line.theta;
      c.along = foot.along;
      c.t = line.t(foot.along);
      return c;
    }
    c.theta = internal::angle_between(line.theta, other->theta, share);
    c.along = foot.along * (1 - share) + other_along * share;
    c.t = line.t(foot.along) * (1 - share) + other->t(other_along) * share;
    return c;
  }

  /// The inverse of `locate`: the point at given coordinates, projected onto the surface.
  /// \param c coordinates in this fan: the region, the source (in a source's sphere and on the way) and the
  ///   sink (on the way and in a sink's sphere), theta or `sink_angle`, and `along`
  /// \pre the indices in `c` are those of discontinuities of the kinds the region says
  /// \returns the point and the surface normal there; nothing for `Fan_region::none`, where no fan
  ///   streamline of the source reaches the sink, or where the projection finds no surface
  std::optional<Surface_point> point_at(const Fan_coordinates& c) const {
    switch (c.region) {
      case Fan_region::none: return std::nullopt;
      case Fan_region::source: {
        const std::size_t i = std::size_t(c.source);
        const auto [a, b, w] = bracket(i, c.theta);
        if (!a) return std::nullopt;
        const double start = internal::angle_between(a->start_angle, b->start_angle, w);
        return (*project_)(frames_[i].point(start, c.along * discontinuities_[i].radius));
      }
      case Fan_region::sink: {
        const std::size_t j = std::size_t(c.sink);
        return (*project_)(frames_[j].point(c.sink_angle, c.along * discontinuities_[j].radius));
      }
      case Fan_region::way: break;
    }
    const auto [a, b, w] = bracket_to(std::size_t(c.source), c.theta, c.sink);
    if (!a) return std::nullopt;
    return (*project_)(a->at(c.along) + (b->at(c.along) - a->at(c.along)) * w);
  }

  /// Where the fan streamline of a source at an angle coordinate that reaches a sink enters it.
  /// \param source the source's index in `discontinuities()` \param sink the sink's index
  /// \param theta the angle coordinate at the source, in [0, 2 pi)
  /// \pre both indices are below `discontinuities().size()`
  /// \returns the angle about the sink's center, interpolated between the fan streamlines beside `theta`
  ///   that reach the sink; nothing if none near does
  std::optional<double> sink_angle_of(std::size_t source, std::size_t sink, double theta) const {
    const auto [a, b, w] = bracket_to(source, theta, int(sink));
    if (!a) return std::nullopt;
    return internal::angle_between(a->sink_angle, b->sink_angle, w);
  }

  /// The source and angle coordinate of the fan streamline entering a sink at an angle.
  /// \param sink the sink's index in `discontinuities()` \param phi the angle about the sink's center
  /// \pre `sink < discontinuities().size()`
  /// \returns (source, theta), interpolated between the entries beside `phi` where they are neighbors in
  ///   one fan, else the nearer entry's; nothing if no fan streamline enters the sink
  std::optional<std::pair<int, double>> source_angle_at_sink(std::size_t sink, double phi) const {
    const auto& entries = sinks_[sink];
    if (entries.empty()) return std::nullopt;
    auto next = std::upper_bound(entries.begin(), entries.end(), phi,
                                 [](double x, const Entry& e) { return x < e.angle; });
    const Entry& b = next == entries.end() ? entries.front() : *next;
    const Entry& a = next == entries.begin() ? entries.back() : *(next - 1);
    const double span = internal::ccw_angle(a.angle, b.angle), into = internal::ccw_angle(a.angle, phi);
    const double w = span > 0 ? std::clamp(into / span, 0., 1.) : 0.;
    const auto& fan = lines_[a.source];
    const bool neighbors = a.source == b.source && (b.line == (a.line + 1) % fan.size() || a.line == (b.line + 1) % fan.size());
    if (!neighbors) {
      const Entry& e = w < 0.5 ? a : b;
      return std::pair<int, double>(int(e.source), lines_[e.source][e.line].theta);
    }
    return std::pair<int, double>(int(a.source), internal::angle_between(fan[a.line].theta, fan[b.line].theta, w));
  }

 private:
  struct Foot {
    Point point;
    Vector tangent, normal;
    double along = 0, distance = 0;
  };
  struct Entry {
    double angle;
    std::size_t source, line;
  };
  struct Bracket {
    const Fan_line *a = nullptr, *b = nullptr;
    double w = 0;  ///< theta's share of the way from a to b
  };

  template <class TraceParameters>
  Fan_line trace(std::size_t source, double start_angle, const TraceParameters& np) const {
    Fan_line line;
    line.start_angle = line.theta = start_angle;
    const internal::Polar_frame& frame = frames_[source];
    const auto start = (*project_)(frame.point(start_angle, discontinuities_[source].radius));
    if (!start) return line;
    line.streamline = trace_streamline(*sample_, *project_, start->point, np);
    const Streamline& s = line.streamline;
    if (s.points.empty()) return line;
    line.up = frame.distance(s.points.front());
    // The angle coordinate, where the streamline crosses the reading circle (linear between vertices).
    const double radius = discontinuities_[source].radius;
    const double reading = std::max(reading_radii * radius, radius + reading_margin_);
    for (std::size_t v = 1; v < s.points.size(); ++v) {
      const double d0 = frame.distance(s.points[v - 1]), d1 = frame.distance(s.points[v]);
      if (d1 < reading) continue;
      const double u = d1 > d0 ? std::clamp((reading - d0) / (d1 - d0), 0., 1.) : 1.;
      line.theta = frame.angle(s.points[v - 1] + (s.points[v] - s.points[v - 1]) * u);
      break;
    }
    if (s.end == Streamline_end::discontinuity && !is_source(std::size_t(s.discontinuity))) {
      line.sink = s.discontinuity;
      end_on_sphere(line.streamline, discontinuities_[std::size_t(s.discontinuity)]);
      const internal::Polar_frame& sink = frames_[std::size_t(s.discontinuity)];
      line.down = sink.distance(s.points.back());
      line.sink_angle = sink.angle(s.points.back());
    }
    // Progress: the fraction of the length, or the given scalar (clamped to [0, 1]), never decreasing.
    if (progress_) {
      line.progress.resize(s.points.size());
      for (std::size_t v = 0; v != s.points.size(); ++v) line.progress[v] = std::clamp(progress_(s.points[v]), 0., 1.);
    } else {
      line.progress = s.arc_length;
      for (double& x : line.progress) x = s.length() > 0 ? x / s.length() : 0;
    }
    for (std::size_t v = 1; v < line.progress.size(); ++v) line.progress[v] = std::max(line.progress[v], line.progress[v - 1]);
    return line;
  }

  /// Moves the last point of a streamline that stopped inside a sphere back onto the sphere (where the last
  /// step crossed it), so that the fraction along a line does not depend on where a step happened to end.
  static void end_on_sphere(Streamline& s, const Discontinuity& d) {
    const std::size_t n = s.points.size();
    if (n < 2) return;
    const Point &a = s.points[n - 2], &b = s.points[n - 1];
    const double da = std::sqrt(CGAL::squared_distance(a, d.center)), db = std::sqrt(CGAL::squared_distance(b, d.center));
    if (!(da > d.radius && db <= d.radius)) return;
    const double u = (da - d.radius) / (da - db);
    s.points[n - 1] = a + (b - a) * u;
    s.normals[n - 1] = s.normals[n - 2] + (s.normals[n - 1] - s.normals[n - 2]) * u;
    s.normals[n - 1] = s.normals[n - 1] / std::sqrt(s.normals[n - 1].squared_length());
    s.arc_length[n - 1] = s.arc_length[n - 2] + std::sqrt(CGAL::squared_distance(a, s.points[n - 1]));
  }

  /// Whether neighbors a and b end differently or part by more than the spacing at equal progress (checked
  /// at every vertex of both, so that no excursion of one escapes).
  bool should_split(const Fan_line& a, const Fan_line& b) const {
    if (a.sink != b.sink) return true;
    if (a.sink < 0) return false;
    for (const auto& [x, y] : {std::pair(&a, &b), std::pair(&b, &a)})
      for (std::size_t v = 0; v != x->progress.size(); ++v)
        if (CGAL::squared_distance(x->streamline.points[v], y->at(x->progress[v])) > spacing_ * spacing_) return true;
    return false;
  }

  /// The fan streamlines of a source on either side of an angle: their angle coordinate theta, or
  /// (`by_start`) the angle they leave at. Both grow in the lines' (start angle) order, theta's cycle from
  /// line theta_offset_[source] on.
  Bracket bracket(std::size_t source, double angle, bool by_start = false) const {
    const auto& lines = lines_[source];
    const std::size_t n = lines.size();
    if (n == 0) return {};
    const std::size_t offset = by_start ? 0 : theta_offset_[source];
    const auto key = [&](const Fan_line& l) { return by_start ? l.start_angle : l.theta; };
    std::size_t low = 0, high = n;  // the first line (in cycle order) past the angle
    while (low < high) {
      const std::size_t middle = (low + high) / 2;
      if (key(lines[(offset + middle) % n]) <= angle)
        low = middle + 1;
      else
        high = middle;
    }
    const Fan_line &a = lines[(offset + low + n - 1) % n], &b = lines[(offset + low) % n];
    const double span = internal::ccw_angle(key(a), key(b));
    return {&a, &b, span > 0 ? std::clamp(internal::ccw_angle(key(a), angle) / span, 0., 1.) : 0.};
  }

  /// Maps the scalar's values affinely, per source and sink, so that its mean over the starts of the
  /// source's streamlines becomes 0 and its mean over their ends at the sink 1: the spheres' rims are then
  /// where progress is 0 and 1 on every surface (on average: the scalar is not exactly constant on a rim),
  /// while streamlines between one source and sink still compare at equal values of the scalar.
  void rescale_progress() {
    std::vector<double> start(lines_.size(), 0), end(lines_.size(), 0);
    std::vector<std::size_t> starts(lines_.size(), 0), ends(lines_.size(), 0);
    for (std::size_t i = 0; i != lines_.size(); ++i)
      for (const Fan_line& l : lines_[i])
        if (l.sink >= 0 && !l.progress.empty()) {
          start[i] += l.progress.front(), ++starts[i];
          end[std::size_t(l.sink)] += l.progress.back(), ++ends[std::size_t(l.sink)];
        }
    for (std::size_t i = 0; i != lines_.size(); ++i)
      for (Fan_line& l : lines_[i]) {
        if (l.sink < 0 || l.progress.empty()) continue;
        const double from = start[i] / double(starts[i]), to = end[std::size_t(l.sink)] / double(ends[std::size_t(l.sink)]);
        if (!(to > from)) continue;
        for (double& x : l.progress) x = (x - from) / (to - from);
        // Then exactly 0 and 1 at this line's own ends, by a correction that fades within the ends' eighths
        // (it keeps progress increasing while the rims' scalar departs from its mean by less than 1/8).
        const double a = -l.progress.front(), b = 1 - l.progress.back();
        for (double& x : l.progress) x = std::clamp(x + a * std::pow(1 - std::clamp(x, 0., 1.), 8) + b * std::pow(std::clamp(x, 0., 1.), 8), 0., 1.);
        for (std::size_t v = 1; v < l.progress.size(); ++v) l.progress[v] = std::max(l.progress[v], l.progress[v - 1]);
      }
  }

  /// The nearest lines at or before `near.a` and at or after `near.b` (within 16) whose sink passes `wanted`.
  template <class Wanted>
  std::pair<const Fan_line*, const Fan_line*> nearest_beside(std::size_t source, const Bracket& near, Wanted wanted) const {
    const auto& lines = lines_[source];
    const std::size_t n = lines.size(), ia = std::size_t(near.a - lines.data()), ib = std::size_t(near.b - lines.data());
    const Fan_line *a = nullptr, *b = nullptr;
    for (std::size_t d = 0; d != std::min<std::size_t>(16, n); ++d) {
      if (!a && wanted(lines[(ia + n - d) % n].sink)) a = &lines[(ia + n - d) % n];
      if (!b && wanted(lines[(ib + d) % n].sink)) b = &lines[(ib + d) % n];
    }
    return {a, b};
  }

  /// The nearest fan streamlines of a source on either side of theta that reach `sink` (at most 16 lines
  /// away: lines that reach another sink or none may lie between), and theta's share of the way between
  /// them; one line twice where only one side has one.
  Bracket bracket_to(std::size_t source, double theta, int sink) const {
    const Bracket near = bracket(source, theta);
    if (!near.a || (near.a->sink == sink && near.b->sink == sink)) return near;
    const auto [a, b] = nearest_beside(source, near, [&](int s) { return s == sink; });
    if (!a || !b) return a ? Bracket{a, a, 0.} : b ? Bracket{b, b, 0.} : Bracket{};
    const double span = internal::ccw_angle(a->theta, b->theta);
    return {a, b, span > 0 ? std::clamp(internal::ccw_angle(a->theta, theta) / span, 0., 1.) : 0.};
  }

  /// Makes source i's angle coordinates grow with the start angles (streamlines do not cross; where
  /// tracing error makes neighbors' readings cross, the later takes the earlier's), or falls back to the
  /// start angles where the readings do not turn once around the source.
  void read_angles(std::size_t i) {
    auto& lines = lines_[i];
    if (lines.empty()) return;
    double turned = 0;
    std::vector<double> theta(lines.size());
    theta[0] = lines[0].theta;
    for (std::size_t k = 1; k <= lines.size(); ++k) {
      const double d = internal::ccw_angle(lines[k - 1].theta, lines[k % lines.size()].theta);
      const double step = d > M_PI ? 0 : d;  // a step backward: the readings crossed
      turned += step;
      if (k < lines.size()) theta[k] = internal::normalized_angle(theta[k - 1] + step);
    }
    if (lines.size() > 1 && std::abs(turned - 2 * M_PI) > 1e-3) {
      for (Fan_line& l : lines) l.theta = l.start_angle;
      angles_at_rim_ = true;
    } else {
      for (std::size_t k = 0; k != lines.size(); ++k) lines[k].theta = theta[k];
    }
  }

  /// The vertex of `line` near progress `along`.
  static std::size_t guess_vertex(const Fan_line& line, double along) {
    return std::min(line.segment(along).first, line.progress.size() - 1);
  }

  /// The point of `line` nearest p, searched downhill from vertex `start`.
  Foot nearest_point(const Fan_line& line, const Point& p, std::size_t start) const {
    const auto& points = line.streamline.points;
    const auto d2 = [&](std::size_t i) { return CGAL::squared_distance(points[i], p); };
    std::size_t v = start;
    while (v + 1 < points.size() && d2(v + 1) < d2(v)) ++v;
    while (v > 0 && d2(v - 1) < d2(v)) --v;
    Foot best;
    best.distance = std::numeric_limits<double>::infinity();
    for (const std::size_t a : {v == 0 ? v : v - 1, v}) {
      const std::size_t b = std::min(a + 1, points.size() - 1);
      const Vector ab = points[b] - points[a];
      const double l2 = ab.squared_length();
      const double u = l2 > 0 ? std::clamp((p - points[a]) * ab / l2, 0., 1.) : 0.;
      const Point q = points[a] + ab * u;
      const double d = std::sqrt(CGAL::squared_distance(q, p));
      if (d >= best.distance) continue;
      best.point = q;
      best.distance = d;
      const Vector n = line.streamline.normals[a] + (line.streamline.normals[b] - line.streamline.normals[a]) * u;
      best.normal = n / std::sqrt(n.squared_length());
      const Vector tangent = b != a ? ab : a > 0 ? points[a] - points[a - 1] : Vector(0, 0, 0);  // a single-point line has none
      best.tangent = tangent.squared_length() > 0 ? tangent / std::sqrt(tangent.squared_length()) : Vector(0, 0, 0);
      best.along = line.progress[a] + (line.progress[b] - line.progress[a]) * u;
    }
    return best;
  }

  /// The kd-tree over every fan vertex, and each sink's entries in angle order.
  void index() {
    for (std::size_t i = 0; i != lines_.size(); ++i)
      for (std::size_t k = 0; k != lines_[i].size(); ++k) {
        const Fan_line& l = lines_[i][k];
        for (std::size_t v = 0; v != l.streamline.points.size(); ++v) {
          vertices_.push_back(l.streamline.points[v]);
          line_of_vertex_.emplace_back(i, k);
          vertex_index_.push_back(v);
        }
        if (l.sink >= 0) sinks_[std::size_t(l.sink)].push_back({l.sink_angle, i, k});
      }
    for (auto& entries : sinks_)
      std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.angle < b.angle; });
    if (!vertices_.empty()) tree_ = std::make_unique<internal::Point_tree>(vertices_, CGAL::Parallel_if_available_tag());
  }

  std::function<double(const Point&)> progress_;
  const FieldSampler* sample_;
  const SurfaceProjection* project_;
  std::vector<Discontinuity> discontinuities_;
  std::vector<internal::Polar_frame> frames_;
  double spacing_ = 0, reading_margin_ = 0;
  bool complete_ = true, cancelled_ = false, angles_at_rim_ = false;
  std::vector<std::size_t> theta_offset_;  ///< per source: its line with the smallest theta
  std::vector<std::vector<Fan_line>> lines_;  ///< per discontinuity (sources only), in angle order
  std::vector<std::vector<Entry>> sinks_;     ///< per discontinuity (sinks only)
  Point_array vertices_;
  std::vector<std::pair<std::size_t, std::size_t>> line_of_vertex_;
  std::vector<std::size_t> vertex_index_;
  std::unique_ptr<internal::Point_tree> tree_;
};

}  // namespace dirfield

#endif  // DIRFIELD_STREAMLINE_FAN_H
