// dirfield: polar coordinates around sources and sinks, the paper's "user-defined parameterizations".
//
//   dirfield::Field_sampler sample(graph, field);
//   dirfield::MLS_projection project(graph, field.normals());
//   dirfield::Polar_coordinates polar = dirfield::polar_parameterization(graph, sample, project,
//       dirfield::parameters::discontinuities(ds).integrator(dirfield::Integrator::rk4));
//
// For every graph vertex (in parallel), the streamline traced backward from it (see trace_streamline.h; the
// same named parameters) reaches a source and the one traced forward reaches a sink. Per vertex:
//  - `source`, `sink`: the indices (in `discontinuities`) reached, -1 where the streamline ends otherwise;
//  - `r`: the distance from the source, the backward streamline's length plus the straight distance from
//    where it entered the source's sphere to the center's projection onto the surface (inside the sphere the
//    field points straight away from the center);
//  - `theta` in [0, 2 pi): the angle at the source of where the streamline entered, in the tangent plane at
//    the projected center, counter-clockwise about its normal, from the source's reference direction (given
//    by `Discontinuity::with_reference`, or by default the projection of +x, or of +y where +x is within 25
//    degrees of the normal);
//  - `t` in [0, 1]: upstream length / (upstream + downstream length), both measured to the centers.
// Where there is no answer the values are 0 and the flags say so (`has_source`, `has_sink`): never NaN.
//
// `polar_method`: `Polar_method::trace_every_point` traces two streamlines from every vertex, the obvious
// way; `Polar_method::reuse_streamlines` (default) gives every vertex that lies close to an already traced
// streamline that streamline's values, at the point of it nearest the vertex, and traces only the others:
// "close" is within tan(`reuse_tolerance`, default 0.1 degree) times the distance to the nearer center
// (where streamlines spread from a center like rays, that offset moves the angle by at most the tolerance),
// and within an eighth of the sampler's radius. The results are the same at any thread count.
// Vertices inside a discontinuity's sphere get their own straight distance and angle.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_POLAR_PARAMETERIZATION_H
#define DIRFIELD_POLAR_PARAMETERIZATION_H

#include <dirfield/Discontinuity.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/Polar_coordinates.h>
#include <dirfield/errors.h>
#include <dirfield/internal/field/Polar_frame.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/internal/search/Point_tree.h>
#include <dirfield/parameters.h>
#include <dirfield/trace_streamline.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

namespace dirfield {

/// How `polar_parameterization` finds the values: every vertex's own streamlines, or (default) streamlines
/// shared by the vertices close to them.
enum class Polar_method { trace_every_point, reuse_streamlines };

namespace internal {

/// The vertices traced in parallel between two questions to the callback.
constexpr std::size_t polar_batch = 256;

/// One half of a vertex's streamline: the discontinuity of the wanted kind that the vertex lies in or that
/// its streamline reaches (-1: none), the distance to its center along the way, where the way entered its
/// sphere, and the streamline.
struct Polar_half {
  int discontinuity = -1;
  double length = 0;
  Point entry = CGAL::ORIGIN;  // initialized: a default Point_3 is not (copies warned)
  Streamline line;
};

/// What every stage of `polar_parameterization` reads: the field and the surface to trace on, the named
/// parameters of the tracing, and the discontinuities with their frames.
template <class FieldSampler, class SurfaceProjection, class NamedParameters>
struct Polar_tracer {
  const FieldSampler& sample;
  const SurfaceProjection& project;
  const NamedParameters& np;
  const std::vector<Discontinuity>& discontinuities;
  const std::vector<Polar_frame>& frames;

  /// The half of p's streamline toward a discontinuity of `kind`: backward to a source, forward to a sink.
  /// Inside a sphere of that kind, none is traced: the straight distance from p's projection to the center.
  Polar_half half(const Point& p, Discontinuity::Kind kind) const {
    Polar_half h;
    for (std::size_t i = 0; i != discontinuities.size(); ++i)
      if (discontinuities[i].kind == kind &&
          CGAL::squared_distance(p, discontinuities[i].center) <= discontinuities[i].radius * discontinuities[i].radius) {
        const auto s = project(p);
        h.entry = s ? s->point : p;
        h.length = frames[i].distance(h.entry);
        h.discontinuity = int(i);
        return h;
      }
    h.line = trace_streamline(sample, project, p, parameters::extend(np).backward(kind == Discontinuity::Kind::source));
    if (h.line.end != Streamline_end::discontinuity || discontinuities[std::size_t(h.line.discontinuity)].kind != kind)
      return h;
    h.discontinuity = h.line.discontinuity;
    h.entry = h.line.points.back();
    h.length = h.line.length() + frames[std::size_t(h.discontinuity)].distance(h.entry);
    return h;
  }

  /// Vertex v's values from a streamline through it: `up` and `down` are its distances to the two centers.
  void assign(Polar_coordinates& out, std::size_t v, const Polar_half& source, const Polar_half& sink, double up,
              double down) const {
    out.source[v] = source.discontinuity;
    out.sink[v] = sink.discontinuity;
    if (source.discontinuity >= 0) {
      out.r[v] = float(up);
      out.theta[v] = float(frames[std::size_t(source.discontinuity)].angle(source.entry));
    }
    out.t[v] = source.discontinuity >= 0 && sink.discontinuity >= 0 && up + down > 0 ? float(up / (up + down)) : 0.f;
  }
};

/// `Polar_method::trace_every_point`: both halves from every vertex, by batches of `polar_batch` vertices in
/// vertex order, each batch in parallel. The callback is asked before every batch with the share of the
/// vertices passed; where it says stop, the vertices not reached keep no source and no sink (`cancelled`).
template <class ConcurrencyTag, class Tracer>
void trace_every_point(const Neighborhood_graph& graph, const Tracer& tracer, Polar_coordinates& out) {
  const std::size_t n = graph.number_of_vertices();
  const std::function<bool(double)> callback = parameters::progress_callback(tracer.np);
  for (std::size_t next = 0; next != n;) {
    if (callback && !callback(double(next) / double(n))) {
      out.cancelled = true;
      break;
    }
    const std::size_t first = next, count = std::min(polar_batch, n - next);
    for_each_block<ConcurrencyTag>(count, 8, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t v = first + begin; v != first + end; ++v) {
        const Point& p = graph.point(Neighborhood_graph::Vertex(v));
        const Polar_half source = tracer.half(p, Discontinuity::Kind::source), sink = tracer.half(p, Discontinuity::Kind::sink);
        tracer.assign(out, v, source, sink, source.length, sink.length);
      }
    });
    next += count;
    out.traced_points += count;
  }
}

/// `Polar_method::reuse_streamlines`: which vertices have taken a traced streamline's values, and how close
/// one must pass to a vertex to give it its values. delta is the lateral offset that moves the angle by at
/// most `reuse_tolerance` degrees where the streamlines spread from a center like rays, tan(tolerance) times
/// the distance to the nearer center, and at most an eighth of the sampler's radius.
struct Streamline_reuse {
  const Neighborhood_graph& graph;
  Point_tree tree;              ///< the vertices, to find those near a streamline
  double spread, widest;        ///< delta = min(widest, spread * distance to the nearer center)
  std::vector<double> offset;   ///< per vertex: to the streamline whose values it holds; 0: traced; infinity: none
  std::vector<std::uint32_t> found;  ///< scratch: the vertices near a segment

  template <class ConcurrencyTag>
  Streamline_reuse(const Neighborhood_graph& g, double tolerance, double radius, ConcurrencyTag tag)
      : graph(g), tree(g.points(), tag), spread(std::tan(tolerance * M_PI / 180)), widest(radius / 8),
        offset(g.number_of_vertices(), std::numeric_limits<double>::infinity()) {}

  /// Gives every vertex within delta of the streamline of `source` and `sink` (a seed's two halves, both
  /// joined to a discontinuity) its values there, unless it is traced itself or lies closer to another
  /// streamline. Along each half, arc length s from the seed: up = U - s (backward), U + s (forward).
  template <class Tracer>
  void share(const Tracer& tracer, const Polar_half& source, const Polar_half& sink, Polar_coordinates& out) {
    for (const double direction : {-1., 1.}) {
      const Streamline& line = direction < 0 ? source.line : sink.line;
      for (std::size_t k = 0; k + 1 < line.points.size(); ++k) {
        const Point &a = line.points[k], &b = line.points[k + 1];
        const Vector ab = b - a;
        const double length2 = ab.squared_length();
        if (!(length2 > 0)) continue;
        const double s_a = line.arc_length[k], length = std::sqrt(length2);
        const auto distances = [&](double s, double& up, double& down) {
          up = source.length + direction * s;
          down = sink.length - direction * s;
        };
        double up_a, down_a, up_b, down_b;
        distances(s_a, up_a, down_a);
        distances(s_a + length, up_b, down_b);
        const double reach = std::min(widest, spread * std::max(std::min(up_a, down_a), std::min(up_b, down_b)));
        if (!(reach > 0)) continue;
        found.clear();
        tree.points_in_ball(a + ab / 2, length / 2 + reach, found);
        for (const std::uint32_t w : found) {
          if (offset[w] == 0) continue;
          const double tau = std::clamp((graph.point(w) - a) * ab / length2, 0., 1.);
          const double lateral = std::sqrt(CGAL::squared_distance(graph.point(w), a + ab * tau));
          double up, down;
          distances(s_a + tau * length, up, down);
          if (lateral > std::min(widest, spread * std::min(up, down)) || lateral >= offset[w]) continue;
          offset[w] = lateral;
          tracer.assign(out, w, source, sink, up, down);
        }
      }
    }
  }
};

/// `Polar_method::reuse_streamlines`: batches of unanswered vertices, in vertex order, are traced in parallel;
/// then, batch member by batch member, every vertex that lies within delta of the whole streamline (source to
/// sink) takes its values there (and is not traced), keeping the nearest streamline's. The callback is asked
/// before every batch with the share of the vertices passed; where it says stop, the vertices not reached
/// keep no source and no sink (`cancelled`).
template <class ConcurrencyTag, class Tracer>
void reuse_streamlines(const Neighborhood_graph& graph, const Tracer& tracer, Polar_coordinates& out) {
  const double tolerance = parameters::value_or(tracer.np, internal_np::reuse_tolerance, 0.1);
  if (!(tolerance >= 0 && tolerance < 45)) throw Invalid_input("reuse_tolerance must be in [0, 45) degrees");
  Streamline_reuse reuse(graph, tolerance, tracer.sample.radius(), ConcurrencyTag());
  const std::size_t n = graph.number_of_vertices();
  std::vector<std::size_t> seeds;
  std::vector<std::pair<Polar_half, Polar_half>> halves;
  const std::function<bool(double)> callback = parameters::progress_callback(tracer.np);
  for (std::size_t next = 0; next != n;) {
    if (callback && !callback(double(next) / double(n))) {
      out.cancelled = true;
      break;
    }
    seeds.clear();
    for (; next != n && seeds.size() != polar_batch; ++next)
      if (reuse.offset[next] == std::numeric_limits<double>::infinity()) seeds.push_back(next);
    halves.assign(seeds.size(), {});
    for_each_block<ConcurrencyTag>(seeds.size(), 8, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i != end; ++i) {
        const Point& p = graph.point(Neighborhood_graph::Vertex(seeds[i]));
        halves[i] = {tracer.half(p, Discontinuity::Kind::source), tracer.half(p, Discontinuity::Kind::sink)};
      }
    });
    for (std::size_t i = 0; i != seeds.size(); ++i) {
      const Polar_half &source = halves[i].first, &sink = halves[i].second;
      tracer.assign(out, seeds[i], source, sink, source.length, sink.length);
      reuse.offset[seeds[i]] = 0;
      ++out.traced_points;
      if (source.discontinuity >= 0 && sink.discontinuity >= 0) reuse.share(tracer, source, sink, out);
    }
  }
}

}  // namespace internal

/// Polar coordinates around the sources and sinks for every graph vertex: the streamlines traced backward and
/// forward from it (with the named parameters of `trace_streamline`, `discontinuities` among them) give the
/// source and the sink it joins, r, theta and t. Vertices inside a discontinuity's sphere get their own
/// straight distance and angle. The results are the same at any thread count.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam FieldSampler a model of \ref FieldSampler
/// \tparam SurfaceProjection a model of \ref SurfaceProjection
/// \tparam NamedParameters a sequence of named parameters
/// \param graph the vertices to parameterize (their points; the field need not live on this graph)
/// \param sample the field \param project the projection onto the surface
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{discontinuities}
///     \cgalParamDescription{the sources and sinks the streamlines run between; the angles are measured
///       from each source's reference direction in the tangent plane at its center's projection}
///     \cgalParamType{`std::vector<Discontinuity>`}
///     \cgalParamDefault{none (every vertex is then without source and sink)}
///   \cgalParamNEnd
///   \cgalParamNBegin{polar_method}
///     \cgalParamDescription{which vertices trace their own streamlines: every one, or only those not
///       close to a streamline already traced}
///     \cgalParamType{`Polar_method`}
///     \cgalParamDefault{`Polar_method::reuse_streamlines`}
///   \cgalParamNEnd
///   \cgalParamNBegin{reuse_tolerance}
///     \cgalParamDescription{with `Polar_method::reuse_streamlines`, the angle in degrees by which taking a
///       nearby streamline's values may move a vertex's theta where the streamlines spread like rays: a
///       vertex within tan(tolerance) times its distance to the nearer center of a streamline (and within
///       an eighth of `sample.radius()`) takes its values}
///     \cgalParamType{`double`, in [0, 45)}
///     \cgalParamDefault{0.1}
///   \cgalParamNEnd
///   \cgalParamNBegin{step_length, integrator, maximum_length}
///     \cgalParamDescription{as in `trace_streamline` (`backward` is not read: each vertex traces both
///       ways)}
///     \cgalParamType{as there}
///     \cgalParamDefault{`sample.radius() / 4`; `Integrator::euler`; `10000 * step_length`}
///   \cgalParamNEnd
///   \cgalParamNBegin{callback}
///     \cgalParamDescription{called on this thread before every batch of 256 traced vertices with the
///       share of the vertices passed, in [0, 1]; returning false stops (`cancelled`: the vertices not
///       reached have no source nor sink)}
///     \cgalParamType{`std::function<bool(double)>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns per vertex (graph order) the source and sink reached and r, theta and t (0 where there is none)
/// \throws Invalid_input if a discontinuity's center is not near the surface or its reference direction is
///   normal to it, `reuse_tolerance` is outside [0, 45), or `trace_streamline` throws
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class FieldSampler, class SurfaceProjection,
          class NamedParameters = parameters::Default_named_parameters>
Polar_coordinates polar_parameterization(const Neighborhood_graph& graph, const FieldSampler& sample,
                                         const SurfaceProjection& project,
                                         const NamedParameters& np = parameters::default_values()) {
  const std::vector<Discontinuity> discontinuities =
      parameters::value_or(np, internal_np::discontinuities, std::vector<Discontinuity>());
  std::vector<internal::Polar_frame> frames;
  for (const Discontinuity& d : discontinuities) frames.emplace_back(d, project);
  const std::size_t n = graph.number_of_vertices();
  Polar_coordinates out;
  out.source.assign(n, -1);
  out.sink.assign(n, -1);
  out.r.assign(n, 0.f);
  out.theta.assign(n, 0.f);
  out.t.assign(n, 0.f);

  const internal::Polar_tracer<FieldSampler, SurfaceProjection, NamedParameters> tracer{sample, project, np,
                                                                                      discontinuities, frames};
  const Polar_method method = parameters::value_or(np, internal_np::polar_method, Polar_method::reuse_streamlines);
  if (method == Polar_method::trace_every_point)
    internal::trace_every_point<ConcurrencyTag>(graph, tracer, out);
  else
    internal::reuse_streamlines<ConcurrencyTag>(graph, tracer, out);
  for (std::size_t v = 0; v != n; ++v) {
    out.without_source += out.source[v] < 0;
    out.without_sink += out.sink[v] < 0;
  }
  return out;
}

}  // namespace dirfield

#endif  // DIRFIELD_POLAR_PARAMETERIZATION_H
