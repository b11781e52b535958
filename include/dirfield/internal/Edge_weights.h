// Internal: the weight of every directed edge of the graph in the field's averages (Eq. 2),
// exp(-|p_i - p|^2 / h^2), and zero for a neighbor whose normal disagrees with the point's by more than the
// normal-agreement angle: near thin gaps (fingers, an ear close to the head) Euclidean neighbors lie on
// another sheet of the surface and must not be averaged. Computed once and stored in 16 bits per edge (10
// mantissa bits, rounded: relative error at most 2^-11, down to 2^-62; below that, fewer): the weights are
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

/// A weight in [0, 1] in 16 bits: the upper bits of the float w * 2^-64, whose exponent then fits in 6 bits,
/// with the mantissa rounded to 10 bits. Decoding is a shift and a multiplication, and 0 stays 0.
class Weight16 {
 public:
  Weight16() = default;
  explicit Weight16(float w) {
    if (!(w > 0)) return;  // also NaN
    const float scaled = std::min(w, 1.f) * 0x1p-64f;
    std::uint32_t bits;
    std::memcpy(&bits, &scaled, sizeof bits);
    bits_ = std::uint16_t((bits + (1u << 12)) >> 13);
  }
  operator float() const {
    const std::uint32_t bits = std::uint32_t(bits_) << 13;
    float scaled;
    std::memcpy(&scaled, &bits, sizeof scaled);
    return scaled * 0x1p64f;
  }

 private:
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
