// dirfield: a scalar given at the samples (a potential, a distance, ...), evaluated anywhere on the surface.
//
//   dirfield::Scalar_sampler potential(graph, field.normals(), harmonic.potential);
//   double u = potential(x);
//
// The value at x is the constant term of the weighted least-squares quadratic fit (linear where fewer than
// 12 samples are used), in the tangent plane of the sample nearest x, of the values within twice
// `neighbor_radius` r (default: the graph's radius h) of x (where fewer than 6 are, the 6 nearest),
// weighted by exp(-d^2 / r^2) (1 - d^2 / (2 r)^2)^2; where the fit is ill-conditioned, their weighted mean.
// The weight falls smoothly to zero at the support's edge, so the value is continuous in x: a Gaussian cut
// off at the radius would let each sample enter with a finite weight and make the value jump, by as much as
// a slowly varying potential changes over a whole protrusion, enough to fold a map that measures progress
// with it. Points with no sample within 2 r get NaN. The graph, the normals and the values must outlive
// the sampler; calls are thread-safe.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_SCALAR_SAMPLER_H
#define DIRFIELD_SCALAR_SAMPLER_H

#include <dirfield/Neighborhood_graph.h>
#include <dirfield/errors.h>
#include <dirfield/internal/fitting/Quadratic_fit.h>
#include <dirfield/internal/search/Sample_search.h>
#include <dirfield/internal/fitting/tangent.h>
#include <dirfield/parameters.h>

#include <cmath>
#include <limits>
#include <vector>

namespace dirfield {

/// A scalar given per graph vertex (a potential, a distance, ...), evaluated anywhere on the surface by a
/// weighted least-squares fit of the nearby samples' values in a tangent plane. Calls are thread-safe.
/// \tparam ValueArray a random-access container of numbers (anything convertible to `double`), with
///   `size()` and `operator[]`: `Large_vector<double>`, `std::vector<float>`, ...
template <class ValueArray>
class Scalar_sampler {
 public:
  /// Where fewer samples lie within the radius, the support grows to this many nearest ones.
  static constexpr unsigned minimum_samples = 6;

  /// A sampler of `values` on the samples of `graph`.
  ///
  /// \tparam NamedParameters a sequence of named parameters
  /// \param graph the samples; it must outlive the sampler
  /// \param normals one per graph vertex, in graph order; they must outlive the sampler
  /// \param values one per graph vertex, in graph order; they must outlive the sampler
  /// \param np an optional sequence of named parameters among the ones listed below
  ///
  /// \cgalNamedParamsBegin
  ///   \cgalParamNBegin{neighbor_radius}
  ///     \cgalParamDescription{r: the samples within 2 r of the query point are fitted (where fewer than
  ///       `minimum_samples` are, the `minimum_samples` nearest, if the nearest lies within 2 r), with
  ///       weights exp(-d^2 / r^2) (1 - d^2 / (2 r)^2)^2}
  ///     \cgalParamType{`double`, positive and finite}
  ///     \cgalParamDefault{`graph.radius()`}
  ///   \cgalParamNEnd
  /// \cgalNamedParamsEnd
  ///
  /// \throws Invalid_input if `values` or `normals` is not one per graph vertex, or the radius is not
  ///   positive and finite
  template <class NamedParameters = parameters::Default_named_parameters>
  Scalar_sampler(const Neighborhood_graph& graph, const Vector_array& normals, const ValueArray& values,
                 const NamedParameters& np = parameters::default_values())
      : samples_(graph, normals, "Scalar_sampler"), values_(&values) {
    radius_ = parameters::value_or(np, CGAL::internal_np::neighbor_radius, graph.radius());
    if (values.size() != graph.number_of_vertices()) throw Invalid_input("Scalar_sampler: one value per graph vertex is needed");
    if (!(radius_ > 0) || !std::isfinite(radius_)) throw Invalid_input("Scalar_sampler: the radius must be positive");
  }

  /// The scalar at a point near the surface.
  /// \param x the point
  /// \returns the value at `x`, or NaN if no sample lies within twice the radius
  double operator()(const Point& x) const {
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
