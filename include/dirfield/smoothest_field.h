// dirfield: the exact smoothest field (beyond the paper; after Knoeppel, Crane, Pinkall and Schroeder 2013).
//
// `smoothest_field(graph, field, np)` replaces the unconstrained directions by the minimizer of the quadratic
// smoothness energy over the graph,
//     Q(z) = sum over neighbor pairs {v, w} of w_vw |z_v - r_vw z_w|^2  +  sum over v of a_v |z_v - g_v|^2,
// normalized afterwards. z_v is v's direction as the N-th power of a complex number in v's tangent frame;
// w_vw the relaxation's weight exp(-|p_v - p_w|^2 / h^2) (zero where normals disagree); r_vw the N-th power of
// the rotation that transports w's frame into v's (the smallest rotation between the normals: the connection
// the relaxation uses); constrained vertices are fixed (hard constraints). The optional soft feature term is
// a `guide` (see Guide.h) with a_v = `guide_weight` times its confidence times v's total neighbor weight, as
// in relaxation. For unit z the first sum is the numerator of `smoothness_energy`, so the minimum of Q over
// all z is a lower bound of the energy of every unit field with these constraints (`lower_bound`, without a
// guide), and the normalized minimizer is the reference optimum for the wavefront and relaxation. It is not
// the minimum over unit fields (normalizing moves it off the quadratic minimum): relaxation can end slightly
// below it.
//
// Solver (internal/solvers/Smoothness_system.h): conjugate gradients on the Hermitian system, matrix-free over the
// graph's arrays, preconditioned by a multigrid V-cycle over the hierarchy of internal/field/Field_hierarchy.h
// (coarsest level: `coarsest_level_points`, default 2,000, solved by Eigen's sparse LDLT), with nested
// iteration: each level's solution prolonged to the next finer one as its starting guess. The iterations on
// the given graph then hardly grow with its size, where Jacobi preconditioning alone would need many times
// more. Stops at a relative residual of `solver_tolerance` (default 1e-6: a tighter tolerance no longer
// changes the energy in the digits that matter) or after `maximum_solver_iterations` (default 10,000; `converged` says which). With
// `multiresolution(false)` the whole system is solved by the sparse LDLT (small inputs only).
//
// A component of the graph (over edges of nonzero weight) with no constraint and no guide has the zero
// minimizer; it gets instead the minimizer over fields of a fixed total size, the eigenvector of the least
// eigenvalue (Knoeppel et al. 2013; internal/solvers/least_eigenvector.h), counted in `unconstrained_components`.
// Points where the minimizer vanishes (an isolated zero, a singularity falling on a point) keep their
// directions (`vanishing`); one that has none takes its neighbors' mean (transported), or its frame's first
// axis where that vanishes too.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_SMOOTHEST_FIELD_H
#define DIRFIELD_SMOOTHEST_FIELD_H

#include <dirfield/Direction_field.h>
#include <dirfield/Guide.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/field_analysis.h>
#include <dirfield/internal/field/Edge_weights.h>
#include <dirfield/internal/field/Field_hierarchy.h>
#include <dirfield/internal/solvers/Smoothness_system.h>
#include <dirfield/internal/field/direction_estimate.h>
#include <dirfield/internal/solvers/least_eigenvector.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/parameters.h>

#include <cmath>
#include <complex>
#include <functional>
#include <vector>

namespace dirfield {

/// What `smoothest_field` did: the energy reached, its lower bound, and how the solve went.
struct Smoothest_field_result {
  double energy = 0;                    ///< smoothness energy of the normalized result, in [0, 2]
  double lower_bound = 0;               ///< the quadratic energy of the minimizer (the smoothness terms), same scale
  std::size_t iterations = 0;           ///< conjugate-gradient iterations on the given graph
  std::size_t coarse_iterations = 0;    ///< on all coarser levels together
  double residual = 0;                  ///< relative residual on the given graph
  bool converged = false;               ///< reached `solver_tolerance` within `maximum_solver_iterations`
  std::size_t levels = 1;               ///< levels solved (the coarser ones plus the given graph)
  std::size_t free_vertices = 0;        ///< unknowns on the given graph (the unconstrained components' included)
  std::size_t unconstrained_components = 0;  ///< components with no constraint and no guide: least eigenvectors
  std::size_t vanishing = 0;                 ///< points where the minimizer vanishes: left unchanged
  bool cancelled = false;  ///< the callback stopped the solve (the field is the last iterate's)
};

/// The default relative residual of the exact solve.
constexpr double default_solver_tolerance = 1e-6;

/// The exact smoothest field: replaces the unconstrained directions by the normalized minimizer of the
/// quadratic smoothness energy over the graph, with the constrained vertices fixed and the guide, if any, as
/// a soft term (see the header comment). A component with no constraint and no guide gets the eigenvector
/// of the least eigenvalue.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam NamedParameters a sequence of named parameters
/// \param graph the graph \param field a field on `graph`; its unconstrained directions are replaced
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{guide}
///     \cgalParamDescription{the soft feature term a_v |z_v - g_v|^2, a_v its weight}
///     \cgalParamType{`Guide`, one direction per vertex, passed by `std::cref`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
///   \cgalParamNBegin{guide_weight}
///     \cgalParamDescription{a_v is this weight times the guide's confidence times v's total neighbor weight,
///       as in relaxation}
///     \cgalParamType{`double`, nonnegative and finite}
///     \cgalParamDefault{`default_guide_weight` (1)}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_agreement_angle}
///     \cgalParamDescription{neighbors whose normals differ by more than this angle, in degrees, get no
///       weight}
///     \cgalParamType{`double`, in (0, 180]}
///     \cgalParamDefault{60}
///   \cgalParamNEnd
///   \cgalParamNBegin{solver_tolerance}
///     \cgalParamDescription{the relative residual at which the conjugate gradients stop}
///     \cgalParamType{`double`, in (0, 1)}
///     \cgalParamDefault{`default_solver_tolerance` (1e-6)}
///   \cgalParamNEnd
///   \cgalParamNBegin{maximum_solver_iterations}
///     \cgalParamDescription{the conjugate-gradient iterations at most, per level (`converged` says whether
///       the given graph's solve reaches the tolerance within them)}
///     \cgalParamType{`std::size_t`}
///     \cgalParamDefault{10,000}
///   \cgalParamNEnd
///   \cgalParamNBegin{multiresolution}
///     \cgalParamDescription{whether to solve by nested iteration over coarser levels, with a multigrid
///       preconditioner; `false` solves the whole system by a sparse LDLT factorization (small inputs only)}
///     \cgalParamType{`bool`}
///     \cgalParamDefault{`true`}
///   \cgalParamNEnd
///   \cgalParamNBegin{coarsest_level_points}
///     \cgalParamDescription{coarser levels are built until one has at most this many points; that one is
///       solved directly}
///     \cgalParamType{`std::size_t`}
///     \cgalParamDefault{2,000}
///   \cgalParamNEnd
///   \cgalParamNBegin{transport_directions}
///     \cgalParamDescription{as in `smoothness_energy`, for the result's `energy` only (the minimization
///       transports by the smallest rotation between the normals)}
///     \cgalParamType{`bool`}
///     \cgalParamDefault{`true`}
///   \cgalParamNEnd
///   \cgalParamNBegin{callback}
///     \cgalParamDescription{called on this thread during the given graph's solves with their progress in
///       [0, 1]; returning false stops them (`cancelled`: the field is the last iterate's)}
///     \cgalParamType{`std::function<bool(double)>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the energy reached, its lower bound, and how the solve went
/// \throws Invalid_input if the graph, the field (or the guide) differ in size, or a parameter is out of its
///   range
/// \throws Invalid_input if the coarsest level's (with `multiresolution(false)`, the whole) system
///   cannot be factored
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class NamedParameters = parameters::Default_named_parameters>
Smoothest_field_result smoothest_field(const Neighborhood_graph& graph, Direction_field& field,
                                       const NamedParameters& np = parameters::default_values()) {
  using parameters::value_or;
  using internal::Complex;
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  if (field.size() != n) throw Invalid_input("smoothest_field: the graph and the field differ in size");
  const double tolerance = value_or(np, internal_np::solver_tolerance, default_solver_tolerance);
  if (!(tolerance > 0 && tolerance < 1)) throw Invalid_input("solver_tolerance must be in (0, 1)");
  const std::size_t maximum_iterations = value_or(np, internal_np::maximum_solver_iterations, std::size_t(10000));
  const double min_cos = internal::normal_agreement_cos(np);
  const std::function<bool(double)> callback = parameters::progress_callback(np);
  const Guide* guide = nullptr;
  double guide_weight = 0;
  if constexpr (!parameters::is_default_parameter<NamedParameters, internal_np::guide_t>::value) {
    guide = &CGAL::parameters::get_parameter_reference(np, internal_np::guide);
    guide_weight = value_or(np, internal_np::guide_weight, default_guide_weight);
    if (!(guide_weight >= 0) || !std::isfinite(guide_weight)) throw Invalid_input("guide_weight must be nonnegative and finite");
    if (guide->direction.size() != n) throw Invalid_input("the guide and the graph differ in size");
  }

  Smoothest_field_result result;
  internal::Field_hierarchy hierarchy;
  if (value_or(np, internal_np::multiresolution, true))
    hierarchy = internal::build_field_hierarchy<ConcurrencyTag>(
        graph, field, guide, min_cos, value_or(np, internal_np::coarsest_level_points, default_multigrid_coarsest_points));
  const std::size_t levels = hierarchy.levels.size() + 1;
  result.levels = levels;
  std::vector<internal::Smoothness_system> systems;
  for (std::size_t l = 0; l != levels; ++l)
    systems.push_back(internal::Smoothness_system::build(
        l == 0 ? graph : hierarchy.levels[l - 1].graph, l == 0 ? field : hierarchy.levels[l - 1].field, min_cos,
        !guide ? nullptr : l == 0 ? guide : &hierarchy.levels[l - 1].guide, guide_weight, ConcurrencyTag()));
  std::vector<internal::Level_transfer> transfers;
  for (std::size_t l = 0; l + 1 < levels; ++l) transfers.emplace_back(systems[l], hierarchy.levels[l], ConcurrencyTag());
  const internal::Direct_solver coarsest(systems.back());
  std::vector<double> scale(levels, 1.);
  const internal::Multigrid multigrid(systems, transfers, scale, coarsest);

  // Nested iteration: the coarsest level solved directly, each solution prolonged to the next finer level as
  // its guess, and conjugate gradients there with the V-cycle below it as preconditioner.
  internal::Complex_array x;
  {
    const internal::Smoothness_system& s = systems.back();
    internal::Complex_array b(s.size());
    for (std::size_t v = 0; v != s.size(); ++v) b[v] = s.is_free(v) ? s.rhs(v) : internal::Complex(0, 0);
    coarsest.solve(b, x);
    for (std::size_t v = 0; v != s.size(); ++v)
      if (s.is_fixed(v)) x[v] = s.fixed_value(v);
  }
  for (std::size_t l = levels - 1; l-- > 0;) {
    const internal::Smoothness_system& s = systems[l];
    const internal::Smoothness_system& coarse = systems[l + 1];
    // The coarse system stands for P^H A P: scaled to agree with it on the (free part of the) coarse solution.
    scale[l + 1] = internal::coarse_form_scale<ConcurrencyTag>(s, coarse, transfers[l], x);
    internal::Complex_array guess(s.size(), internal::Complex(0, 0));
    transfers[l].template prolong_add<ConcurrencyTag>(x, guess);
    x = std::move(guess);
    double residual = 0;
    const std::function<bool(double)> keep_going = [&](double progress) {
      if (!callback || callback(progress)) return true;
      result.cancelled = true;
      return false;
    };
    const std::size_t iterations = internal::conjugate_gradients<ConcurrencyTag>(
        s, x, [&](const internal::Complex_array& r, internal::Complex_array& z) { multigrid.template v_cycle<ConcurrencyTag>(l, r, z); },
        tolerance, maximum_iterations, residual, l == 0 ? keep_going : std::function<bool(double)>());
    if (l > 0) {
      result.coarse_iterations += iterations;
    } else {
      result.iterations = iterations;
      result.residual = residual;
    }
  }
  if (levels == 1) {  // solved directly: report its residual
    const internal::Smoothness_system& s = systems[0];
    result.residual = std::sqrt(internal::block_sum<ConcurrencyTag>(n, [&](std::size_t v) {
      return s.is_free(v) ? std::norm(s.rhs(v) - s.row_product(x, v)) : 0.;
    })) / std::max(1e-300, std::sqrt(internal::block_sum<ConcurrencyTag>(n, [&](std::size_t v) {
      return s.is_free(v) ? std::norm(s.rhs(v)) : 0.;
    })));
  }
  internal::Smoothness_system& s = systems[0];
  result.converged = result.residual <= tolerance;
  result.unconstrained_components = s.unanchored_components();
  std::vector<std::uint8_t> solved(n);
  for (std::size_t v = 0; v != n; ++v) solved[v] = !s.is_fixed(v);  // free or unanchored
  result.free_vertices = std::size_t(std::count(solved.begin(), solved.end(), std::uint8_t(1)));
  if (result.unconstrained_components > 0 && !result.cancelled) {
    internal::Complex_array eigen;
    const std::function<bool(double)> keep_going = [&](double progress) { return !callback || callback(progress); };
    result.cancelled = !internal::least_eigenvectors<ConcurrencyTag>(systems, transfers, tolerance, maximum_iterations,
                                                                      keep_going, eigen, result.iterations,
                                                                      result.coarse_iterations);
    for (std::size_t v = 0; v != n; ++v)
      if (s.is_free(v)) x[v] = eigen[v];  // the unanchored vertices, free now
  }
  result.lower_bound = s.template normalized_energy<ConcurrencyTag>(x);
  std::vector<internal::Planar> z(n);
  for (std::size_t v = 0; v != n; ++v) {
    if (!solved[v]) continue;
    if (std::norm(x[v]) > 1e-30) {
      z[v] = internal::to_planar(x[v]);
      continue;
    }
    ++result.vanishing;
    if (field.is_directed(Vertex(v))) continue;
    internal::Complex mean(0, 0);
    std::size_t e = graph.first_edge(Vertex(v));
    for (const Vertex w : graph.neighbors(Vertex(v))) mean += s.coefficient(e++) * x[w];
    z[v] = internal::to_planar(std::norm(mean) > 1e-30 ? mean : internal::Complex(1, 0));
  }
  internal::set_from_powers<ConcurrencyTag>(field, z);
  result.energy = smoothness_energy<ConcurrencyTag>(graph, field, np);
  return result;
}

}  // namespace dirfield

#endif  // DIRFIELD_SMOOTHEST_FIELD_H
