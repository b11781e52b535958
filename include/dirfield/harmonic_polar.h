// dirfield: polar coordinates about one source and one sink from two sparse solves, no streamline traced
// (beyond the paper; polar_parameterization.h traces the paper's).
//
//   dirfield::Harmonic_polar polar = dirfield::harmonic_polar(graph, field, np.discontinuities(ds));
//   dirfield::Harmonic_polar_field f = dirfield::harmonic_polar_field(points, graph, field, np);  // + the field
//
// On one umbrella Laplacian built once: the harmonic potential u with its normalized gradient, the guide of
// harmonic guidance (harmonic_guidance.h); theta, its conjugate angle (harmonic_angle.h); and t, the
// area-balanced potential (area_balanced_potential.h: about the share of the area below the point's level).
// The gradient's streamlines run from the source to the sink, theta is constant along them and t grows along
// them, so (theta, t) are the polar coordinates the traced streamlines give, as smooth functions of the
// surface. The same three are what a harmonic chart (harmonic_map.h) is built from.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_HARMONIC_POLAR_H
#define DIRFIELD_HARMONIC_POLAR_H

#include <dirfield/area_balanced_potential.h>
#include <dirfield/harmonic_angle.h>
#include <dirfield/harmonic_guidance.h>
#include <dirfield/initial_directions.h>
#include <dirfield/Polar_coordinates.h>
#include <dirfield/propagate_directions.h>

#include <cmath>
#include <memory>
#include <vector>

namespace dirfield {

/// What `harmonic_polar` returns, per vertex (graph order).
struct Harmonic_polar {
  Harmonic_guidance potential;      ///< u, its low parts, the solve's figures, and (if asked) its gradient as a guide
  Harmonic_angle angle;             ///< theta in [0, 2 pi), conjugate to u
  Large_vector<double> t; ///< the area-balanced potential: 0 at the source, 1 at the sink
};

namespace internal {

/// `harmonic_polar`, the potential's gradient computed only `with_gradient`.
template <class ConcurrencyTag, class NamedParameters>
Harmonic_polar harmonic_coordinates(const Neighborhood_graph& graph, const Direction_field& field,
                                    const NamedParameters& np, bool with_gradient) {
  if (field.size() != graph.number_of_vertices()) throw Invalid_input("harmonic polar coordinates: the graph and the field differ in size");
  const std::vector<Discontinuity> discontinuities =
      parameters::value_or(np, internal_np::discontinuities, std::vector<Discontinuity>());
  const double min_cos = normal_agreement_cos(np);
  Harmonic_polar out;
  std::vector<double> area;
  Umbrella_store umbrellas;  // (kept only for the gradient)
  const Large_vector<double> weight = umbrella_weights<ConcurrencyTag>(graph, field, min_cos, out.potential.open_umbrellas,
                                                                       &area, with_gradient ? &umbrellas : nullptr);
  // The angle's system has the potential's unknowns where no sample sits at a disc's center: one solver.
  std::unique_ptr<Laplace_solver<ConcurrencyTag>> solver;
  const Harmonic_solution u = solve_potential<ConcurrencyTag>(graph, weight, discontinuities, np, out.potential, &solver);
  if (with_gradient) {
    out.potential.guide.direction = potential_gradient<ConcurrencyTag>(graph, field, u.system, u.value, min_cos, &umbrellas);
    umbrellas = {};
    out.potential.guide.symmetry = 1;
  }
  out.angle = solve_angle<ConcurrencyTag>(graph, field, weight, np, Laplace_reuse<ConcurrencyTag>{&u.system.row, solver.get()});
  solver.reset();
  out.t = area_balanced<ConcurrencyTag>(out.potential.potential, std::move(area), 0.02);
  return out;
}

}  // namespace internal

/// The harmonic polar coordinates of the samples of `graph` about one source and one sink, on one umbrella
/// Laplacian built once: the potential u of `harmonic_guidance`, with its normalized gradient as
/// `potential.guide` (zero inside the discs); theta, the conjugate angle of `harmonic_angle`; and t, u's
/// `area_balanced_potential` with a smoothing of 0.02.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam NamedParameters a sequence of named parameters
/// \param graph the graph \param field a field on `graph` (its normals are used)
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{discontinuities}
///     \cgalParamDescription{exactly one source and one sink (in either order)}
///     \cgalParamType{`std::vector<Discontinuity>`}
///     \cgalParamDefault{none (an error)}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_agreement_angle}
///     \cgalParamDescription{the umbrellas (the Laplacian's weights and the points' areas), the gradient's
///       fits and the cut use the neighbors whose normals differ from the point's by at most this angle, in
///       degrees}
///     \cgalParamType{`double`, in (0, 180]}
///     \cgalParamDefault{60}
///   \cgalParamNEnd
///   \cgalParamNBegin{harmonic_solver}
///     \cgalParamDescription{how the Laplace systems are solved, as in `harmonic_guidance`}
///     \cgalParamType{`Harmonic_solver`}
///     \cgalParamDefault{`Harmonic_solver::automatic`}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns u with its gradient, theta and t, per vertex in graph order
/// \throws Invalid_input what `harmonic_guidance` and `harmonic_angle` throw
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class NamedParameters = parameters::Default_named_parameters>
Harmonic_polar harmonic_polar(const Neighborhood_graph& graph, const Direction_field& field,
                              const NamedParameters& np = parameters::default_values()) {
  return internal::harmonic_coordinates<ConcurrencyTag>(graph, field, np, true);
}

/// Harmonic polar coordinates in the form `polar_parameterization` gives traced ones: theta and t of
/// `polar`, and r the length of the shortest path through the graph from the source's disc plus its radius
/// (inside the disc, the distance to the center); every vertex joins the one source to the one sink.
///
/// \param graph the graph \param polar what `harmonic_polar` returned on `graph`
/// \param discontinuities the one source and one sink `polar` was computed with (in either order)
/// \returns per vertex (graph order): r, theta, t, and the indices in `discontinuities` of the source and
///   the sink
/// \throws Invalid_input if `discontinuities` is not one source and one sink, or `polar` is not of `graph`
inline Polar_coordinates harmonic_polar_coordinates(const Neighborhood_graph& graph, const Harmonic_polar& polar,
                                                    const std::vector<Discontinuity>& discontinuities) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  if (discontinuities.size() != 2 || discontinuities[0].kind == discontinuities[1].kind)
    throw Invalid_input("harmonic_polar_coordinates: needs exactly one source and one sink");
  if (polar.t.size() != n || polar.angle.theta.size() != n)
    throw Invalid_input("harmonic_polar_coordinates: the coordinates and the graph differ in size");
  const int source_index = discontinuities[0].kind == Discontinuity::Kind::source ? 0 : 1;
  const Discontinuity& source = discontinuities[std::size_t(source_index)];
  std::vector<std::uint8_t> in_source(n);
  for (Vertex v = 0; v != n; ++v)
    in_source[v] = CGAL::squared_distance(graph.point(v), source.center) <= source.radius * source.radius;
  const Large_vector<double> from_source = internal::seed_distances(graph, in_source);
  Polar_coordinates out;
  out.r.resize(n);
  out.theta.resize(n);
  out.t.resize(n);
  out.source.assign(n, source_index);
  out.sink.assign(n, 1 - source_index);
  for (Vertex v = 0; v != n; ++v) {
    out.r[v] = float(in_source[v] ? std::sqrt(CGAL::squared_distance(graph.point(v), source.center))
                                  : source.radius + from_source[v]);
    out.theta[v] = float(polar.angle.theta[v]);
    out.t[v] = float(polar.t[v]);
  }
  return out;
}

/// What `harmonic_polar_field` returns.
struct Harmonic_polar_field {
  Harmonic_polar polar;           ///< u with its gradient, theta and t
  Polar_coordinates coordinates;  ///< `harmonic_polar_coordinates` of `polar`
  Large_vector<double> dist;      ///< Eq. 1's graph distance from the points directed before (the discs)
};

/// Harmonic polar coordinates with the field along the potential's gradient, as `dirfield polar` computes
/// them: `harmonic_polar`, then `initialize_directions` with the gradient as the guide (every point not
/// directed by a source or sink takes the gradient's direction), and `harmonic_polar_coordinates`.
///
/// \tparam ConcurrencyTag as for `harmonic_polar`
/// \tparam PointRange a model of `Range` of the points `graph` was built on
/// \tparam NamedParameters a sequence of named parameters
/// \param points the points \param graph their graph
/// \param field a field on `graph` with no direction yet (its normals are used); directed on return
/// \param np the named parameters of `harmonic_polar` (`discontinuities`, one source and one sink, is
///   required) and of `initialize_directions` (`point_map`, ...); a `guide` given is ignored
/// \returns the coordinates, and Eq. 1's distance from the points the discs directed
/// \throws Invalid_input what `harmonic_polar` and `harmonic_polar_coordinates` throw
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class PointRange, class NamedParameters>
Harmonic_polar_field harmonic_polar_field(const PointRange& points, const Neighborhood_graph& graph,
                                          Direction_field& field, const NamedParameters& np) {
  Harmonic_polar_field out;
  out.polar = harmonic_polar<ConcurrencyTag>(graph, field, np);
  initialize_directions<ConcurrencyTag>(points, graph, field, parameters::extend(np).guide(std::cref(out.polar.potential.guide)));
  const std::size_t n = graph.number_of_vertices();
  std::vector<std::uint8_t> directed(n);
  for (Neighborhood_graph::Vertex v = 0; v != n; ++v) directed[v] = field.is_constrained(v);
  out.dist = internal::seed_distances(graph, directed);
  out.coordinates = harmonic_polar_coordinates(
      graph, out.polar, parameters::value_or(np, internal_np::discontinuities, std::vector<Discontinuity>()));
  return out;
}

}  // namespace dirfield

#endif  // DIRFIELD_HARMONIC_POLAR_H
