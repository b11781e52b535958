// dirfield: a scalar given at the samples (a potential, a distance, ...), evaluated anywhere on the surface.
//
//   dirfield::Scalar_sampler potential(graph, field.normals(), harmonic.potential);
//   double u = potential(x);
//
// The value at x is the constant term of the weighted least-squares quadratic fit (linear where fewer than
// 12 samples are used), in the tangent plane of the sample nearest x, of the values within twice
// `neighbor_radius` r (default: the graph's radius h) of x (where fewer than 6 are, the 6 nearest),
// weighted by exp(-d^2 / r^2) (1 - d^2 / (2 r)^2)^2; where the fit is ill-conditioned, their weighted mean.
// The weight falls smoothly to zero at the support's edge, so the value is continuous in x: with the
// Gaussian cut at r (a sample entering with weight 1/e) it jumped by 1e-4 where the bunny's area-balanced
// potential changes by 2e-3 over a whole ear, and 7 of its triangles flipped in the map onto the sphere,
// none now. Points with no sample within 2 r get NaN. The graph, the normals and the values must outlive
// the sampler; calls are thread-safe.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_SCALAR_SAMPLER_H
#define DIRFIELD_SCALAR_SAMPLER_H

#include <dirfield/Neighborhood_graph.h>
#include <dirfield/errors.h>
#include <dirfield/internal/Quadratic_fit.h>
#include <dirfield/internal/Sample_search.h>
#include <dirfield/internal/tangent.h>
#include <dirfield/parameters.h>

#include <cmath>
#include <limits>
#include <vector>

namespace dirfield {

/// A scalar given per graph vertex (a potential, a distance, ...), evaluated anywhere on the surface by a
/// weighted least-squares fit of the nearby samples' values in a tangent plane. Calls are thread-safe.
template <class ValueArray>
class Scalar_sampler {
 public:
  /// Where fewer samples lie within the radius, the support grows to this many nearest ones.
  static constexpr unsigned minimum_samples = 6;

  /// `values`: one per graph vertex, in graph order; named parameter `neighbor_radius` (default: the
  /// graph's radius h). The graph, the normals and the values must outlive the sampler.
  template <class NamedParameters = parameters::Default_named_parameters>
  Scalar_sampler(const Neighborhood_graph& graph, const internal::Vector_array& normals, const ValueArray& values,
                 const NamedParameters& np = parameters::default_values())
      : samples_(graph, normals, "Scalar_sampler"), values_(&values) {
    radius_ = parameters::value_or(np, CGAL::internal_np::neighbor_radius, graph.radius());
    if (values.size() != graph.number_of_vertices()) throw Invalid_input("Scalar_sampler: one value per graph vertex is needed");
    if (!(radius_ > 0) || !std::isfinite(radius_)) throw Invalid_input("Scalar_sampler: the radius must be positive");
  }

  /// The value at x (near the surface), or NaN if no sample lies within twice the radius.
  double operator()(const internal::Point& x) const {
    std::vector<std::uint32_t> found;
    const double support = samples_.gather(x, 2 * radius_, minimum_samples, found);  // the weights' zero
    if (found.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::uint32_t nearest = found.front();
    for (const auto i : found)
      if (CGAL::squared_distance(samples_.point(i), x) < CGAL::squared_distance(samples_.point(nearest), x)) nearest = i;
    const internal::Frame frame(samples_.normal(nearest));
    internal::Quadratic_fit fit;  // offsets in units of the support
    double sum = 0, total = 0;
    for (const auto i : found) {
      const double q = CGAL::squared_distance(samples_.point(i), x) / (support * support);  // in [0, 1]
      const double taper = std::max(0., 1 - q);
      const double w = std::exp(-4 * q) * taper * taper;
      const double value = double((*values_)[i]);
      fit.add(frame.coordinates(samples_.point(i) - x) * (1 / support), value, w);
      sum += w * value;
      total += w;
    }
    if (const auto c = fit.coefficients()) return (*c)(0);
    return sum / total;
  }

 private:
  internal::Sample_search samples_;
  const ValueArray* values_;
  double radius_ = 0;
};

}  // namespace dirfield

#endif  // DIRFIELD_SCALAR_SAMPLER_H
