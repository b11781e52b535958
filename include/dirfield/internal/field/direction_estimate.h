// Internal: the direction at a vertex from its neighbors' directions (the paper's Eq. 2, and a better one).
//
// Each counted neighbor's direction is brought into the vertex's tangent plane (projection, or transport by
// the smallest rotation between the normals), written in the vertex's frame as z and raised to the
// symmetry's power z^N. Then either
//  - the weighted average of the z^N (Eq. 2: the paper's sum, then projection and normalization), or
//  - a weighted first-order fit z^N(x) ~ a + G x over the neighbors' tangent-plane positions x, moved from
//    the neighbors' centroid towards the vertex itself (x = 0). In the wavefront all directed neighbors lie
//    behind the front, so their average is the field at their centroid, off the vertex; the fit corrects
//    that, along each principal axis of the neighbors' positions as far as one standard deviation of them
//    (a full extrapolation, repeated over the front, amplifies errors until the front diverges).
// The result's N-th root is the direction; a vanishing sum means "no direction yet".
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_DIRECTION_ESTIMATE_H
#define DIRFIELD_INTERNAL_DIRECTION_ESTIMATE_H

#include <dirfield/Direction_field.h>
#include <dirfield/Guide.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/field_settings.h>
#include <dirfield/internal/field/Edge_weights.h>
#include <dirfield/internal/fitting/Planar_fit.h>
#include <dirfield/internal/fitting/tangent.h>

#include <algorithm>

namespace dirfield {

namespace internal {

struct Estimate_options {
  int symmetry = 1;
  bool transport = true;
  bool linear_fit = false;
  double trust_region = 1;  ///< how far (in standard deviations of the neighbors) the fit extrapolates
  const Guide* guide = nullptr;
  double guide_weight = 0;  ///< times the guide's confidence and the point's total neighbor weight
};

/// The guide's direction at v, signed to agree with v's current direction where the guide is a line and the
/// field a vector field; zero if there is none to add.
inline Vector guide_at(const Direction_field& field, const Estimate_options& options, Neighborhood_graph::Vertex v) {
  if (!options.guide || options.guide_weight == 0 || !options.guide->has_direction(v)) return Vector(0, 0, 0);
  const Vector& g = options.guide->direction[v];
  if (options.guide->symmetry == 1 || options.symmetry != 1) return g;
  if (!field.is_directed(v)) return Vector(0, 0, 0);
  return g * field.direction(v) < 0 ? -g : g;
}

/// The neighbor w's direction `dw` at v, in v's frame, as a power z^N (unit for N > 1 or with transport).
inline Planar neighbor_power(const Direction_field& field, const Frame& frame, Neighborhood_graph::Vertex v,
                             Neighborhood_graph::Vertex w, const Vector& dw, const Estimate_options& options) {
  Planar z = frame.coordinates(bring(dw, field.normal(w), field.normal(v), options.transport));
  if (options.symmetry != 1) {
    const double l2 = z.squared_length();
    if (!(l2 > 0)) return {};
    z = z * (1 / std::sqrt(l2));
  }
  return power(z, options.symmetry);
}

/// An estimate at a vertex v: the direction (zero if none), and, over the counted neighbors, the sum of their
/// weights and of weight * cos(N theta), theta the angle between v's current direction and theirs: v's share
/// of the smoothness energy is weight - alignment.
struct Estimate {
  Vector direction{0, 0, 0};
  double weight = 0, alignment = 0;
};

/// The field's own directions, the neighbors' directions an estimate reads by default.
struct Field_directions {
  const Direction_field& field;
  const Vector& operator()(Neighborhood_graph::Vertex w) const { return field.direction(w); }
};

/// Calls `f(w, dw, weight)` for each neighbor w of v that counts (`counts(w)`), is directed (`direction_of(w)`
/// not zero) and has a nonzero weight: the loop every estimate runs.
template <class Counts, class Directions, class F>
DIRFIELD_HOT_INLINE void for_each_counted_neighbor(const Neighborhood_graph& graph, const Edge_weights& weights,
                                                   Neighborhood_graph::Vertex v, const Counts& counts,
                                                   const Directions& direction_of, const F& f) {
  std::size_t e = graph.first_edge(v);
  for (const auto w : graph.neighbors(v)) {
    const double weight = weights.weight[e++];
    if (weight == 0) continue;
    const Vector& dw = direction_of(w);
    if (dw == CGAL::NULL_VECTOR || !counts(w)) continue;
    f(w, dw, weight);
  }
}

/// The estimate at v from the neighbors w with `counts(w)` (and v's own direction with `self_weight`), their
/// directions read through `direction_of(w)` (zero: undirected).
template <class Counts, class Directions>
Estimate estimate_direction(const Neighborhood_graph& graph, const Direction_field& field, const Edge_weights& weights,
                            Neighborhood_graph::Vertex v, const Estimate_options& options, const Counts& counts,
                            double self_weight, const Directions& direction_of) {
  const Vector& nv = field.normal(v);
  const bool directed = field.is_directed(v);
  if (options.symmetry == 1 && !options.linear_fit) {
    // The common case, in 3D without a frame: the sum of the neighbors' directions brought to v's plane,
    // by a loop per way of bringing them (the relaxation's innermost loop: no branch or call in it).
    Vector sum(0, 0, 0);
    double sw = 0;
    const auto add_neighbors = [&](const auto& bring_to_v) {
      for_each_counted_neighbor(graph, weights, v, counts, direction_of,
                                [&](Neighborhood_graph::Vertex w, const Vector& dw, double weight) {
                                  sum = sum + bring_to_v(dw, w) * weight;
                                  sw += weight;
                                });
    };
    if (options.transport)
      add_neighbors([&](const Vector& dw, Neighborhood_graph::Vertex w) { return transport(dw, field.normal(w), nv); });
    else
      add_neighbors([&](const Vector& dw, Neighborhood_graph::Vertex) { return project(dw, nv); });
    Estimate out;
    out.weight = sw;
    out.alignment = directed ? field.direction(v) * sum : 0;
    const Vector g = guide_at(field, options, v);
    if (g != CGAL::NULL_VECTOR) sum = sum + g * (options.guide_weight * options.guide->confidence_of(v) * sw);
    out.direction = tangent_unit(directed ? sum + field.direction(v) * self_weight : sum, nv);
    return out;
  }

  const Frame frame(nv);
  double sw = 0;
  Planar sz;
  Planar_fit<2> fit;  // z over the positions x in the tangent plane, in units of h
  const double inv_h = 1 / weights.radius;
  for_each_counted_neighbor(graph, weights, v, counts, direction_of,
                            [&](Neighborhood_graph::Vertex w, const Vector& dw, double weight) {
                              const Planar z = neighbor_power(field, frame, v, w, dw, options);
                              sw += weight;
                              sz += z * weight;
                              if (options.linear_fit)
                                fit.add(weight, frame.coordinates(graph.point(w) - graph.point(v)) * inv_h, {z.x, z.y});
                            });
  Estimate out;
  out.weight = sw;
  if (directed) {
    const Planar zv = power(frame.coordinates(field.direction(v)), options.symmetry);
    out.alignment = zv.x * sz.x + zv.y * sz.y;
    if (self_weight > 0) {
      sw += self_weight;
      sz += zv * self_weight;
    }
  }
  if (const Vector g = guide_at(field, options, v); g != CGAL::NULL_VECTOR) {
    const double weight = options.guide_weight * options.guide->confidence_of(v) * out.weight;
    sz += power(frame.coordinates(g), options.symmetry) * weight;
    sw += weight;
  }
  if (!(sw > 0)) return out;
  Planar result = sz * (1 / sw);
  if (options.linear_fit && fit.count() >= 3) {
    // The fit moved from the neighbors' centroid towards x = 0 along each principal axis of the positions,
    // but only as far as the neighbors spread along it (trust_region standard deviations): over the whole
    // front a full extrapolation amplifies errors and is unstable.
    const Planar m = fit.mean_position();
    const auto [cxx, cxy, cyy] = fit.covariance();
    const Planar kzx = fit.cross_covariance(0), kzy = fit.cross_covariance(1);
    const double half_trace = (cxx + cyy) / 2, det = cxx * cyy - cxy * cxy;
    const double root = std::sqrt(std::max(0., half_trace * half_trace - det));
    Planar fitted = result;
    for (int axis = 0; axis != 2; ++axis) {
      const double lambda = axis == 0 ? half_trace + root : half_trace - root;
      if (!(lambda > 1e-4)) continue;  // no spread along this axis (below 0.01 h): no slope there
      double ux = cxy, uy = lambda - cxx;  // an eigenvector of the covariance for lambda
      if (ux * ux + uy * uy < 1e-24) {
        ux = lambda - cyy;
        uy = cxy;
      }
      if (ux * ux + uy * uy < 1e-24) {
        ux = axis == 0 ? 1 : 0;
        uy = 1 - ux;
      }
      const double length = std::sqrt(ux * ux + uy * uy);
      ux /= length;
      uy /= length;
      const double offset = m.x * ux + m.y * uy;  // the centroid's position along the axis
      const double step = std::min(1., options.trust_region * std::sqrt(lambda) / std::max(std::abs(offset), 1e-300));
      fitted.x -= step * offset * (ux * kzx.x + uy * kzx.y) / lambda;
      fitted.y -= step * offset * (ux * kzy.x + uy * kzy.y) / lambda;
    }
    if (fitted.x * result.x + fitted.y * result.y > 0) result = fitted;  // never reverse the average
  }
  if (result.squared_length() >= 1e-18) out.direction = frame.vector(unit_root(result, options.symmetry));
  return out;
}

/// The same, reading the field's own directions.
template <class Counts>
Estimate estimate_direction(const Neighborhood_graph& graph, const Direction_field& field, const Edge_weights& weights,
                            Neighborhood_graph::Vertex v, const Estimate_options& options, const Counts& counts,
                            double self_weight = 0) {
  return estimate_direction(graph, field, weights, v, options, counts, self_weight, Field_directions{field});
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_DIRECTION_ESTIMATE_H
