// dirfield: the angle around a source from one global solve (beyond the paper): the harmonic conjugate of the
// potential of harmonic guidance.
//
//   dirfield::Harmonic_guidance h = dirfield::harmonic_guidance(graph, field, np);   // u
//   dirfield::Harmonic_angle a = dirfield::harmonic_angle(graph, field, np);          // theta
//
// On a surface of genus 0 with one source and one sink, u and its conjugate theta are the two coordinates of a
// conformal map onto a cylinder: the level lines of theta are u's gradient lines, the streamlines the paper traces
// one by one, and theta is the angle at which they leave the source. theta is harmonic everywhere but across a
// cut from the source's center to the sink's, where it jumps by 2 pi (internal/surface/harmonic_cut.h), so it is one
// sparse solve with the same Laplacian as u: no streamline is traced. As u is continued inside the discs as the
// logarithm of the distance (harmonic_guidance.h), theta is prescribed there as the angle about the center
// (about the sink's up to a constant, the one that lets no net flux of theta leave the source), so that the
// pair is, near the centers, that of a point source and a point sink placed exactly at them. The angle is
// measured counter-clockwise about the normal, from the source's reference direction
// (`Discontinuity::with_reference`, by default the projection of +x, or of +y where +x is within 25 degrees
// of the normal) in the tangent plane at the source's center.
//
// For a harmonic pair on a continuous surface the map (u, theta) is a bijection of the surface between the
// two rims onto the cylinder; with the graph's nonnegative weights there is no such theorem, and the corpus
// benchmark counts the mesh triangles whose image is turned over. Like u, theta is refined in double-double:
// in a limb far from the source and the sink both vary by less than a double resolves, and the low parts are
// returned with the values.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_HARMONIC_ANGLE_H
#define DIRFIELD_HARMONIC_ANGLE_H

#include <dirfield/harmonic_guidance.h>
#include <dirfield/internal/field/Polar_frame.h>
#include <dirfield/internal/surface/harmonic_cut.h>

#include <cmath>
#include <optional>
#include <vector>

namespace dirfield {

/// What `harmonic_angle` returns: per vertex the angle theta conjugate to the harmonic potential, and the
/// cut it jumps across.
struct Harmonic_angle {
  Large_vector<double> theta;      ///< per vertex: in [0, 2 pi); 0 where it is not solved
  Large_vector<double> theta_low;  ///< per vertex: what `theta` rounded off (double-double)
  std::vector<std::uint8_t> solved;          ///< per vertex: 1 where theta is defined (the cut's component)
  std::vector<Neighborhood_graph::Vertex> cut;  ///< the cut's vertices, from the source's center to the sink's
  std::size_t crossing_edges = 0;            ///< graph edges across the cut (they carry the 2 pi jump)
  bool direct = true;                        ///< solved by Cholesky (else conjugate gradients)
  double residual = 0;                       ///< relative residual of the solve
};

namespace internal {

/// The component (a label of `component`) with the most points inside both discs, the smaller count of the two
/// deciding (the lower label on ties); throws `Invalid_input` if no component reaches into both.
inline std::uint32_t joining_component(const Neighborhood_graph& graph, const std::vector<std::uint32_t>& component,
                                       const Discontinuity& source, const Discontinuity& sink) {
  const std::uint32_t count = component.empty() ? 0 : *std::max_element(component.begin(), component.end()) + 1;
  std::vector<std::size_t> in_source(count, 0), in_sink(count, 0);
  for (Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    in_source[component[v]] += CGAL::squared_distance(graph.point(v), source.center) <= source.radius * source.radius;
    in_sink[component[v]] += CGAL::squared_distance(graph.point(v), sink.center) <= sink.radius * sink.radius;
  }
  std::uint32_t best = 0;
  for (std::uint32_t c = 1; c < count; ++c)
    if (std::min(in_source[c], in_sink[c]) > std::min(in_source[best], in_sink[best])) best = c;
  if (count == 0 || std::min(in_source[best], in_sink[best]) == 0)
    throw Invalid_input("harmonic angle: no part of the Laplacian joins the source to the sink");
  return best;
}

/// The vertex of component `label` nearest p (the lowest index on ties).
inline Neighborhood_graph::Vertex nearest_in(const Neighborhood_graph& graph, const std::vector<std::uint32_t>& component,
                                             std::uint32_t label, const Point& p) {
  Neighborhood_graph::Vertex best = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    const double d2 = CGAL::squared_distance(graph.point(v), p);
    if (component[v] == label && d2 < nearest) {
      nearest = d2;
      best = v;
    }
  }
  return best;
}

/// The constant that makes theta agree, in the circular mean, with the angle about the source's center from its
/// reference direction, over the free points between one and two radii from the center.
inline double reference_offset(const Neighborhood_graph& graph, const Direction_field& field, const Discontinuity& source,
                               Neighborhood_graph::Vertex center, const std::vector<Double_double>& theta,
                               const std::vector<std::uint8_t>& solved) {
  const Frame frame(field.normal(center));
  const Planar r = frame.coordinates(reference_direction(source, frame.n));
  const double zero = std::atan2(r.y, r.x);
  double c = 0, s = 0;
  for (Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    const Vector d = graph.point(v) - source.center;
    const double d2 = d.squared_length();
    if (!solved[v] || d2 < source.radius * source.radius || d2 > 4 * source.radius * source.radius) continue;
    const Planar x = frame.coordinates(d);
    const double difference = theta[v].value() - (std::atan2(x.y, x.x) - zero);
    c += std::cos(difference);
    s += std::sin(difference);
  }
  return std::atan2(s, c);
}

/// The angle of d from `from`, counter-clockwise about the frame's normal (both projected), in [0, 2 pi).
inline double angle_between(const Frame& frame, const Vector& from, const Vector& d) {
  const Planar a = frame.coordinates(from), b = frame.coordinates(d);
  const double x = std::fmod(std::atan2(b.y, b.x) - std::atan2(a.y, a.x), 2 * M_PI);
  return x < 0 ? x + 2 * M_PI : x;
}

/// Where the cut crosses the rim of disc d: the direction from its center to the first path vertex outside it,
/// from the path's front (the source's end) or its back; toward `far` if every path vertex is inside.
inline Vector cut_direction(const Neighborhood_graph& graph, const std::vector<Neighborhood_graph::Vertex>& path,
                            const Discontinuity& d, bool from_front, const Point& far) {
  for (std::size_t i = 0; i != path.size(); ++i) {
    const Point& p = graph.point(path[from_front ? i : path.size() - 1 - i]);
    if (CGAL::squared_distance(p, d.center) > d.radius * d.radius) return p - d.center;
  }
  return far - d.center;
}

/// The normal at disc d's center: the mean of the normals of the solved points inside it (the nearest sample's,
/// `fallback`, is up to half a spacing away and turns the tangent plane by as much over the curvature radius).
inline Vector disc_normal(const Neighborhood_graph& graph, const Direction_field& field, const Discontinuity& d,
                          const std::vector<std::uint8_t>& solved, const Vector& fallback) {
  Vector sum(0, 0, 0);
  for (Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v)
    if (solved[v] && CGAL::squared_distance(graph.point(v), d.center) <= d.radius * d.radius) sum = sum + field.normal(v);
  const double length = std::sqrt(sum.squared_length());
  return length > 1e-9 ? sum / length : fallback;
}

/// The angle prescribed inside the two discs, as u is (harmonic_guidance.h): about the source's center,
/// counter-clockwise from where the cut leaves it; about the sink's, clockwise from where the cut enters it,
/// up to a constant found later. Each value is taken on the branch the cut's side labels ask for (2 pi more
/// just right of the cut). A point at a center itself stays free.
struct Disc_angles {
  Harmonic_boundary boundary;      ///< the prescribed values (the sink's with the constant 0)
  std::vector<signed char> disc;   ///< per vertex: 0 fixed in the source, 1 in the sink, -1 free
  std::size_t in_source = 0, in_sink = 0;
};

inline Disc_angles disc_angles(const Neighborhood_graph& graph, const Discontinuity& source, const Discontinuity& sink,
                               const Harmonic_cut& cut, const std::vector<std::uint8_t>& solved,
                               const Vector& source_normal, const Vector& sink_normal) {
  const std::size_t n = graph.number_of_vertices();
  Disc_angles a;
  a.boundary.fixed.assign(n, std::numeric_limits<double>::quiet_NaN());
  a.disc.assign(n, -1);
  const Frame at_source(source_normal), at_sink(sink_normal);
  const Vector leaves = cut_direction(graph, cut.path, source, true, sink.center);
  const Vector enters = cut_direction(graph, cut.path, sink, false, source.center);
  for (Neighborhood_graph::Vertex v = 0; v != n; ++v) {
    if (!solved[v]) continue;
    const double to_source = CGAL::squared_distance(graph.point(v), source.center);
    const double to_sink = CGAL::squared_distance(graph.point(v), sink.center);
    const bool is_source = to_source <= to_sink;
    const Discontinuity& d = is_source ? source : sink;
    const double d2 = is_source ? to_source : to_sink;
    if (d2 > d.radius * d.radius || d2 <= 1e-12 * d.radius * d.radius) continue;  // a center itself has no angle
    // The source's angle grows counter-clockwise from the cut: 0 just left of it, 2 pi just right. The sink's
    // is minus its counter-clockwise angle from the cut: 0 just right of it, -2 pi just left.
    const double x = is_source ? angle_between(at_source, leaves, graph.point(v) - d.center)
                               : angle_between(at_sink, enters, graph.point(v) - d.center);
    const int branch_low = is_source ? 0 : 1;  // the side whose values start near 0
    double value = x;
    if (cut.side[v] == branch_low && x > M_PI) value -= 2 * M_PI;
    if (cut.side[v] == 1 - branch_low && x < M_PI) value += 2 * M_PI;
    a.boundary.fixed[v] = is_source ? value : -value;
    a.disc[v] = is_source ? 0 : 1;
    ++(is_source ? a.in_source : a.in_sink);
  }
  return a;
}

/// The flux of x (with the offsets `jump`, if any) out of the source's fixed points into the free ones.
inline double source_flux(const Neighborhood_graph& graph, const Large_vector<double>& weight, const Laplace_system& system,
                          const std::vector<signed char>& disc, const std::vector<Double_double>& x,
                          const Large_vector<double>* jump) {
  Double_double flux;
  for (Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    if (disc[v] != 0) continue;
    std::size_t e = graph.first_edge(v);
    for (const auto w : graph.neighbors(v)) {
      if (system.row[w] >= 0 && weight[e] != 0) flux = flux + (jump ? x[w] - x[v] + (*jump)[e] : x[w] - x[v]) * weight[e];
      ++e;
    }
  }
  return flux.value();
}

/// x's free values solved from its fixed ones (already in x) and the offsets, in double precision.
template <class ConcurrencyTag>
void solve_free(const Neighborhood_graph& graph, const Large_vector<double>& weight, const Laplace_system& system,
                Laplace_solver<ConcurrencyTag>& solver, std::vector<Double_double>& x, const Large_vector<double>* jump) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(Eigen::Index(system.unknowns));
  const Eigen::VectorXd free = solver.solve(double_double_residual<ConcurrencyTag>(graph, weight, system, x, jump), zero);
  for (Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v)
    if (system.row[v] >= 0) x[v] = x[v] + free[system.row[v]];
}

/// A solver built for the same edge weights, and the unknowns it was built for (`Laplace_system::row`): a
/// system with the same unknowns has the same matrix, and is solved by it instead of a new one.
template <class ConcurrencyTag>
struct Laplace_reuse {
  const std::vector<std::int64_t>* row = nullptr;
  Laplace_solver<ConcurrencyTag>* solver = nullptr;
};

/// The angle with the discs' values prescribed: theta_0 (the sink's constant 0) and g (0 in the source, 1 in
/// the sink, no cut) from one factorization (`reuse`'s where its unknowns are these), then theta = theta_0 +
/// c g with c such that no net flux of theta leaves the source (the conjugate's level lines cross its rim,
/// none ends there). Returns the residual's norm relative to the first right-hand side's.
template <class ConcurrencyTag, class NamedParameters>
double solve_between_discs(const Neighborhood_graph& graph, const Large_vector<double>& weight, const Harmonic_cut& cut,
                           const Disc_angles& discs, const std::vector<std::uint8_t>& solved, const NamedParameters& np,
                           Laplace_reuse<ConcurrencyTag> reuse, Harmonic_angle& result,
                           std::vector<Double_double>& theta) {
  const std::size_t n = graph.number_of_vertices();
  Laplace_system system = laplace_unknowns(discs.boundary, solved);
  std::vector<Double_double> g(n, 0.);
  for (Neighborhood_graph::Vertex v = 0; v != n; ++v) {
    if (discs.disc[v] < 0) continue;
    theta[v] = discs.boundary.fixed[v];
    g[v] = double(discs.disc[v]);
  }
  if (system.unknowns == 0) return 0;
  std::optional<Laplace_solver<ConcurrencyTag>> own;
  if (!reuse.solver || *reuse.row != system.row) {
    laplace_matrix(graph, weight, system);
    own.emplace(std::move(system.matrix), direct_solve(np, system.unknowns));
  }
  Laplace_solver<ConcurrencyTag>& solver = own ? *own : *reuse.solver;
  result.direct = solver.direct();
  const double rhs = double_double_residual<ConcurrencyTag>(graph, weight, system, theta, &cut.jump).norm();
  solve_free<ConcurrencyTag>(graph, weight, system, solver, theta, &cut.jump);
  solve_free<ConcurrencyTag>(graph, weight, system, solver, g, nullptr);
  const double unit = source_flux(graph, weight, system, discs.disc, g, nullptr);
  const double c = unit > 0 ? -source_flux(graph, weight, system, discs.disc, theta, &cut.jump) / unit : 0;
  for (Neighborhood_graph::Vertex v = 0; v != n; ++v) theta[v] = theta[v] + g[v] * c;
  const double residual = refine_in_double_double<ConcurrencyTag>(graph, weight, system, solver, theta, &cut.jump);
  return rhs > 0 ? residual / rhs : 0;
}

/// The angle with point vortices at the cut's ends (where a disc holds no point to prescribe it on): one vertex
/// pinned at 0, the sink's center. The angle is defined up to a constant, and the offsets sum to 0 over every
/// edge's two directions, so the pinned vertex's own equation follows from the others.
template <class ConcurrencyTag, class NamedParameters>
double solve_with_vortices(const Neighborhood_graph& graph, const Large_vector<double>& weight, const Harmonic_cut& cut,
                           const std::vector<std::uint8_t>& solved, const NamedParameters& np, Harmonic_angle& result,
                           std::vector<Double_double>& theta) {
  Harmonic_boundary pin;
  pin.fixed.assign(graph.number_of_vertices(), std::numeric_limits<double>::quiet_NaN());
  pin.fixed[cut.path.back()] = 0;
  Laplace_system system = laplace_system(graph, weight, pin, solved);
  if (system.unknowns == 0) return 0;
  Laplace_solver<ConcurrencyTag> solver(std::move(system.matrix), direct_solve(np, system.unknowns));
  result.direct = solver.direct();
  const double rhs = double_double_residual<ConcurrencyTag>(graph, weight, system, theta, &cut.jump).norm();
  solve_free<ConcurrencyTag>(graph, weight, system, solver, theta, &cut.jump);
  const double residual = refine_in_double_double<ConcurrencyTag>(graph, weight, system, solver, theta, &cut.jump);
  return rhs > 0 ? residual / rhs : 0;
}

/// `harmonic_angle` on the Laplacian of edge weights `weight` (the umbrellas' of the same graph and field);
/// `reuse`, a solver already built on `weight`, where the discs' unknowns are its own.
template <class ConcurrencyTag, class NamedParameters>
Harmonic_angle solve_angle(const Neighborhood_graph& graph, const Direction_field& field,
                           const Large_vector<double>& weight, const NamedParameters& np,
                           Laplace_reuse<ConcurrencyTag> reuse = {}) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  const std::vector<Discontinuity> discontinuities =
      parameters::value_or(np, internal_np::discontinuities, std::vector<Discontinuity>());
  if (discontinuities.size() != 2 || discontinuities[0].kind == discontinuities[1].kind)
    throw Invalid_input("harmonic angle: needs exactly one source and one sink");
  const bool source_first = discontinuities[0].kind == Discontinuity::Kind::source;
  const Discontinuity &source = discontinuities[source_first ? 0 : 1], &sink = discontinuities[source_first ? 1 : 0];
  const double min_cos = normal_agreement_cos(np);

  const std::vector<std::uint32_t> component = positive_components<ConcurrencyTag>(graph, weight);
  const std::uint32_t joined = joining_component(graph, component, source, sink);
  const Vertex start = nearest_in(graph, component, joined, source.center);
  const Vertex end = nearest_in(graph, component, joined, sink.center);
  const auto cut = harmonic_cut(graph, field, weight, start, end, {source.center, sink.center}, min_cos);
  if (!cut) throw Invalid_input("harmonic angle: no path of the Laplacian joins the source to the sink");

  Harmonic_angle result;
  result.cut = cut->path;
  result.crossing_edges = cut->crossing_edges;
  result.solved.resize(n);
  for (Vertex v = 0; v != n; ++v) result.solved[v] = component[v] == joined;
  const Disc_angles discs = disc_angles(graph, source, sink, *cut, result.solved,
                                        disc_normal(graph, field, source, result.solved, field.normal(start)),
                                        disc_normal(graph, field, sink, result.solved, field.normal(end)));
  std::vector<Double_double> theta(n, 0.);
  if (discs.in_source > 0 && discs.in_sink > 0) {
    result.residual = solve_between_discs<ConcurrencyTag>(graph, weight, *cut, discs, result.solved, np, reuse, result, theta);
  } else {
    result.residual = solve_with_vortices<ConcurrencyTag>(graph, weight, *cut, result.solved, np, result, theta);
  }
  // What theta exceeds the angle from the source's reference direction by, just outside the source: with the
  // discs prescribed, a fraction of a degree by which the free values turn against the discs' as a whole.
  const double offset = reference_offset(graph, field, source, start, theta, result.solved);
  result.theta.assign(n, 0.);
  result.theta_low.assign(n, 0.);
  for (Vertex v = 0; v != n; ++v) {
    if (!result.solved[v]) continue;
    Double_double x = theta[v] - Double_double(offset);
    const double turns = std::floor(x.value() / (2 * M_PI));
    x = x - Double_double(2 * M_PI) * turns;  // 2 pi rounded: the same shift for every vertex
    if (x.value() >= 2 * M_PI) x = x - Double_double(2 * M_PI);
    if (x.value() < 0) x = x + Double_double(2 * M_PI);
    result.theta[v] = x.value();
    result.theta_low[v] = (x - Double_double(result.theta[v])).value();
  }
  return result;
}

}  // namespace internal

/// The angle theta conjugate to the potential of `harmonic_guidance` (on the same graph and field, with the
/// same named parameters): harmonic on the graph's Laplacian except across a cut from the source's center to
/// the sink's, where it jumps by 2 pi. It is solved on the component of the Laplacian that joins the source
/// to the sink, and measured counter-clockwise about the normal from the source's reference direction.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam NamedParameters a sequence of named parameters
/// \param graph the graph \param field a field on `graph`: its normals decide the umbrellas (the field's
///   directions are not used)
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{discontinuities}
///     \cgalParamDescription{exactly one source and one sink (in either order)}
///     \cgalParamType{`std::vector<Discontinuity>`}
///     \cgalParamDefault{none (an error)}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_agreement_angle}
///     \cgalParamDescription{the umbrellas (the Laplacian's weights) and the cut use the neighbors whose
///       normals differ from the point's by at most this angle, in degrees}
///     \cgalParamType{`double`, in (0, 180]}
///     \cgalParamDefault{60}
///   \cgalParamNEnd
///   \cgalParamNBegin{harmonic_solver}
///     \cgalParamDescription{how the Laplace system is solved, as in `harmonic_guidance`}
///     \cgalParamType{`Harmonic_solver`}
///     \cgalParamDefault{`Harmonic_solver::automatic`}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns per vertex theta (0 where it is not solved) and its low part, the cut and how the solve went
/// \throws Invalid_input if the graph and the field differ in size, the discontinuities are not one source
///   and one sink, no component or path of the Laplacian joins them, `normal_agreement_angle` is outside
///   (0, 180], or the Laplacian cannot be factored
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class NamedParameters = parameters::Default_named_parameters>
Harmonic_angle harmonic_angle(const Neighborhood_graph& graph, const Direction_field& field,
                              const NamedParameters& np = parameters::default_values()) {
  if (field.size() != graph.number_of_vertices()) throw Invalid_input("harmonic_angle: the graph and the field differ in size");
  std::size_t open_umbrellas = 0;
  const auto weight = internal::umbrella_weights<ConcurrencyTag>(graph, field, internal::normal_agreement_cos(np), open_umbrellas);
  return internal::solve_angle<ConcurrencyTag>(graph, field, weight, np);
}

}  // namespace dirfield

#endif  // DIRFIELD_HARMONIC_ANGLE_H
