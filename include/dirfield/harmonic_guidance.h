// dirfield: harmonic guidance (beyond the paper). A direction field whose only singularities are the
// user's sources and sinks.
//
// `harmonic_guidance(graph, field, np)` solves for the potential u that is harmonic, L u = 0, outside the
// sources and sinks, 0 on the sources' rims and 1 on the sinks', and returns u with its normalized tangential
// gradient as a `Guide`. The Laplacian is built for point clouds: each point's umbrella (the Delaunay
// triangulation of its graph neighbors projected onto its tangent plane) gives cotangent weights; an edge
// takes the smaller of its two ends' weights, clamped at 0, so every weight is nonnegative and the discrete
// maximum principle holds: u has no interior extremum. (Where a sampling gap brings an umbrella to the edge
// of its neighborhood, one end can see a sliver triangle the other does not: on 30k sphere samples one edge
// had 6.7 from one end and 0.67 from the other, and the mean of the two left a bump of 0.004 in u.)
//
// Inside a discontinuity u is not constant but continues as the logarithm of the distance to the center,
// u = u_rim + (flux / 2 pi) log(distance / radius), the flux through the rim measured from the previous solve
// (two more solves with the same factorization). A constant over the points that happen to fall inside
// would put the source's effective center and radius where the sampling left them (off the center by a sixth
// of a spacing on 20k sphere samples, which turned the streamlines by half a degree on their way to the
// equator); the logarithm is what a point source at the true center gives.
//
// The gradient is a weighted least-squares quadratic fit of u over the point and its neighbors, in its
// tangent plane; where that fit is ill-conditioned, or points more than 90 degrees away from the umbrella's
// area-weighted mean of piecewise-linear gradients, the latter. Both fields therefore deform into each other
// without vanishing, and have the same singularities: on a closed genus-0 cloud with one source and one sink
// none but those two, whatever protrusions the shape has. (The quadratic fit is second-order accurate: on
// 20k sphere samples 0.24 degrees from the meridians near the poles, against 1.2 for the piecewise-linear
// gradient.)
//
// Solver (named parameter `harmonic_solver`): Eigen's sparse Cholesky (SimplicialLDLT) up to 4,000,000 free
// points, conjugate gradients with an incomplete Cholesky preconditioner above (tolerance 1e-10).
// Components of the Laplacian with no source and no sink get u = 0.5 and no direction (the result counts them);
// at least one source and one sink are required.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_HARMONIC_GUIDANCE_H
#define DIRFIELD_HARMONIC_GUIDANCE_H

#include <dirfield/Direction_field.h>
#include <dirfield/Discontinuity.h>
#include <dirfield/Guide.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/Edge_weights.h>
#include <dirfield/internal/Quadratic_fit.h>
#include <dirfield/internal/local_triangulation.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/parameters.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <limits>
#include <vector>

namespace dirfield {

/// How `harmonic_guidance` solves the Laplace system (named parameter `harmonic_solver`): `direct` by
/// sparse Cholesky, `iterative` by preconditioned conjugate gradients, `automatic` (default) direct up to
/// 4,000,000 free points and iterative above.
enum class Harmonic_solver { automatic, direct, iterative };

/// What `harmonic_guidance` returns: the harmonic potential (0 on the sources' rims, 1 on the sinks'), its
/// gradient as a guide, and how the solve went.
struct Harmonic_guidance {
  /// per vertex: 0 on the sources' rims, 1 on the sinks', the logarithm of the distance inside them
  internal::Large_vector<double> potential;
  Guide guide;                               ///< the potential's normalized tangential gradient (symmetry 1)
  std::size_t boundary_points = 0;           ///< points inside a source or a sink
  std::size_t components_without_boundary = 0;  ///< components with no source and no sink (u = 0.5, no direction)
  std::size_t open_umbrellas = 0;            ///< points on the border of their own neighborhood
  bool direct = true;                        ///< solved by Cholesky (else conjugate gradients)
  std::size_t iterations = 0;                ///< conjugate-gradient iterations
  double residual = 0;                       ///< relative residual of the solve
};

namespace internal {

/// The symmetric cotangent weights of the graph's edges (CSR order), from the points' umbrellas: the smaller of
/// the two ends' weights (their mean around a point left with no edge), clamped at 0.
template <class ConcurrencyTag>
Large_vector<double> umbrella_weights(const Neighborhood_graph& graph, const Direction_field& field, double min_cos,
                                      std::size_t& open_umbrellas) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  Large_vector<double> local(graph.number_of_edges(), 0.);
  std::vector<std::uint8_t> open(n, 0);
  auto edge = [&](Vertex v, Vertex w) {  // the index of edge (v, w): neighbor lists are sorted
    const auto list = graph.neighbors(v);
    return graph.first_edge(v) + std::size_t(std::lower_bound(list.begin(), list.end(), w) - list.begin());
  };
  for_each_block<ConcurrencyTag>(n, 1024, [&](std::size_t, std::size_t begin, std::size_t end) {
    Umbrella_builder builder(min_cos);
    for (std::size_t i = begin; i != end; ++i) {
      const auto v = Vertex(i);
      bool closed;
      for (const Umbrella_triangle& t : builder.build(graph, field, v, closed)) {
        const Planar origin{0, 0};
        local[edge(v, t.a)] += 0.5 * cotangent(origin, t.pa, t.pb);  // angle at b, opposite edge (v, a)
        local[edge(v, t.b)] += 0.5 * cotangent(origin, t.pb, t.pa);  // angle at a, opposite edge (v, b)
      }
      open[v] = !closed;
    }
  });
  open_umbrellas = std::size_t(std::count(open.begin(), open.end(), std::uint8_t(1)));
  Large_vector<double> symmetric(local.size(), 0.);
  std::vector<std::uint8_t> isolated(n, 0);
  for_each_index<ConcurrencyTag>(n, [&](std::size_t i) {
    const auto v = Vertex(i);
    std::size_t e = graph.first_edge(v);
    bool connected = false;
    for (const auto w : graph.neighbors(v)) {
      symmetric[e] = std::max(0., std::min(local[e], local[edge(w, v)]));
      connected |= symmetric[e] > 0;
      ++e;
    }
    isolated[v] = !connected;
  });
  // A point that no neighbor's umbrella contains (say, one that almost coincides with another) would be cut
  // off by the smaller weights: its edges take the mean of the two ends' instead.
  for (Vertex v = 0; v != n; ++v) {
    if (!isolated[v]) continue;
    std::size_t e = graph.first_edge(v);
    for (const auto w : graph.neighbors(v)) {
      const std::size_t back = edge(w, v);
      symmetric[e] = symmetric[back] = std::max(0., 0.5 * (local[e] + local[back]));
      ++e;
    }
  }
  return symmetric;
}

}  // namespace internal

/// The harmonic potential u (L u = 0 outside the discontinuities, L the umbrellas' cotangent Laplacian; 0 on the
/// sources' rims and 1 on the sinks', continued inside as the logarithm of the distance to the center) and its
/// normalized tangential gradient as a vector `Guide`. Named
/// parameters: `discontinuities`, `harmonic_solver` (default `Harmonic_solver::automatic`) and
/// `normal_agreement_angle` (default 60 degrees). Throws `Invalid_input` if the graph and the field differ
/// in size, if no point lies inside a source or none inside a sink, or if the Laplacian cannot be factored.
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class NamedParameters = parameters::Default_named_parameters>
Harmonic_guidance harmonic_guidance(const Neighborhood_graph& graph, const Direction_field& field,
                                    const NamedParameters& np = parameters::default_values()) {
  using Vertex = Neighborhood_graph::Vertex;
  using internal::Planar;
  const std::size_t n = graph.number_of_vertices();
  if (field.size() != n) throw Invalid_input("harmonic_guidance: the graph and the field differ in size");
  const std::vector<Discontinuity> discontinuities =
      parameters::value_or(np, internal_np::discontinuities, std::vector<Discontinuity>());
  const double min_cos = internal::normal_agreement_cos(np);
  Harmonic_guidance result;

  // Boundary values, first the rims' everywhere inside: 0 in a source, 1 in a sink (the nearest center wins
  // where they overlap).
  const double none = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> fixed(n, none);
  std::vector<std::size_t> inside(n);  // the discontinuity a boundary point lies in
  std::size_t sources = 0, sinks = 0;
  for (Vertex v = 0; v != n; ++v) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k != discontinuities.size(); ++k) {
      const Discontinuity& d = discontinuities[k];
      const double d2 = CGAL::squared_distance(graph.point(v), d.center);
      if (d2 <= d.radius * d.radius && d2 < nearest) {
        nearest = d2;
        fixed[v] = d.kind == Discontinuity::Kind::source ? 0. : 1.;
        inside[v] = k;
      }
    }
    if (!std::isnan(fixed[v])) {
      ++result.boundary_points;
      (fixed[v] == 0 ? sources : sinks)++;
    }
  }
  if (sources == 0 || sinks == 0)
    throw Invalid_input("harmonic guidance needs points inside at least one source and one sink (found " +
                        std::to_string(sources) + " in sources, " + std::to_string(sinks) + " in sinks)");

  const internal::Large_vector<double> weight =
      internal::umbrella_weights<ConcurrencyTag>(graph, field, min_cos, result.open_umbrellas);

  // Components of the Laplacian (edges of positive weight) with no boundary point keep u = 0.5.
  std::vector<std::uint32_t> component(n, std::numeric_limits<std::uint32_t>::max());
  std::vector<std::uint8_t> component_has_boundary;
  std::vector<Vertex> queue;
  for (Vertex seed = 0; seed != n; ++seed) {
    if (component[seed] != std::numeric_limits<std::uint32_t>::max()) continue;
    const auto id = std::uint32_t(component_has_boundary.size());
    bool boundary = false;
    queue.assign(1, seed);
    component[seed] = id;
    for (std::size_t head = 0; head != queue.size(); ++head) {
      const Vertex u = queue[head];
      boundary |= !std::isnan(fixed[u]);
      std::size_t e = graph.first_edge(u);
      for (const Vertex w : graph.neighbors(u))
        if (weight[e++] > 0 && component[w] == std::numeric_limits<std::uint32_t>::max()) {
          component[w] = id;
          queue.push_back(w);
        }
    }
    component_has_boundary.push_back(boundary);
    result.components_without_boundary += !boundary;
  }

  // The system for the free points (the unknowns): L_ff u_f = -L_fb u_b.
  std::vector<std::int64_t> row(n, -1);
  std::size_t unknowns = 0;
  for (Vertex v = 0; v != n; ++v)
    if (std::isnan(fixed[v]) && component_has_boundary[component[v]]) row[v] = std::int64_t(unknowns++);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(graph.number_of_edges() / 2 + unknowns);
  for (Vertex v = 0; v != n; ++v) {
    if (row[v] < 0) continue;
    double diagonal = 0;
    std::size_t e = graph.first_edge(v);
    for (const Vertex w : graph.neighbors(v)) {
      const double wvw = weight[e++];
      diagonal += wvw;
      if (wvw != 0 && row[w] >= 0 && row[w] < row[v]) entries.emplace_back(row[v], row[w], -wvw);  // the lower triangle
    }
    entries.emplace_back(row[v], row[v], diagonal);
  }
  Eigen::SparseMatrix<double> matrix{Eigen::Index(unknowns), Eigen::Index(unknowns)};
  matrix.setFromTriplets(entries.begin(), entries.end());
  entries = {};
  const auto boundary_terms = [&] {  // -L_fb u_b
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(Eigen::Index(unknowns));
    for (Vertex v = 0; v != n; ++v) {
      if (row[v] < 0) continue;
      std::size_t e = graph.first_edge(v);
      for (const Vertex w : graph.neighbors(v)) {
        const double wvw = weight[e++];
        if (row[w] < 0 && !std::isnan(fixed[w])) rhs[row[v]] += wvw * fixed[w];
      }
    }
    return rhs;
  };

  const Harmonic_solver choice = parameters::value_or(np, internal_np::harmonic_solver, Harmonic_solver::automatic);
  result.direct = choice == Harmonic_solver::direct || (choice == Harmonic_solver::automatic && unknowns <= 4000000);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(Eigen::Index(unknowns));
  if (unknowns > 0) {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> direct;
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::IncompleteCholesky<double>> iterative;
    if (result.direct) {
      direct.compute(matrix);
      if (direct.info() != Eigen::Success) throw Invalid_input("harmonic guidance: the Laplacian could not be factored");
    } else {
      iterative.setTolerance(1e-10);
      iterative.setMaxIterations(20000);
      iterative.compute(matrix);
    }
    Eigen::VectorXd rhs;
    const auto solve = [&] {
      rhs = boundary_terms();
      if (result.direct) {
        u = direct.solve(rhs);
      } else {
        u = iterative.solveWithGuess(rhs, u);
        result.iterations += std::size_t(iterative.iterations());
      }
    };
    solve();
    // Inside each discontinuity, the logarithm with the flux through its rim (the net weighted difference from
    // its points to their free neighbors), then the free points again; the flux settles in two rounds (within
    // 0.2% of the continuous one on 20k sphere samples).
    for (int round = 0; round != 2; ++round) {
      std::vector<double> flux(discontinuities.size(), 0.);
      for (Vertex v = 0; v != n; ++v) {
        if (std::isnan(fixed[v])) continue;
        std::size_t e = graph.first_edge(v);
        for (const Vertex w : graph.neighbors(v)) {
          const double wvw = weight[e++];
          if (row[w] >= 0) flux[inside[v]] += wvw * (u[row[w]] - fixed[v]);
        }
      }
      for (Vertex v = 0; v != n; ++v) {
        if (std::isnan(fixed[v])) continue;
        const Discontinuity& d = discontinuities[inside[v]];
        const double r = std::max(std::sqrt(CGAL::squared_distance(graph.point(v), d.center)), d.radius / 100);
        const double rim = d.kind == Discontinuity::Kind::source ? 0. : 1.;
        fixed[v] = rim + flux[inside[v]] / (2 * M_PI) * std::log(r / d.radius);
      }
      solve();
    }
    const Eigen::VectorXd full = matrix.selfadjointView<Eigen::Lower>() * u;
    result.residual = rhs.norm() > 0 ? (full - rhs).norm() / rhs.norm() : 0;
  }
  result.potential.resize(n);
  for (Vertex v = 0; v != n; ++v)
    result.potential[v] = row[v] >= 0 ? u[row[v]] : !std::isnan(fixed[v]) ? fixed[v] : 0.5;

  // The gradient at every free point; none inside the discontinuities.
  result.guide.direction.assign(n, internal::Vector(0, 0, 0));
  result.guide.symmetry = 1;
  const auto& potential = result.potential;
  const double h = graph.radius();
  internal::for_each_block<ConcurrencyTag>(n, 1024, [&](std::size_t, std::size_t begin, std::size_t end) {
    internal::Umbrella_builder builder(min_cos);
    for (std::size_t i = begin; i != end; ++i) {
      const auto v = Vertex(i);
      if (row[v] < 0) continue;
      bool closed;
      Planar sum;
      double total = 0;
      for (const internal::Umbrella_triangle& t : builder.build(graph, field, v, closed)) {
        const double da = potential[t.a] - potential[v], db = potential[t.b] - potential[v];
        const double det = t.pa.x * t.pb.y - t.pa.y * t.pb.x;  // twice the area
        if (!(det > 0)) continue;
        // The triangle's gradient times twice its area: area-weighted, the areas cancel.
        sum += Planar{t.pb.y * da - t.pa.y * db, -t.pb.x * da + t.pa.x * db};
        total += det;
      }
      if (!(total > 0) || !(sum.squared_length() > 0)) continue;
      // The quadratic fit's gradient where it is well determined and within 90 degrees of the umbrella's.
      const internal::Frame frame(field.normal(v));
      internal::Quadratic_fit fit;  // offsets in units of h
      fit.add({0, 0}, 0, 1);
      for (const Vertex w : graph.neighbors(v)) {
        if (field.normal(v) * field.normal(w) < min_cos) continue;
        const internal::Vector d = graph.point(w) - graph.point(v);
        fit.add(frame.coordinates(d) * (1 / h), potential[w] - potential[v], std::exp(-d.squared_length() / (h * h)));
      }
      Planar gradient = sum;
      if (fit.samples() >= internal::Quadratic_fit::quadratic_samples)
        if (const auto c = fit.coefficients()) {
          const Planar quadratic{(*c)(1), (*c)(2)};
          if (quadratic.x * sum.x + quadratic.y * sum.y > 0) gradient = quadratic;
        }
      result.guide.direction[v] = internal::tangent_unit(frame.vector(gradient), field.normal(v));
    }
  });
  return result;
}

}  // namespace dirfield

#endif  // DIRFIELD_HARMONIC_GUIDANCE_H
