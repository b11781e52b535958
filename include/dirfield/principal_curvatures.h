// dirfield: principal curvatures and directions, from CGAL's jet fitting.
//
// `principal_curvatures(graph, field, np)` fits, at every point, a jet (`CGAL::Monge_via_jet_fitting` of degree
// `degree_fitting`, default 2) to its `curvature_neighbors` nearest points (default 40: on noisy patches too
// few points make the sagitta smaller than the noise and the curvature signs flip),
// with the Monge frame made to agree with the point's normal. Result per vertex (graph order): k1 >= k2 (positive
// where the surface bends toward the normal), the unit directions d1 (of k1) and d2, and the anisotropy
// confidence (|k_a| - |k_b|) / (|k_a| + |k_b|) in [0, 1], k_a the curvature of larger magnitude. `guide()` is
// the line field of the direction of larger |k| with that confidence: 0 at umbilics, where it means nothing.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PRINCIPAL_CURVATURES_H
#define DIRFIELD_PRINCIPAL_CURVATURES_H

#include <dirfield/Direction_field.h>
#include <dirfield/Guide.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/search/Point_tree.h>
#include <dirfield/internal/fitting/jet_fit.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/internal/fitting/tangent.h>
#include <dirfield/parameters.h>

#include <cmath>
#include <optional>
#include <vector>

namespace dirfield {

/// What `principal_curvatures` returns, per vertex (graph order): the principal curvatures and directions
/// from jet fitting, and the anisotropy confidence.
struct Principal_curvatures {
  ///@{
  Large_vector<double> k1, k2;  ///< k1 >= k2; positive where the surface bends toward the normal
  ///@}
  ///@{
  Vector_array d1, d2;          ///< unit, tangent: the directions of k1 and k2
  ///@}
  /// (|k_a| - |k_b|) / (|k_a| + |k_b|) in [0, 1], k_a the curvature of larger magnitude: 0 at umbilics.
  Large_vector<float> confidence;

  /// \returns the line guide (symmetry 2) of the direction of larger curvature magnitude, with the
  ///   anisotropy as confidence
  Guide guide() const {
    Guide g;
    g.symmetry = 2;
    g.direction.resize(k1.size());
    for (std::size_t v = 0; v != k1.size(); ++v) g.direction[v] = std::abs(k1[v]) >= std::abs(k2[v]) ? d1[v] : d2[v];
    g.confidence.assign(confidence.begin(), confidence.end());
    return g;
  }
};

/// The default `curvature_neighbors`: the number of nearest points each jet is fitted to.
constexpr unsigned default_curvature_neighbors = 40;

/// The principal curvatures and directions at every vertex, from a jet (`CGAL::Monge_via_jet_fitting` of
/// degree `degree_fitting`, default 2) fitted to its `curvature_neighbors` (default 40) nearest points, with
/// the Monge frame made to agree with the vertex's normal. Where the fit fails (the points do not span a
/// plane) the curvatures, the directions and the confidence are zero.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam NamedParameters a sequence of named parameters
/// \param graph the graph of the points \param field a field on `graph` (its normals orient the jets)
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{degree_fitting}
///     \cgalParamDescription{the jet's degree}
///     \cgalParamType{`int`: 2, 3 or 4}
///     \cgalParamDefault{2}
///   \cgalParamNEnd
///   \cgalParamNBegin{curvature_neighbors}
///     \cgalParamDescription{the number of nearest points, the vertex itself included, each jet is fitted to
///       (at least the jet's (d + 1)(d + 2) / 2 coefficients, at most the number of points): too few on a
///       noisy patch make the sagitta smaller than the noise and the curvature signs flip}
///     \cgalParamType{`unsigned int`}
///     \cgalParamDefault{`default_curvature_neighbors` (40)}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \pre `field.size() == graph.number_of_vertices()`
/// \returns per vertex (graph order) k1 >= k2, their directions and the anisotropy confidence
/// \throws Invalid_input for a degree outside 2 to 4, or fewer points than the jet needs
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class NamedParameters = parameters::Default_named_parameters>
Principal_curvatures principal_curvatures(const Neighborhood_graph& graph, const Direction_field& field,
                                          const NamedParameters& np = parameters::default_values()) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  const unsigned degree = unsigned(parameters::value_or(np, CGAL::internal_np::degree_fitting, 2));
  unsigned k = unsigned(parameters::value_or(np, internal_np::curvature_neighbors, default_curvature_neighbors));
  if (degree < 2 || degree > 4) throw Invalid_input("degree_fitting must be 2, 3 or 4 for curvatures");
  const unsigned needed = (degree + 1) * (degree + 2) / 2;
  if (n < needed) throw Invalid_input("principal curvatures need at least " + std::to_string(needed) + " points");
  k = std::max(k, needed);
  k = unsigned(std::min<std::size_t>(k, n));

  Principal_curvatures result;
  result.k1.assign(n, 0.);
  result.k2.assign(n, 0.);
  result.d1.assign(n, Vector(0, 0, 0));
  result.d2.assign(n, Vector(0, 0, 0));
  result.confidence.assign(n, 0.f);
  const internal::Point_tree tree(graph.points(), ConcurrencyTag());
  internal::for_each_block<ConcurrencyTag>(n, 1024, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<std::pair<std::uint32_t, double>> near;
    std::vector<Point> patch;
    for (std::size_t i = begin; i != end; ++i) {
      const auto v = Vertex(i);
      near.clear();
      tree.nearest(graph.point(v), k, near);
      patch.clear();
      patch.push_back(graph.point(v));  // first: the fit's origin
      for (const auto& [w, d2] : near)
        if (w != v) patch.push_back(graph.point(w));
      std::optional<internal::Monge_form> form = internal::fit_jet(patch, degree, 2);
      if (!form) continue;
      form->comply_wrt_given_normal(field.normal(v));
      const double a = form->principal_curvatures(0), b = form->principal_curvatures(1);
      result.k1[v] = a;
      result.k2[v] = b;
      result.d1[v] = internal::tangent_unit(form->maximal_principal_direction(), field.normal(v));
      result.d2[v] = internal::tangent_unit(form->minimal_principal_direction(), field.normal(v));
      const double big = std::max(std::abs(a), std::abs(b)), small = std::min(std::abs(a), std::abs(b));
      result.confidence[v] = big + small > 0 ? float((big - small) / (big + small)) : 0.f;
    }
  });
  return result;
}

}  // namespace dirfield

#endif  // DIRFIELD_PRINCIPAL_CURVATURES_H
