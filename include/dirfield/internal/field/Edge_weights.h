// Internal: the weight of every directed edge of the graph in the field's averages (Eq. 2),
// exp(-|p_i - p|^2 / h^2), and zero for a neighbor whose normal disagrees with the point's by more than the
// normal-agreement angle: near thin gaps (fingers, an ear close to the head) Euclidean neighbors lie on
// another sheet of the surface and must not be averaged. Computed once and stored in one byte per edge
// (`Weight8`: relative error at most 2^-8 within h): the weights are the largest array of the field's passes
// after the graph itself, one byte per neighbor, half of what 16 bits would take, and that keeps the
// pipelines' memory per point small.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_EDGE_WEIGHTS_H
#define DIRFIELD_INTERNAL_EDGE_WEIGHTS_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/field_settings.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/parameters.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace dirfield {

namespace internal {

/// exp(-x) for 0 <= x <= 17, at compile time: the Taylor series of exp(-x / 16), squared 4 times (relative
/// error below 1e-14).
constexpr double exp_minus(double x) {
  const double y = -x / 16;
  double term = 1, sum = 1;
  for (int k = 1; k != 30; ++k) sum += term *= y / k;
  for (int k = 0; k != 4; ++k) sum *= sum;
  return sum;
}

/// exp(-t) at the 255 values of t that `Weight8` represents, and 0.
constexpr std::array<float, 256> weight8_table() {
  std::array<float, 256> t{};  // t[255] = 0
  for (int c = 0; c != 255; ++c) t[std::size_t(c)] = float(exp_minus(c <= 128 ? c / 128. : 1 + (c - 128) / 8.));
  return t;
}
inline constexpr std::array<float, 256> weight8_values = weight8_table();

/// The weight of an edge, exp(-t) for t = |p_i - p|^2 / h^2, in one byte, decoded by a table: t in steps of
/// 1/128 up to 1 (the graph's own edges: relative error at most 2^-8), in steps of 1/8 up to 16.75 beyond
/// (edges the graph added for sparse points, or edges longer than a pass's radius: relative error at most
/// 6.5%), and zero past that or for an edge left out.
class Weight8 {
 public:
  Weight8() = default;  // zero
  /// The weight exp(-t); zero for t past 16.8 or not a number.
  explicit Weight8(double t) {
    if (t <= 1)
      code_ = std::uint8_t(std::lround(std::max(t, 0.) * 128));
    else if (t < 16.75 + 1. / 16)
      code_ = std::uint8_t(128 + std::lround((t - 1) * 8));
  }
  operator float() const { return weight8_values[code_]; }

 private:
  std::uint8_t code_ = 255;
};

struct Edge_weights {
  Large_vector<Weight8> weight;   ///< per directed edge, in the graph's CSR order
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
      w.weight[e++] = agree && in_range ? Weight8(d2 * inv_h2) : Weight8();
    }
  });
  return w;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_EDGE_WEIGHTS_H
