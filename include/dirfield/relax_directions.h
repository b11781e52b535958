// dirfield: relaxation, the paper's "Smoothing the directions".
//
// `relax_directions(graph, field, np)` runs passes that recompute every unconstrained vertex from all its
// neighbors (whose normals agree), each weighted by exp(-|p_i - p|^2 / h^2) (Eq. 2, as an average).
// Constrained vertices never change. Three orders:
//  - `Relaxation_order::jacobi` (default): every vertex from the previous pass's field (a double buffer),
//    in parallel; deterministic at any thread count. The vertex's own direction counts too, with weight 1
//    (it is the point at distance 0): that damping keeps simultaneous updates from oscillating.
//  - `Relaxation_order::gauss_seidel`: in place, in a given order (`update_order`, e.g. the wavefront's
//    conquest order; default the vertex order); sequential. Each update minimizes the vertex's share of
//    the smoothness energy, so the energy never increases.
//  - `Relaxation_order::block_gauss_seidel` (the default with `multiresolution`): Gauss-Seidel in the vertex
//    order within fixed blocks of 4,096 consecutive vertices (compact patches: the graph's vertices are in
//    spatial order), Jacobi between blocks, without the self term; in parallel, deterministic at any thread
//    count (the blocks are fixed, not the threads'). A pass gains more than a Jacobi pass: within a block
//    each update already sees its neighbors' new directions.
// Options: the number of passes (`number_of_iterations`, default 10); the radius of each pass
// (`relaxation_radii`, a std::vector<double>: the paper's growing h; a pass's neighbors are the graph's
// within that radius; default: the graph's radius for every pass); a stop tolerance on the relative change of
// the smoothness energy (`energy_tolerance`, default 0: run every pass); progress and cancellation through
// CGAL's `callback`, called after each pass. A `guide` (see Guide.h) adds its direction to every update with
// weight `guide_weight` (default 1) times its confidence times the point's total neighbor weight.
//
// Multiresolution (`multiresolution(true)`, beyond the paper): relaxation is local, each pass spreads
// information one neighborhood further, so on large clouds the field's coarse shape settles only after very
// many passes. Then a hierarchy of coarser subsets is built first (internal/field/Field_hierarchy.h, down to
// `coarsest_level_points`, default 10,000), each with its own graph and the constrained points' directions:
// the coarsest level (the given graph itself if it is that small) gets the wavefront if some of its points
// have no direction yet, and is relaxed to convergence (energy tolerance 1e-4, within 100 passes or
// `number_of_iterations` if that is more); each
// level's field is prolonged to the next finer one and relaxed there for `number_of_iterations` passes (every
// level in the `relaxation_order`, by default block Gauss-Seidel), and the passes asked for then run on the
// given graph. So the fine-level wavefront is not needed: the initial directions are enough. Constraints hold
// at every level. Not combined with `relaxation_radii`.
// Why 10,000: a coarser level resolves small sources and sinks with a handful of points, too weak to hold
// the field: the coarse field then has spurious singularities that the finer levels do not remove.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_RELAX_DIRECTIONS_H
#define DIRFIELD_RELAX_DIRECTIONS_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/field_analysis.h>
#include <dirfield/internal/field/Edge_weights.h>
#include <dirfield/internal/field/Field_hierarchy.h>
#include <dirfield/internal/field/direction_estimate.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/parameters.h>
#include <dirfield/propagate_directions.h>

#include <functional>
#include <numeric>
#include <vector>

namespace dirfield {

/// The order of the updates in a relaxation pass (named parameter `relaxation_order`): `jacobi` (default),
/// every vertex from the previous pass's field, in parallel; `gauss_seidel`, in place, in `update_order`;
/// `block_gauss_seidel` (default with `multiresolution`), in place within fixed blocks, in parallel.
enum class Relaxation_order { jacobi, gauss_seidel, block_gauss_seidel };

/// What `relax_directions` did: the passes run and the smoothness energy along the way.
struct Relaxation_result {
  std::size_t passes = 0;       ///< passes run
  /// Smoothness energy before the first pass and after each pass run. With `block_gauss_seidel` the entries
  /// before the last are each pass's own sums, over neighbors partly updated already in that pass (its
  /// block's earlier vertices): an estimate of the energy before it; the last entry is exact.
  std::vector<double> energy;
  bool converged = false;       ///< stopped early by `energy_tolerance`
  bool cancelled = false;       ///< stopped by the callback
  std::size_t levels = 1;       ///< levels relaxed (with `multiresolution`: the coarser ones plus the given graph)
};

/// Relaxation: passes that recompute every unconstrained vertex from its neighbors whose normals agree,
/// weighted by exp(-|p_i - p|^2 / h^2) (Eq. 2, as an average), after a multiresolution start if asked (see
/// the header comment). Constrained vertices never change.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam NamedParameters a sequence of named parameters
/// \param graph the graph \param field a field on `graph`; its unconstrained directions are relaxed
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{number_of_iterations}
///     \cgalParamDescription{the number of passes (with `multiresolution`, also on each coarser level)}
///     \cgalParamType{`int`, nonnegative}
///     \cgalParamDefault{10}
///   \cgalParamNEnd
///   \cgalParamNBegin{relaxation_order}
///     \cgalParamDescription{the order of the updates in a pass: every vertex from the previous pass's field,
///       in parallel (`jacobi`); in place in `update_order`, sequentially (`gauss_seidel`); or in place
///       within fixed blocks of vertices, the blocks in parallel (`block_gauss_seidel`)}
///     \cgalParamType{`Relaxation_order`}
///     \cgalParamDefault{`Relaxation_order::jacobi`; `Relaxation_order::block_gauss_seidel` with
///       `multiresolution`}
///   \cgalParamNEnd
///   \cgalParamNBegin{update_order}
///     \cgalParamDescription{the order of the `gauss_seidel` passes, for instance the wavefront's order of
///       conquest}
///     \cgalParamType{a range listing every vertex once (checked by its size), passed by `std::cref`}
///     \cgalParamDefault{the vertex order}
///   \cgalParamNEnd
///   \cgalParamNBegin{relaxation_radii}
///     \cgalParamDescription{the radius h of each pass, the last repeated for the passes beyond (the paper's
///       growing h): a pass's neighbors are the graph's within its radius; not with `multiresolution`}
///     \cgalParamType{`std::vector<double>`, each positive and finite}
///     \cgalParamDefault{empty: the graph's radius for every pass}
///   \cgalParamNEnd
///   \cgalParamNBegin{energy_tolerance}
///     \cgalParamDescription{relaxation stops (`converged`) once a pass changes the smoothness energy by at
///       most this share of it; 0 runs every pass}
///     \cgalParamType{`double`}
///     \cgalParamDefault{0}
///   \cgalParamNEnd
///   \cgalParamNBegin{guide}
///     \cgalParamDescription{a guide whose direction every update adds with weight `guide_weight` times its
///       confidence times the vertex's total neighbor weight}
///     \cgalParamType{`Guide`, one direction per vertex, passed by `std::cref`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
///   \cgalParamNBegin{guide_weight}
///     \cgalParamDescription{the guide's weight: 0 is pure smoothness, a large weight follows the guide}
///     \cgalParamType{`double`, nonnegative and finite}
///     \cgalParamDefault{`default_guide_weight` (1)}
///   \cgalParamNEnd
///   \cgalParamNBegin{multiresolution}
///     \cgalParamDescription{whether to relax a hierarchy of coarser subsets first, each prolonged to the
///       next finer one}
///     \cgalParamType{`bool`}
///     \cgalParamDefault{`false`}
///   \cgalParamNEnd
///   \cgalParamNBegin{coarsest_level_points}
///     \cgalParamDescription{with `multiresolution`: coarser levels are built until one has at most this many
///       points}
///     \cgalParamType{`std::size_t`}
///     \cgalParamDefault{10,000}
///   \cgalParamNEnd
///   \cgalParamNBegin{direction_estimator, wavefront_order}
///     \cgalParamDescription{with `multiresolution`, the wavefront's (as in `propagate_directions`) on the
///       coarsest level, where some of its points have no direction}
///     \cgalParamType{`Direction_estimator`; `Wavefront_order`}
///     \cgalParamDefault{`Direction_estimator::linear_fit`; `Wavefront_order::geodesic`}
///   \cgalParamNEnd
///   \cgalParamNBegin{transport_directions}
///     \cgalParamDescription{how neighbors' directions are brought into the tangent plane: by the smallest
///       rotation between the normals (`true`) or by the paper's projection (`false`)}
///     \cgalParamType{`bool`}
///     \cgalParamDefault{`true`}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_agreement_angle}
///     \cgalParamDescription{neighbors whose normals differ by more than this angle, in degrees, are not
///       averaged}
///     \cgalParamType{`double`, in (0, 180]}
///     \cgalParamDefault{60}
///   \cgalParamNEnd
///   \cgalParamNBegin{callback}
///     \cgalParamDescription{called on this thread after each pass on the given graph with the share of the
///       passes run; returning false stops (`cancelled`)}
///     \cgalParamType{`std::function<bool(double)>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the passes run, the smoothness energy along the way, and whether the tolerance or the callback
///   stopped it
/// \throws Invalid_input if the graph, the field (or the guide, or `update_order`) differ in size, or a
///   parameter is out of its range (`relaxation_radii` with `multiresolution` included)
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class NamedParameters = parameters::Default_named_parameters>
Relaxation_result relax_directions(const Neighborhood_graph& graph, Direction_field& field,
                                   const NamedParameters& np = parameters::default_values());

namespace internal {

/// The multiresolution part of `relax_directions`: relaxes the coarser levels and prolongs the result into
/// `field`; returns the number of coarser levels. `graph_weights` gets the given graph's edge weights if the
/// prolongation computed them (they depend on the normals alone, and the passes that follow reuse them).
template <class ConcurrencyTag, class NamedParameters>
std::size_t relax_coarser_levels(const Neighborhood_graph& graph, Direction_field& field, const Guide* guide,
                                 double guide_weight, std::size_t passes, Relaxation_order order,
                                 const NamedParameters& np, Edge_weights& graph_weights) {
  using parameters::value_or;
  const double min_cos = normal_agreement_cos(np);
  const std::size_t coarsest_points =
      value_or(np, internal_np::coarsest_level_points, default_multiresolution_coarsest_points);
  Field_hierarchy hierarchy = build_field_hierarchy<ConcurrencyTag>(graph, field, guide, min_cos, coarsest_points);
  const auto shared = parameters::normal_agreement_angle(value_or(np, internal_np::normal_agreement_angle,
                                                                  default_normal_agreement_degrees))
                          .transport_directions(value_or(np, internal_np::transport_directions, true))
                          .relaxation_order(order);
  // The coarsest level (the given one if it is small) gets the wavefront if some points have no direction.
  const Neighborhood_graph& coarsest_graph = hierarchy.levels.empty() ? graph : hierarchy.levels.back().graph;
  Direction_field& coarsest_field = hierarchy.levels.empty() ? field : hierarchy.levels.back().field;
  for (Neighborhood_graph::Vertex v = 0; v != coarsest_field.size(); ++v)
    if (!coarsest_field.is_directed(v)) {
      propagate_directions<ConcurrencyTag>(
          coarsest_graph, coarsest_field,
          parameters::extend(shared)
              .direction_estimator(value_or(np, internal_np::direction_estimator, Direction_estimator::linear_fit))
              .wavefront_order(value_or(np, internal_np::wavefront_order, Wavefront_order::geodesic)));
      break;
    }
  const std::size_t levels = hierarchy.levels.size();
  for (std::size_t l = levels; l-- > 0;) {
    Coarse_level& level = hierarchy.levels[l];
    const bool is_coarsest = l + 1 == levels;
    const auto level_np = parameters::extend(shared)
                              .number_of_iterations(is_coarsest ? std::max<std::size_t>(100, passes) : passes)
                              .energy_tolerance(is_coarsest ? 1e-4 : 0.);
    if (guide)
      relax_directions<ConcurrencyTag>(level.graph, level.field,
                                       parameters::extend(level_np).guide(std::cref(level.guide)).guide_weight(guide_weight));
    else
      relax_directions<ConcurrencyTag>(level.graph, level.field, level_np);
    // The level is freed as soon as it is prolonged, its graph and field before the finer weights exist.
    const std::vector<Planar> powers = field_powers<ConcurrencyTag>(level.field);
    level.graph = {};
    level.field = {};
    level.guide = {};
    const Neighborhood_graph& finer_graph = l == 0 ? graph : hierarchy.levels[l - 1].graph;
    Direction_field& finer_field = l == 0 ? field : hierarchy.levels[l - 1].field;
    Edge_weights weights = edge_weights<ConcurrencyTag>(finer_graph, finer_field, finer_graph.radius(), min_cos);
    prolong<ConcurrencyTag>(finer_graph, finer_field, weights, level, powers);
    hierarchy.levels.pop_back();
    if (l == 0) graph_weights = std::move(weights);
  }
  return levels;
}

/// `relax_directions`, starting from `weights` where they are the ones a pass needs (as the wavefront leaves
/// them: the graph's radius, the same agreement angle), computing them otherwise.
template <class ConcurrencyTag, class NamedParameters>
Relaxation_result relax_directions(const Neighborhood_graph& graph, Direction_field& field, const NamedParameters& np,
                                   Edge_weights weights) {
  using Vertex = Neighborhood_graph::Vertex;
  using parameters::value_or;
  const std::size_t n = graph.number_of_vertices();
  if (field.size() != n) throw Invalid_input("relax_directions: the graph and the field differ in size");
  const std::size_t passes = std::size_t(value_or(np, CGAL::internal_np::number_of_iterations, 10));
  const std::vector<double> radii = value_or(np, internal_np::relaxation_radii, std::vector<double>());
  for (double r : radii)
    if (!(r > 0) || !std::isfinite(r)) throw Invalid_input("relaxation_radii must be positive and finite");
  const double tolerance = value_or(np, internal_np::energy_tolerance, 0.);
  bool multiresolution = false;
  if constexpr (!parameters::is_default_parameter<NamedParameters, internal_np::multiresolution_t>::value)
    multiresolution = value_or(np, internal_np::multiresolution, false);
  const Relaxation_order relaxation_order = value_or(
      np, internal_np::relaxation_order, multiresolution ? Relaxation_order::block_gauss_seidel : Relaxation_order::jacobi);
  internal::Estimate_options options{field.symmetry(), value_or(np, internal_np::transport_directions, true), false};
  if constexpr (!parameters::is_default_parameter<NamedParameters, internal_np::guide_t>::value) {
    options.guide = &CGAL::parameters::get_parameter_reference(np, internal_np::guide);
    options.guide_weight = value_or(np, internal_np::guide_weight, default_guide_weight);
    if (!(options.guide_weight >= 0) || !std::isfinite(options.guide_weight))
      throw Invalid_input("guide_weight must be nonnegative and finite");
    if (options.guide->direction.size() != n) throw Invalid_input("the guide and the graph differ in size");
  }
  const double min_cos = internal::normal_agreement_cos(np);
  const std::function<bool(double)> callback = parameters::progress_callback(np);

  std::vector<Vertex> update_order;  // (only the sequential Gauss-Seidel passes follow it)
  if constexpr (!parameters::is_default_parameter<NamedParameters, internal_np::update_order_t>::value) {
    const auto& given = CGAL::parameters::get_parameter_reference(np, internal_np::update_order);
    update_order.reserve(n);
    for (const auto v : given) update_order.push_back(Vertex(v));  // (assign() here trips GCC 12's -Wnonnull)
    if (update_order.size() != n) throw Invalid_input("update_order must list every vertex once");
  } else if (relaxation_order == Relaxation_order::gauss_seidel) {
    update_order.resize(n);
    std::iota(update_order.begin(), update_order.end(), Vertex(0));
  }

  Relaxation_result result;
  if (multiresolution) {
    if (!radii.empty()) throw Invalid_input("relaxation_radii cannot be combined with multiresolution");
    result.levels += internal::relax_coarser_levels<ConcurrencyTag>(graph, field, options.guide, options.guide_weight,
                                                                    passes, relaxation_order, np, weights);
  }
  auto weights_for_pass = [&](std::size_t pass) {
    const double h = radii.empty() ? graph.radius() : radii[std::min(pass, radii.size() - 1)];
    if (weights.weight.size() != graph.number_of_edges() || weights.radius != h || weights.min_normal_cos != min_cos)
      weights = internal::edge_weights<ConcurrencyTag>(graph, field, h, min_cos, !radii.empty());
  };
  const auto all = [](Vertex) { return true; };
  const std::size_t blocks = (n + internal::energy_block - 1) / internal::energy_block;
  Vector_array previous;
  for (std::size_t pass = 0; pass != passes; ++pass) {
    weights_for_pass(pass);
    if (relaxation_order != Relaxation_order::gauss_seidel) {
      // Jacobi reads every neighbor from the previous pass's field; block Gauss-Seidel reads those of its own
      // block as they are now, and needs no damping. One sweep computes the new field and, from the same
      // sums, the energy of the old one (for blocks: of the field as the sweep sees it).
      internal::Energy_sums sums(blocks);
      previous = field.directions();
      Vector_array& current = field.directions();
      const auto update = [&](std::size_t b, std::size_t begin, std::size_t end, const auto& direction_of, double self_weight) {
        for (std::size_t v = begin; v != end; ++v) {
          const internal::Estimate e =
              internal::estimate_direction(graph, field, weights, Vertex(v), options, all, self_weight, direction_of);
          if (field.is_directed(Vertex(v))) sums.add(b, e);
          if (!field.is_constrained(Vertex(v)) && e.direction != CGAL::NULL_VECTOR) current[v] = e.direction;
        }
      };
      internal::for_each_block<ConcurrencyTag>(n, internal::energy_block, [&](std::size_t b, std::size_t begin, std::size_t end) {
        // (The direction source is chosen here, once per block, not per edge.)
        const auto in_block = [&](Vertex w) -> const Vector& {
          return w - begin < end - begin ? current[w] : previous[w];  // unsigned: one comparison
        };
        const auto old = [&](Vertex w) -> const Vector& { return previous[w]; };
        if (relaxation_order == Relaxation_order::block_gauss_seidel)
          update(b, begin, end, in_block, 0.);
        else
          update(b, begin, end, old, 1.);
      });
      result.energy.push_back(sums.energy());
    } else {
      result.energy.push_back(internal::smoothness_energy<ConcurrencyTag>(graph, field, weights, options.transport));
      for (const Vertex v : update_order) {
        if (field.is_constrained(v)) continue;
        // No self term here: the update is then the exact minimizer of v's share of the energy.
        const Vector d = internal::estimate_direction(graph, field, weights, v, options, all).direction;
        if (d != CGAL::NULL_VECTOR) field.directions()[v] = d;
      }
    }
    ++result.passes;
    const std::size_t k = result.energy.size();
    if (tolerance > 0 && k >= 2 &&
        std::abs(result.energy[k - 2] - result.energy[k - 1]) <= tolerance * std::max(result.energy[k - 2], 1e-300)) {
      result.converged = true;
      break;
    }
    if (callback && !callback(double(pass + 1) / double(passes))) {
      result.cancelled = true;
      break;
    }
  }
  weights_for_pass(result.passes == 0 ? 0 : result.passes - 1);  // zero passes: no weights yet
  result.energy.push_back(internal::smoothness_energy<ConcurrencyTag>(graph, field, weights, options.transport));
  return result;
}

}  // namespace internal

template <class ConcurrencyTag, class NamedParameters>
Relaxation_result relax_directions(const Neighborhood_graph& graph, Direction_field& field,
                                   const NamedParameters& np) {
  return internal::relax_directions<ConcurrencyTag>(graph, field, np, internal::Edge_weights());
}

}  // namespace dirfield

#endif  // DIRFIELD_RELAX_DIRECTIONS_H
