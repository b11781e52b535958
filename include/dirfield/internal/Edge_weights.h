// Internal: the weight of every directed edge of the graph in the field's averages (Eq. 2),
// exp(-|p_i - p|^2 / h^2), and zero for a neighbor whose normal disagrees with the point's by more than the
// normal-agreement angle: near thin gaps (fingers, an ear close to the head) Euclidean neighbors lie on
// another sheet of the surface and must not be averaged. Computed once and stored in 16 bits per edge (a
// float's exponent and its 10 leading mantissa bits, rounded: relative error at most 2^-11): the weights are
// the largest array of the field's passes after the graph itself, 70 bytes per point at 35 neighbors.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_EDGE_WEIGHTS_H
#define DIRFIELD_INTERNAL_EDGE_WEIGHTS_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/parameters.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace dirfield {

/// Neighbors whose normals differ by more than this many degrees are left out of every average.
constexpr double default_normal_agreement_degrees = 60;

namespace internal {

/// A weight in [0, 1] in 16 bits: 0, or a float in [2^-63, 1] with its mantissa rounded to 10 bits. Smaller
/// weights (exp(-43) and below, beyond 6.6 h) become 0.
class Weight16 {
 public:
  Weight16() = default;
  explicit Weight16(float w) {
    if (!(w >= smallest)) return;  // also NaN
    std::uint32_t bits;
    std::memcpy(&bits, &w, sizeof bits);
    bits_ = std::uint16_t(((std::min(bits, one_bits) + (1u << 12)) >> 13) - offset);
  }
  operator float() const {
    if (bits_ == 0) return 0.f;
    const std::uint32_t bits = (std::uint32_t(bits_) + offset) << 13;
    float w;
    std::memcpy(&w, &bits, sizeof w);
    return w;
  }

 private:
  static constexpr std::uint32_t one_bits = 0x3f800000u;        // 1.0f
  static constexpr std::uint32_t offset = (64u << 23) >> 13;  // the float bits of 2^-63, shifted; encodes as 0
  static constexpr float smallest = 1.0842022e-19f;           // 2^-63 (bits 0x20000000): just above 0
  std::uint16_t bits_ = 0;
};

struct Edge_weights {
  Large_vector<Weight16> weight;  ///< per directed edge, in the graph's CSR order
  double radius = 0;              ///< h of the Gaussian
  double min_normal_cos = 0.5;    ///< cos of the agreement angle
};

template <class NP>
double normal_agreement_cos(const NP& np) {
  const double degrees = parameters::value_or(np, internal_np::normal_agreement_angle, default_normal_agreement_degrees);
  if (!(degrees > 0 && degrees <= 180))
    throw Invalid_input("normal_agreement_angle must be in (0, 180] degrees, not " + std::to_string(degrees));
  return std::cos(degrees * M_PI / 180);
}

/// Weights with Gaussian radius h. With `cutoff`, edges longer than h get no weight, except those the graph
/// added beyond its own radius to give sparse points their minimum degree.
template <class ConcurrencyTag>
Edge_weights edge_weights(const Neighborhood_graph& graph, const Direction_field& field, double h,
                          double min_normal_cos, bool cutoff = false) {
  Edge_weights w;
  w.radius = h;
  w.min_normal_cos = min_normal_cos;
  w.weight.resize(graph.number_of_edges());
  const double inv_h2 = 1 / (h * h), graph_radius2 = graph.radius() * graph.radius();
  for_each_index<ConcurrencyTag>(graph.number_of_vertices(), [&](std::size_t v) {
    const auto u = Neighborhood_graph::Vertex(v);
    std::size_t e = graph.first_edge(u);
    for (const auto w_vertex : graph.neighbors(u)) {
      const double d2 = CGAL::squared_distance(graph.point(u), graph.point(w_vertex));
      const bool agree = field.normal(u) * field.normal(w_vertex) >= min_normal_cos;
      const bool in_range = !cutoff || d2 <= h * h || d2 > graph_radius2;
      w.weight[e++] = Weight16(agree && in_range ? std::exp(float(-d2 * inv_h2)) : 0.f);  // float exp: twice as fast
    }
  });
  return w;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_EDGE_WEIGHTS_H
