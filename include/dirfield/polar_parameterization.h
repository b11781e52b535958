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
// Vertices inside a discontinuity's sphere get their own straight distance and angle.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_POLAR_PARAMETERIZATION_H
#define DIRFIELD_POLAR_PARAMETERIZATION_H

#include <dirfield/Discontinuity.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/errors.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/parameters.h>
#include <dirfield/trace_streamline.h>

#include <cmath>
#include <vector>

namespace dirfield {

struct Polar_coordinates {
  std::vector<int> source, sink;                   ///< per vertex: the discontinuities reached, or -1
  internal::Large_vector<float> r, theta, t;       ///< per vertex (graph order); 0 where there is none
  std::size_t without_source = 0, without_sink = 0;

  bool has_source(std::size_t v) const { return source[v] >= 0; }
  bool has_sink(std::size_t v) const { return sink[v] >= 0; }
};

namespace internal {

/// A discontinuity's center on the surface with its polar frame: the reference direction e1 and n x e1.
struct Polar_frame {
  Point center;
  Vector normal, e1, e2;

  template <class SurfaceProjection>
  Polar_frame(const Discontinuity& d, const SurfaceProjection& project) {
    const auto s = project(d.center);
    if (!s) throw Invalid_input("polar_parameterization: a discontinuity's center is not near the surface");
    center = s->point;
    normal = s->normal;
    Vector reference = d.reference ? *d.reference
                       : std::abs(normal.x()) < std::cos(25 * M_PI / 180) ? Vector(1, 0, 0)
                                                                           : Vector(0, 1, 0);
    reference = reference - normal * (reference * normal);
    if (!(reference.squared_length() > 1e-24))
      throw Invalid_input("polar_parameterization: a reference direction is normal to the surface");
    e1 = reference / std::sqrt(reference.squared_length());
    e2 = CGAL::cross_product(normal, e1);
  }
  double distance(const Point& p) const { return std::sqrt(CGAL::squared_distance(p, center)); }
  double angle(const Point& p) const {
    const Vector u = p - center;
    const double a = std::atan2(u * e2, u * e1);
    return a < 0 ? a + 2 * M_PI : a;
  }
};

}  // namespace internal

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

  // The discontinuity of the wanted kind that p lies in or that its streamline reaches, or -1; `length` is
  // the distance to its center along the way, and `entry` where the way entered its sphere.
  const auto reach = [&](const internal::Point& p, Discontinuity::Kind kind, double& length, internal::Point& entry) {
    for (std::size_t i = 0; i != discontinuities.size(); ++i)
      if (discontinuities[i].kind == kind &&
          CGAL::squared_distance(p, discontinuities[i].center) <= discontinuities[i].radius * discontinuities[i].radius) {
        const auto s = project(p);
        entry = s ? s->point : p;
        length = frames[i].distance(entry);
        return int(i);
      }
    const bool backward = kind == Discontinuity::Kind::source;
    const auto line = trace_streamline(sample, project, p, parameters::extend(np).backward(backward));
    if (line.end != Streamline_end::discontinuity || discontinuities[std::size_t(line.discontinuity)].kind != kind)
      return -1;
    entry = line.points.back();
    length = line.length() + frames[std::size_t(line.discontinuity)].distance(entry);
    return line.discontinuity;
  };
  internal::for_each_block<ConcurrencyTag>(n, 256, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v != end; ++v) {
      const internal::Point& p = graph.point(Neighborhood_graph::Vertex(v));
      double up = 0, down = 0;
      internal::Point entry, exit;
      out.source[v] = reach(p, Discontinuity::Kind::source, up, entry);
      if (out.source[v] >= 0) {
        out.r[v] = float(up);
        out.theta[v] = float(frames[std::size_t(out.source[v])].angle(entry));
      }
      out.sink[v] = reach(p, Discontinuity::Kind::sink, down, exit);
      if (out.source[v] >= 0 && out.sink[v] >= 0 && up + down > 0) out.t[v] = float(up / (up + down));
    }
  });
  for (std::size_t v = 0; v != n; ++v) {
    out.without_source += out.source[v] < 0;
    out.without_sink += out.sink[v] < 0;
  }
  return out;
}

}  // namespace dirfield

#endif  // DIRFIELD_POLAR_PARAMETERIZATION_H
