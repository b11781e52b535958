// dirfield: a potential relabeled toward the share of the surface's area below each of its levels. Maps
// between surfaces measure progress along their streamlines with it (prepare_map_surface.h).
//
//   const auto progress = dirfield::area_balanced_potential(graph, field, harmonic.potential);
//
// With G(u) the share of the cloud's area where the potential is below u (each point counting its area: a
// third of each triangle of its umbrella, internal/surface/local_triangulation.h), the result at a point is
// b(u) = u + (G - id) * K(u), the difference between the area share and the potential smoothed by a Gaussian
// K of width `smoothing` in u (0.02, with u running from 0 to 1 between the sources and the sinks). b
// grows with u (G - id has slope >= -1, and so has its smoothing), so it keeps u's level sets and changes
// their labels only.
//
// Why: two samplings of one surface give harmonic potentials that label the same level sets differently,
// because the conductance near a small source or sink depends on the few samples around it, while they
// agree on the area below a level. The plain area share G itself would be that label, but where u barely
// changes over a large area (a protrusion, away from every source and sink) G steps up within u's noise and
// the ordering noise becomes position noise (a fan measuring progress by G refines there without end); the
// smoothing bounds that.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_AREA_BALANCED_POTENTIAL_H
#define DIRFIELD_AREA_BALANCED_POTENTIAL_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/errors.h>
#include <dirfield/internal/field/Edge_weights.h>
#include <dirfield/internal/surface/umbrella_laplacian.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/parameters.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

namespace dirfield {
namespace internal {

/// Each point's share of the surface's area (`umbrella_area`).
template <class ConcurrencyTag>
std::vector<double> point_areas(const Neighborhood_graph& graph, const Direction_field& field, double min_cos) {
  std::vector<double> area(graph.number_of_vertices(), 0.);
  for_each_block<ConcurrencyTag>(area.size(), 1024, [&](std::size_t, std::size_t begin, std::size_t end) {
    Umbrella_builder builder(min_cos);
    bool closed;
    for (std::size_t i = begin; i != end; ++i) area[i] = umbrella_area(builder.build(graph, field, Neighborhood_graph::Vertex(i), closed));
  });
  return area;
}

/// `area_balanced_potential` from the points' areas (`point_areas`; u and area of the same size, u finite,
/// smoothing positive).
template <class ConcurrencyTag, class ValueArray>
Large_vector<double> area_balanced(const ValueArray& u, std::vector<double> area, double smoothing) {
  const std::size_t n = area.size();
  Large_vector<double> result(n);
  if (n == 0) return result;
  const std::size_t with_area = std::size_t(std::count_if(area.begin(), area.end(), [](double a) { return a > 0; }));
  const double mean = with_area > 0 ? std::accumulate(area.begin(), area.end(), 0.) / double(with_area) : 1.;
  for (double& a : area)
    if (!(a > 0)) a = mean;
  const double total = std::accumulate(area.begin(), area.end(), 0.);

  // G at the edges of `bins` bins of u's range, and D = G - u there, continued beyond the range (G is 0
  // below, 1 above) so that the smoothing sees a function of slope >= -1 everywhere.
  const auto [low_it, high_it] = std::minmax_element(std::begin(u), std::end(u));
  const double low = double(*low_it), high = double(*high_it);
  if (!(high > low)) {
    std::fill(result.begin(), result.end(), 0.5);
    return result;
  }
  const int bins = 4000;
  const double width = (high - low) / bins;
  std::vector<double> share(bins + 1, 0.);  // G at edge k: the area of the points below low + k width
  for (std::size_t i = 0; i != n; ++i)
    share[std::size_t(std::min(bins, int((double(u[i]) - low) / width) + 1))] += area[i] / total;
  std::partial_sum(share.begin(), share.end(), share.begin());
  const auto difference = [&](int k) {  // D at edge k, for any k
    const double level = low + k * width;
    return (k < 0 ? 0. : k > bins ? 1. : share[std::size_t(k)]) - level;
  };
  const double sigma = smoothing / width;
  const int reach = int(std::ceil(4 * sigma));
  std::vector<double> kernel(std::size_t(2 * reach + 1));
  for (int j = -reach; j <= reach; ++j) kernel[std::size_t(j + reach)] = std::exp(-0.5 * j * j / (sigma * sigma));
  const double kernel_sum = std::accumulate(kernel.begin(), kernel.end(), 0.);
  std::vector<double> smoothed(bins + 1);
  internal::for_each_index<ConcurrencyTag>(std::size_t(bins + 1), [&](std::size_t k) {
    double sum = 0;
    for (int j = -reach; j <= reach; ++j) sum += kernel[std::size_t(j + reach)] * difference(int(k) + j);
    smoothed[k] = sum / kernel_sum;
  });
  for (std::size_t i = 0; i != n; ++i) {
    const double x = (double(u[i]) - low) / width;
    const int k = std::clamp(int(x), 0, bins - 1);
    const double f = x - k;
    result[i] = double(u[i]) + (1 - f) * smoothed[std::size_t(k)] + f * smoothed[std::size_t(k + 1)];
  }
  return result;
}

}  // namespace internal

/// The potential `u` (one value per graph vertex, in graph order) relabeled toward the share of the area
/// below each level: u plus the difference between that share and u, smoothed over `smoothing` in u (see
/// above); a nondecreasing function of u. Points whose umbrellas have no area (a cloud on a line) count as
/// much as the others' mean, or all alike if none has any.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam ValueArray a random-access container of numbers with `operator[]`, for which `std::size` and
///   `std::begin` work (`Large_vector<double>`, `std::vector<float>`, ...)
/// \tparam NamedParameters a sequence of named parameters
/// \param graph the graph of the points
/// \param field a field on `graph`: its normals decide the umbrellas
/// \param u the potential, one value per graph vertex, in graph order
/// \param smoothing the width of the Gaussian, in units of u
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{normal_agreement_angle}
///     \cgalParamDescription{the umbrellas (the points' areas) use the neighbors whose normals differ from
///       the point's by at most this angle, in degrees}
///     \cgalParamType{`double`, in (0, 180]}
///     \cgalParamDefault{60}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the relabeled potential, per vertex in graph order (0.5 everywhere if `u` is constant)
/// \throws Invalid_input if the graph, the field and `u` differ in size, a value is not finite,
///   `smoothing` is not positive or `normal_agreement_angle` is outside (0, 180]
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class ValueArray,
          class NamedParameters = parameters::Default_named_parameters>
Large_vector<double> area_balanced_potential(const Neighborhood_graph& graph, const Direction_field& field,
                                                       const ValueArray& u, double smoothing = 0.02,
                                                       const NamedParameters& np = parameters::default_values()) {
  const std::size_t n = graph.number_of_vertices();
  if (field.size() != n || std::size_t(std::size(u)) != n)
    throw Invalid_input("area_balanced_potential: the graph, the field and the potential differ in size");
  if (!(smoothing > 0)) throw Invalid_input("area_balanced_potential: the smoothing must be positive");
  for (std::size_t i = 0; i != n; ++i)
    if (!std::isfinite(double(u[i])))
      throw Invalid_input("area_balanced_potential: value " + std::to_string(i) + " is not finite");
  return internal::area_balanced<ConcurrencyTag>(
      u, internal::point_areas<ConcurrencyTag>(graph, field, internal::normal_agreement_cos(np)), smoothing);
}

}  // namespace dirfield

#endif  // DIRFIELD_AREA_BALANCED_POTENTIAL_H
