// dirfield: harmonic guidance (beyond the paper). A direction field whose only singularities are the
// user's sources and sinks.
//
// `harmonic_guidance(graph, field, np)` solves for the potential u that is harmonic, L u = 0, outside the
// sources and sinks, 0 on the sources' rims and 1 on the sinks', and returns u with its normalized tangential
// gradient as a `Guide`. L is the umbrellas' cotangent Laplacian with nonnegative weights
// (internal/surface/umbrella_laplacian.h), so the discrete maximum principle holds: u has no interior extremum.
//
// In a limb far from every source and sink (a leg, an arm, an ear) u is exponentially flat: its variation
// across the limb's tip falls below a double's resolution of u itself, the solve's rounding becomes its
// gradient, and singularities appear where the continuous gradient has none. The solution is therefore
// refined in double-double arithmetic (internal/solvers/Double_double.h): the residual is computed in 32
// digits and the correction solved with the same factorization until it no longer changes any point's
// differences to its neighbors (by a millionth of them: the gradient's direction to a microradian), and the
// gradient is taken from differences of those values. Where u is not flat that is one round. A harmonic
// function on a sphere with one source and one sink (an annulus) has no critical point at all, so what the
// rounding hid is all there is.
//
// Inside a discontinuity u is not constant but continues as the logarithm of the distance to the center,
// u = u_rim + (flux / 2 pi) log(distance / radius), the flux through the rim measured from the previous solve
// (two more solves with the same factorization). A constant over the points that happen to fall inside
// would put the source's effective center and radius where the sampling left them, which turns the
// streamlines on their way; the logarithm is what a point source at the true center gives.
//
// The gradient is a weighted least-squares quadratic fit of u over the point and its neighbors on its own
// sheet (`internal::same_sheet`), in its tangent plane; where that fit is ill-conditioned, or points more
// than 90 degrees away from the umbrella's area-weighted mean of piecewise-linear gradients, the latter. The
// quadratic fit is second-order accurate, the piecewise-linear one first-order. Where neighborhoods mix two
// sheets that face alike (a tail against a rump) the estimate can still turn: doc/design.md says how far the
// guarantee above carries on point clouds.
//
// Solver (named parameter `harmonic_solver`): Eigen's sparse Cholesky (SimplicialLDLT) up to 200,000 free
// points; above, where the factor's fill makes it slower and larger than an iterative solve, conjugate
// gradients preconditioned by smoothed-aggregation multigrid (internal/solvers/Laplace_multigrid.h,
// to a residual of 1e-10, 1e-6 for the solves that only measure a flux or a double-double correction),
// also where the factorization fails (`Harmonic_guidance::direct` then says false).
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
#include <dirfield/internal/solvers/Double_double.h>
#include <dirfield/internal/solvers/Laplace_multigrid.h>
#include <dirfield/internal/field/Edge_weights.h>
#include <dirfield/internal/fitting/Quadratic_fit.h>
#include <dirfield/internal/surface/local_triangulation.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/internal/surface/umbrella_laplacian.h>
#include <dirfield/parameters.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace dirfield {

/// How `harmonic_guidance` solves the Laplace system (named parameter `harmonic_solver`): `direct` by
/// sparse Cholesky, `iterative` by conjugate gradients preconditioned by algebraic multigrid, `automatic`
/// (default) direct up to 200,000 free points and iterative above.
enum class Harmonic_solver { automatic, direct, iterative };

/// What `harmonic_guidance` returns: the harmonic potential (0 on the sources' rims, 1 on the sinks'), its
/// gradient as a guide, and how the solve went.
struct Harmonic_guidance {
  /// per vertex: 0 on the sources' rims, 1 on the sinks', the logarithm of the distance inside them
  Large_vector<double> potential;
  /// per vertex: what `potential` rounded off, the potential being `potential + potential_low` in double-double
  /// (in a limb far from every source and sink it varies below a double's resolution)
  Large_vector<double> potential_low;
  Guide guide;                               ///< the potential's normalized tangential gradient (symmetry 1)
  std::size_t boundary_points = 0;           ///< points inside a source or a sink
  std::size_t components_without_boundary = 0;  ///< components with no source and no sink (u = 0.5, no direction)
  std::size_t open_umbrellas = 0;            ///< points on the border of their own neighborhood
  bool direct = true;                        ///< solved by Cholesky (else conjugate gradients)
  std::size_t iterations = 0;                ///< conjugate-gradient iterations
  double residual = 0;                       ///< relative residual of the solve
};

namespace internal {

/// The points inside the discontinuities: their values (the rim's at first), and which one they lie in.
struct Harmonic_boundary {
  std::vector<double> fixed;        ///< per vertex: its value, NaN for a free point
  std::vector<std::size_t> inside;  ///< per fixed vertex: the discontinuity it lies in (the nearest center)
  std::size_t sources = 0, sinks = 0;  ///< points inside sources and inside sinks

  bool is_fixed(Neighborhood_graph::Vertex v) const { return !std::isnan(fixed[v]); }
};

inline Harmonic_boundary harmonic_boundary(const Neighborhood_graph& graph,
                                           const std::vector<Discontinuity>& discontinuities) {
  const std::size_t n = graph.number_of_vertices();
  Harmonic_boundary b;
  b.fixed.assign(n, std::numeric_limits<double>::quiet_NaN());
  b.inside.assign(n, 0);
  for (Neighborhood_graph::Vertex v = 0; v != n; ++v) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k != discontinuities.size(); ++k) {
      const Discontinuity& d = discontinuities[k];
      const double d2 = CGAL::squared_distance(graph.point(v), d.center);
      if (d2 <= d.radius * d.radius && d2 < nearest) {
        nearest = d2;
        b.fixed[v] = d.kind == Discontinuity::Kind::source ? 0. : 1.;
        b.inside[v] = k;
      }
    }
    if (b.is_fixed(v)) (b.fixed[v] == 0 ? b.sources : b.sinks)++;
  }
  return b;
}

/// The Laplace system L_ff u_f = -L_fb u_b over the free points of the components that have fixed ones.
struct Laplace_system {
  std::vector<std::int64_t> row;       ///< per vertex: its unknown, or -1
  std::size_t unknowns = 0;
  Eigen::SparseMatrix<double> matrix;  ///< the lower triangle of L_ff (the solver takes it)
};

/// The unknowns of the Laplace system over the free points of the `solved` components (no matrix yet).
inline Laplace_system laplace_unknowns(const Harmonic_boundary& boundary, const std::vector<std::uint8_t>& solved) {
  const std::size_t n = boundary.fixed.size();
  Laplace_system system;
  system.row.assign(n, -1);
  for (Neighborhood_graph::Vertex v = 0; v != n; ++v)
    if (!boundary.is_fixed(v) && solved[v]) system.row[v] = std::int64_t(system.unknowns++);
  return system;
}

/// The lower triangle of L_ff over `system`'s unknowns, into `system.matrix`, filled by columns: column c
/// (the unknown of a point v) holds v's diagonal, then -w_vw for its neighbors w of nonzero weight with a
/// later unknown (the weights are symmetric, and the lists sorted: the rows ascend).
inline void laplace_matrix(const Neighborhood_graph& graph, const Large_vector<double>& weight, Laplace_system& system) {
  using Vertex = Neighborhood_graph::Vertex;
  using Index = Eigen::SparseMatrix<double>::StorageIndex;
  const std::size_t n = graph.number_of_vertices();
  std::vector<Index> start(1, 0);
  start.reserve(system.unknowns + 1);
  for (Vertex v = 0; v != n; ++v) {  // (most weights are zero: an umbrella holds a few of the neighbors)
    if (system.row[v] < 0) continue;
    std::size_t e = graph.first_edge(v), count = 1;
    for (const Vertex w : graph.neighbors(v)) count += weight[e++] != 0 && system.row[w] > system.row[v];
    start.push_back(start.back() + Index(count));
  }
  Eigen::SparseMatrix<double>& m = system.matrix;
  m.resize(Eigen::Index(system.unknowns), Eigen::Index(system.unknowns));
  m.resizeNonZeros(Eigen::Index(start.back()));
  std::copy(start.begin(), start.end(), m.outerIndexPtr());
  Index k = 0;
  for (Vertex v = 0; v != n; ++v) {
    const std::int64_t c = system.row[v];
    if (c < 0) continue;
    const Index diagonal = k++;
    m.innerIndexPtr()[diagonal] = Index(c);
    m.valuePtr()[diagonal] = 0;
    std::size_t e = graph.first_edge(v);
    for (const Vertex w : graph.neighbors(v)) {
      const double wvw = weight[e++];
      m.valuePtr()[diagonal] += wvw;
      if (wvw != 0 && system.row[w] > c) {
        m.innerIndexPtr()[k] = Index(system.row[w]);
        m.valuePtr()[k++] = -wvw;
      }
    }
  }
}

inline Laplace_system laplace_system(const Neighborhood_graph& graph, const Large_vector<double>& weight,
                                     const Harmonic_boundary& boundary, const std::vector<std::uint8_t>& solved) {
  Laplace_system system = laplace_unknowns(boundary, solved);
  laplace_matrix(graph, weight, system);
  return system;
}

/// The relative residual a Laplace solve by conjugate gradients stops at, unless its caller needs fewer digits.
constexpr double solve_tolerance = 1e-10;

/// The sparse Cholesky factorization of a Laplace system, or conjugate gradients preconditioned by algebraic
/// multigrid.
template <class ConcurrencyTag>
class Laplace_solver {
 public:
  /// Factors `matrix` (its lower triangle) if `direct`; otherwise, or where the factorization fails (a pivot
  /// lost to rounding), builds the multigrid of conjugate gradients (`direct()` then says false). Takes the
  /// matrix: its room is given back once the factor or the multigrid's own copy is built.
  Laplace_solver(Eigen::SparseMatrix<double>&& matrix, bool direct) : direct_(direct) {
    if (direct_) {
      cholesky_.compute(matrix);
      direct_ = cholesky_.info() == Eigen::Success;
    }
    if (!direct_) multigrid_.emplace(std::move(matrix));
    matrix = Eigen::SparseMatrix<double>();
  }

  bool direct() const { return direct_; }

  /// The solution of `rhs`; conjugate gradients start from `guess` and stop at a residual of `tolerance`
  /// times |rhs| (a factorization solves exactly).
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs, const Eigen::VectorXd& guess, double tolerance = solve_tolerance) {
    if (direct_) return cholesky_.solve(rhs);
    Eigen::VectorXd x = guess;
    iterations += multigrid_->solve(rhs, x, tolerance, 2000);
    return x;
  }

  std::size_t iterations = 0;  ///< conjugate-gradient iterations so far

 private:
  bool direct_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> cholesky_;
  std::optional<Laplace_multigrid<ConcurrencyTag>> multigrid_;
};

template <class NamedParameters>
bool direct_solve(const NamedParameters& np, std::size_t unknowns) {
  const Harmonic_solver choice = parameters::value_or(np, internal_np::harmonic_solver, Harmonic_solver::automatic);
  return choice == Harmonic_solver::direct || (choice == Harmonic_solver::automatic && unknowns <= 200000);
}

/// -L_fb u_b: the right-hand side from the fixed values.
inline Eigen::VectorXd boundary_terms(const Neighborhood_graph& graph, const Large_vector<double>& weight,
                                      const Laplace_system& system, const Harmonic_boundary& boundary) {
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(Eigen::Index(system.unknowns));
  for (Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    if (system.row[v] < 0) continue;
    std::size_t e = graph.first_edge(v);
    for (const auto w : graph.neighbors(v)) {
      const double wvw = weight[e++];
      if (boundary.is_fixed(w)) rhs[system.row[v]] += wvw * boundary.fixed[w];
    }
  }
  return rhs;
}

/// Inside each discontinuity, the values continued as the logarithm of the distance to its center with the
/// flux through its rim (the net weighted difference from its points to their free neighbors).
inline void continue_logarithmically(const Neighborhood_graph& graph, const Large_vector<double>& weight,
                                     const Laplace_system& system, const std::vector<Discontinuity>& discontinuities,
                                     const Eigen::VectorXd& u, Harmonic_boundary& boundary) {
  using Vertex = Neighborhood_graph::Vertex;
  std::vector<double> flux(discontinuities.size(), 0.);
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    if (!boundary.is_fixed(v)) continue;
    std::size_t e = graph.first_edge(v);
    for (const Vertex w : graph.neighbors(v)) {
      const double wvw = weight[e++];
      if (system.row[w] >= 0) flux[boundary.inside[v]] += wvw * (u[system.row[w]] - boundary.fixed[v]);
    }
  }
  for (Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    if (!boundary.is_fixed(v)) continue;
    const Discontinuity& d = discontinuities[boundary.inside[v]];
    const double r = std::max(std::sqrt(CGAL::squared_distance(graph.point(v), d.center)), d.radius / 100);
    const double rim = d.kind == Discontinuity::Kind::source ? 0. : 1.;
    boundary.fixed[v] = rim + flux[boundary.inside[v]] / (2 * M_PI) * std::log(r / d.radius);
  }
}

/// The residual -L u at the free points, summed in double-double and rounded: sum_w w (u_w + c_vw - u_v), with
/// c the per-edge offsets `jump` (CSR order; none if null: a multivalued function's jumps across a cut).
template <class ConcurrencyTag>
Eigen::VectorXd double_double_residual(const Neighborhood_graph& graph, const Large_vector<double>& weight,
                                       const Laplace_system& system, const std::vector<Double_double>& u,
                                       const Large_vector<double>* jump = nullptr) {
  Eigen::VectorXd residual(Eigen::Index(system.unknowns));
  for_each_index<ConcurrencyTag>(graph.number_of_vertices(), [&](std::size_t i) {
    const auto v = Neighborhood_graph::Vertex(i);
    if (system.row[v] < 0) return;
    Double_double sum;
    std::size_t e = graph.first_edge(v);
    for (const auto w : graph.neighbors(v)) {
      const double wvw = weight[e];
      if (wvw != 0) sum = sum + (jump ? u[w] - u[v] + (*jump)[e] : u[w] - u[v]) * wvw;
      ++e;
    }
    residual[system.row[v]] = sum.value();
  });
  return residual;
}

/// Whether adding `correction` (per unknown) to `u` changes each point's differences to its neighbors (with
/// `jump`'s offsets) by at most `share` of the largest of them: then no gradient taken from those differences
/// turns by more than about `share` radians, and refining further cannot change the guide.
template <class ConcurrencyTag>
bool locally_negligible(const Neighborhood_graph& graph, const Laplace_system& system, const std::vector<Double_double>& u,
                        const Eigen::VectorXd& correction, const Large_vector<double>* jump, double share) {
  const std::size_t n = graph.number_of_vertices();
  std::vector<std::uint8_t> negligible(n, 1);
  for_each_index<ConcurrencyTag>(n, [&](std::size_t i) {
    const auto v = Neighborhood_graph::Vertex(i);
    if (system.row[v] < 0) return;
    const double cv = correction[system.row[v]];
    double change = 0, spread = 0;
    std::size_t e = graph.first_edge(v);
    for (const auto w : graph.neighbors(v)) {
      change = std::max(change, std::abs((system.row[w] >= 0 ? correction[system.row[w]] : 0.) - cv));
      spread = std::max(spread, std::abs((jump ? u[w] - u[v] + (*jump)[e] : u[w] - u[v]).value()));
      ++e;
    }
    negligible[v] = change <= share * spread;
  });
  return std::all_of(negligible.begin(), negligible.end(), [](std::uint8_t x) { return x != 0; });
}

/// A correction that turns no gradient by more than this many radians ends the refinement. It is also the
/// relative residual each correction is solved to: the correction needs no more accuracy than the test that
/// ends the rounds, and each round still gains six digits (far into a limb the rounds go on).
constexpr double negligible_turn = 1e-6;

/// Refines the free values of `u` (a solution of `system` in double precision) by corrections solved with
/// `solver` from double-double residuals, until a correction is `locally_negligible` (far into a limb, where
/// u's differences are below a double's resolution of u, that takes the extra digits; elsewhere one round),
/// no longer changes u (below 1e-30, about a double-double's resolution of values of order 1) or no longer
/// shrinks. Returns the last residual's norm. `jump` as in `double_double_residual`.
template <class ConcurrencyTag>
double refine_in_double_double(const Neighborhood_graph& graph, const Large_vector<double>& weight,
                               const Laplace_system& system, Laplace_solver<ConcurrencyTag>& solver, std::vector<Double_double>& u,
                               const Large_vector<double>* jump = nullptr) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(Eigen::Index(system.unknowns));
  double previous = std::numeric_limits<double>::infinity();
  for (int round = 0; round != 8; ++round) {
    const Eigen::VectorXd residual = double_double_residual<ConcurrencyTag>(graph, weight, system, u, jump);
    const Eigen::VectorXd correction = solver.solve(residual, zero, negligible_turn);
    const double change = correction.lpNorm<Eigen::Infinity>();
    if (!(change < 0.5 * previous)) return residual.norm();  // no longer converging (or not finite): keep u
    const bool last = locally_negligible<ConcurrencyTag>(graph, system, u, correction, jump, negligible_turn);
    for (Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v)
      if (system.row[v] >= 0) u[v] = u[v] + correction[system.row[v]];
    if (last || change <= 1e-30) break;
    previous = change;
  }
  return double_double_residual<ConcurrencyTag>(graph, weight, system, u, jump).norm();
}

/// The potential's normalized tangential gradient at every solved free point (zero elsewhere): the quadratic
/// fit's where it is well determined and within 90 degrees of the umbrella's piecewise-linear one, else the
/// latter. Differences of `u` are taken in double-double. The umbrellas are `store`'s where it kept them.
template <class ConcurrencyTag>
Vector_array potential_gradient(const Neighborhood_graph& graph, const Direction_field& field,
                                const Laplace_system& system, const std::vector<Double_double>& u, double min_cos,
                                const Umbrella_store* store = nullptr) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  Vector_array direction(n, Vector(0, 0, 0));
  const double h = graph.radius();
  const auto difference = [&](Vertex a, Vertex v) { return (u[a] - u[v]).value(); };
  for_each_block<ConcurrencyTag>(n, 1024, [&](std::size_t, std::size_t begin, std::size_t end) {
    Umbrella_builder builder(min_cos);
    std::vector<Umbrella_triangle> kept;
    for (std::size_t i = begin; i != end; ++i) {
      const auto v = Vertex(i);
      if (system.row[v] < 0) continue;
      const Frame frame(field.normal(v));
      const bool stored = store && store->kept(v);
      bool closed;  // (the builder's report; not needed here)
      if (stored) store->umbrella(graph, frame, v, kept);
      const std::vector<Umbrella_triangle>& umbrella = stored ? kept : builder.build(graph, field, v, closed);
      Planar sum;
      double total = 0;
      for (const Umbrella_triangle& t : umbrella) {
        const double da = difference(t.a, v), db = difference(t.b, v);
        const double det = t.pa.x * t.pb.y - t.pa.y * t.pb.x;  // twice the area
        if (!(det > 0)) continue;
        // The triangle's gradient times twice its area: area-weighted, the areas cancel.
        sum += Planar{t.pb.y * da - t.pa.y * db, -t.pb.x * da + t.pa.x * db};
        total += det;
      }
      if (!(total > 0) || !(sum.squared_length() > 0)) continue;
      Quadratic_fit fit;  // offsets in units of h
      fit.add({0, 0}, 0, 1);
      for (const Vertex w : graph.neighbors(v)) {
        const Vector d = graph.point(w) - graph.point(v);
        if (!same_sheet(field.normal(v), field.normal(w), d, min_cos)) continue;
        fit.add(frame.coordinates(d) * (1 / h), difference(w, v), std::exp(-d.squared_length() / (h * h)));
      }
      Planar gradient = sum;
      if (fit.samples() >= Quadratic_fit::quadratic_samples)
        if (const auto c = fit.coefficients()) {
          const Planar quadratic{(*c)(1), (*c)(2)};
          if (quadratic.x * sum.x + quadratic.y * sum.y > 0) gradient = quadratic;
        }
      // Normalized first: in a limb far from every source and sink the gradient is far below any length
      // tolerance of the tangent projection, its direction no less meaningful.
      const double length = std::sqrt(gradient.squared_length());
      if (length > 0) direction[v] = tangent_unit(frame.vector(gradient * (1 / length)), field.normal(v));
    }
  });
  return direction;
}

/// The relative residual of the potential's solves that only measure the flux through the rims.
constexpr double flux_tolerance = 1e-6;

/// The potential's solution in double-double with the system it solves (the free points' rows).
struct Harmonic_solution {
  Laplace_system system;
  std::vector<Double_double> value;
};

/// The harmonic potential on the Laplacian of edge weights `weight` (see `harmonic_guidance`); fills `result`'s
/// potential, its low parts and the solve's figures (not the guide), and returns the solution. With `keep`,
/// hands over its solver (null if nothing was solved), for another system with the same unknowns.
template <class ConcurrencyTag, class NamedParameters>
Harmonic_solution solve_potential(const Neighborhood_graph& graph, const Large_vector<double>& weight,
                                  const std::vector<Discontinuity>& discontinuities, const NamedParameters& np,
                                  Harmonic_guidance& result,
                                  std::unique_ptr<Laplace_solver<ConcurrencyTag>>* keep = nullptr) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  Harmonic_solution solution;
  Harmonic_boundary boundary = harmonic_boundary(graph, discontinuities);
  if (boundary.sources == 0 || boundary.sinks == 0)
    throw Invalid_input("harmonic guidance needs points inside at least one source and one sink (found " +
                        std::to_string(boundary.sources) + " in sources, " + std::to_string(boundary.sinks) +
                        " in sinks)");
  result.boundary_points = boundary.sources + boundary.sinks;

  // Components of the Laplacian (edges of positive weight) with no boundary point keep u = 0.5.
  const std::vector<std::uint32_t> component = positive_components<ConcurrencyTag>(graph, weight);
  std::vector<std::uint8_t> has_boundary(n, 0), solved(n, 0);
  for (Vertex v = 0; v != n; ++v) has_boundary[component[v]] |= boundary.is_fixed(v);
  const std::uint32_t components = n == 0 ? 0 : *std::max_element(component.begin(), component.end()) + 1;
  result.components_without_boundary = std::size_t(std::count(has_boundary.begin(), has_boundary.begin() + components, 0));
  for (Vertex v = 0; v != n; ++v) solved[v] = has_boundary[component[v]];
  solution.system = laplace_system(graph, weight, boundary, solved);
  const Laplace_system& system = solution.system;

  result.direct = direct_solve(np, system.unknowns);
  std::vector<Double_double>& u = solution.value;
  u.assign(n, 0.5);
  if (system.unknowns > 0) {
    auto owned = std::make_unique<Laplace_solver<ConcurrencyTag>>(std::move(solution.system.matrix), result.direct);
    Laplace_solver<ConcurrencyTag>& solver = *owned;
    result.direct = solver.direct();
    Eigen::VectorXd free = Eigen::VectorXd::Zero(Eigen::Index(system.unknowns));
    // The logarithm inside the discontinuities, then the free points again: the flux settles in two rounds.
    // The solves before the last only measure the flux, which a round still moves by far more than the
    // millionth those solves leave in it: they stop at flux_tolerance.
    free = solver.solve(boundary_terms(graph, weight, system, boundary), free, flux_tolerance);
    for (int round = 0; round != 2; ++round) {
      continue_logarithmically(graph, weight, system, discontinuities, free, boundary);
      free = solver.solve(boundary_terms(graph, weight, system, boundary), free, round == 0 ? flux_tolerance : solve_tolerance);
    }
    for (Vertex v = 0; v != n; ++v)
      if (system.row[v] >= 0) u[v] = free[system.row[v]];
      else if (boundary.is_fixed(v)) u[v] = boundary.fixed[v];
    const double rhs = boundary_terms(graph, weight, system, boundary).norm();
    const double residual = refine_in_double_double<ConcurrencyTag>(graph, weight, system, solver, u);
    result.residual = rhs > 0 ? residual / rhs : 0;
    result.iterations = solver.iterations;
    if (keep) *keep = std::move(owned);
  }
  result.potential.resize(n);
  result.potential_low.resize(n);
  for (Vertex v = 0; v != n; ++v) {
    result.potential[v] = u[v].value();
    result.potential_low[v] = (u[v] - Double_double(result.potential[v])).value();
  }
  return solution;
}

}  // namespace internal

/// The harmonic potential u (L u = 0 outside the discontinuities, L the umbrellas' cotangent Laplacian; 0 on the
/// sources' rims and 1 on the sinks', continued inside as the logarithm of the distance to the center) and its
/// normalized tangential gradient as a vector `Guide`. Components of the Laplacian with no source and no
/// sink get u = 0.5 and no direction.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam NamedParameters a sequence of named parameters
/// \param graph the graph \param field a field on `graph`: its normals decide the umbrellas and the
///   gradient's tangent planes (the field's directions are not used)
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{discontinuities}
///     \cgalParamDescription{the sources (u = 0 on their rims) and sinks (u = 1); at least one of each must
///       contain a point}
///     \cgalParamType{`std::vector<Discontinuity>`}
///     \cgalParamDefault{none (an error)}
///   \cgalParamNEnd
///   \cgalParamNBegin{harmonic_solver}
///     \cgalParamDescription{how the Laplace system is solved: sparse Cholesky, conjugate gradients
///       preconditioned by smoothed-aggregation multigrid (to a residual of 1e-10, at most 2,000 iterations
///       per solve), or the first up to 200,000 unknowns and the second above; conjugate gradients also where the
///       factorization fails}
///     \cgalParamType{`Harmonic_solver`}
///     \cgalParamDefault{`Harmonic_solver::automatic`}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_agreement_angle}
///     \cgalParamDescription{the umbrellas (the Laplacian's weights) and the gradient's fits use the
///       neighbors whose normals differ from the point's by at most this angle, in degrees}
///     \cgalParamType{`double`, in (0, 180]}
///     \cgalParamDefault{60}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the potential (in double-double: the value and its low part), its gradient as a guide and how
///   the solve went
/// \throws Invalid_input if the graph and the field differ in size, no point lies inside a source or none
///   inside a sink, `normal_agreement_angle` is outside (0, 180], or the Laplacian cannot be factored
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class NamedParameters = parameters::Default_named_parameters>
Harmonic_guidance harmonic_guidance(const Neighborhood_graph& graph, const Direction_field& field,
                                    const NamedParameters& np = parameters::default_values()) {
  if (field.size() != graph.number_of_vertices()) throw Invalid_input("harmonic_guidance: the graph and the field differ in size");
  const std::vector<Discontinuity> discontinuities =
      parameters::value_or(np, internal_np::discontinuities, std::vector<Discontinuity>());
  const double min_cos = internal::normal_agreement_cos(np);
  Harmonic_guidance result;
  internal::Umbrella_store umbrellas;
  const Large_vector<double> weight =
      internal::umbrella_weights<ConcurrencyTag>(graph, field, min_cos, result.open_umbrellas, nullptr, &umbrellas);
  const internal::Harmonic_solution u = internal::solve_potential<ConcurrencyTag>(graph, weight, discontinuities, np, result);
  result.guide.direction = internal::potential_gradient<ConcurrencyTag>(graph, field, u.system, u.value, min_cos, &umbrellas);
  result.guide.symmetry = 1;
  return result;
}

}  // namespace dirfield

#endif  // DIRFIELD_HARMONIC_GUIDANCE_H
