// dirfield: measuring a field. Its smoothness energy, and its singularities with their indices.
//
// `smoothness_energy(graph, field, np)`: the weighted mean over neighbor pairs (normals agreeing) of
// 1 - cos(N theta), theta the angle between a vertex's direction and its neighbor's brought into its tangent
// plane (as the relaxation brings it); in [0, 2], 0 for a parallel field.
//
// `find_singularities(graph, field, np)`: for each vertex, a ring of its neighbors is taken in angle order in
// its tangent plane (the farthest in each of 8 sectors), and the field's turning along that ring is summed
// (neighbors' directions brought into the vertex's plane, angles multiplied by N, each step wrapped to
// (-pi, pi]). A whole number k of turns gives the
// index k / N. Vertices whose ring has a gap over 180 degrees (a border) or fewer than 3 neighbors are not
// tested. Adjacent vertices with the same nonzero index are one singularity, reported at their centroid. On a
// closed surface of genus g the indices sum to 2 - 2g (Poincare-Hopf); indices follow the right-hand rule
// about the normals.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_FIELD_ANALYSIS_H
#define DIRFIELD_FIELD_ANALYSIS_H

#include <dirfield/Direction_field.h>
#include <dirfield/Discontinuity.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/Edge_weights.h>
#include <dirfield/internal/direction_estimate.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/parameters.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace dirfield {

struct Singularity {
  internal::Point position;                   ///< the centroid of its vertices
  double index = 0;                           ///< a multiple of 1/N
  Neighborhood_graph::Vertex vertex = 0;      ///< its vertex nearest the centroid
  std::vector<Neighborhood_graph::Vertex> vertices;  ///< the adjacent vertices whose rings see it
};

namespace internal {

inline double wrap_angle(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a <= -M_PI) a += 2 * M_PI;
  return a;
}

/// Per block of vertices: the sums of (weight - alignment) and of weight over their neighbors, for the
/// smoothness energy. `estimate(v)` gives v's `Estimate`.
struct Energy_sums {
  std::vector<double> misalignment, weight;
  explicit Energy_sums(std::size_t blocks) : misalignment(blocks, 0.), weight(blocks, 0.) {}
  void add(std::size_t block, const Estimate& e) {
    misalignment[block] += e.weight - e.alignment;
    weight[block] += e.weight;
  }
  /// The energy in [0, 2]; summed in block order, so the same at any thread count.
  double energy() const {
    double m = 0, w = 0;
    for (std::size_t b = 0; b != weight.size(); ++b) {
      m += misalignment[b];
      w += weight[b];
    }
    return w > 0 ? std::max(0., m / w) : 0;  // rounding can leave -1e-17 for a parallel field
  }
};

constexpr std::size_t energy_block = 4096;

template <class ConcurrencyTag>
double smoothness_energy(const Neighborhood_graph& graph, const Direction_field& field, const Edge_weights& weights,
                         bool transport) {
  const std::size_t n = graph.number_of_vertices();
  Energy_sums sums((n + energy_block - 1) / energy_block);
  const Estimate_options options{field.symmetry(), transport, false};
  for_each_block<ConcurrencyTag>(n, energy_block, [&](std::size_t b, std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v != end; ++v)
      if (field.is_directed(Neighborhood_graph::Vertex(v)))
        sums.add(b, estimate_direction(graph, field, weights, Neighborhood_graph::Vertex(v), options,
                                       [](Neighborhood_graph::Vertex) { return true; }));
  });
  return sums.energy();
}

/// The index of the field around v's neighbor ring (0 if v is not tested). The ring is the farthest neighbor
/// in each of 8 equal angular sectors about v, so that it surrounds v at about the graph's radius in every
/// direction: a loop through the nearest neighbors alone can pass between v and a singularity next to it
/// where the sampling has a hole.
inline double ring_index(const Neighborhood_graph& graph, const Direction_field& field, Neighborhood_graph::Vertex v,
                         double min_normal_cos, bool transport) {
  constexpr int sectors = 8;
  const Frame frame(field.normal(v));
  const int N = field.symmetry();
  struct Ring_member {
    double angle = 0, field_angle = 0, distance2 = -1;
  };
  Ring_member ring[sectors];
  for (const auto w : graph.neighbors(v)) {
    if (field.normal(v) * field.normal(w) < min_normal_cos || !field.is_directed(w)) continue;
    const Planar x = frame.coordinates(graph.point(w) - graph.point(v));
    const double d2 = x.squared_length();
    if (d2 == 0) continue;
    const double angle = std::atan2(x.y, x.x);
    Ring_member& slot = ring[std::min(sectors - 1, int((angle + M_PI) / (2 * M_PI) * sectors))];
    if (d2 <= slot.distance2) continue;
    const Planar z = neighbor_power(field, frame, v, w, {N, transport, false});
    if (z.squared_length() == 0) continue;
    slot = {angle, std::atan2(z.y, z.x), d2};
  }
  double previous_angle = 0, previous_field = 0, first_angle = 0, first_field = 0;
  double turning = 0, largest_gap = 0;
  int members = 0;
  for (const Ring_member& m : ring) {  // sectors are in angle order
    if (m.distance2 < 0) continue;
    if (members++ == 0) {
      first_angle = m.angle;
      first_field = m.field_angle;
    } else {
      largest_gap = std::max(largest_gap, m.angle - previous_angle);
      turning += wrap_angle(m.field_angle - previous_field);
    }
    previous_angle = m.angle;
    previous_field = m.field_angle;
  }
  if (members < 3) return 0;
  largest_gap = std::max(largest_gap, first_angle + 2 * M_PI - previous_angle);
  turning += wrap_angle(first_field - previous_field);
  if (largest_gap > M_PI) return 0;
  return std::round(turning / (2 * M_PI)) / N;
}

}  // namespace internal

/// The smoothness energy in [0, 2]. Named parameters: `transport_directions` (default true),
/// `normal_agreement_angle` (default 60 degrees).
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class NamedParameters = parameters::Default_named_parameters>
double smoothness_energy(const Neighborhood_graph& graph, const Direction_field& field,
                         const NamedParameters& np = parameters::default_values()) {
  const auto weights = internal::edge_weights<ConcurrencyTag>(graph, field, graph.radius(),
                                                              internal::normal_agreement_cos(np));
  return internal::smoothness_energy<ConcurrencyTag>(graph, field, weights,
                                                     parameters::value_or(np, internal_np::transport_directions, true));
}

/// The field's singularities, sorted by their first vertex. Named parameters as `smoothness_energy`.
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class NamedParameters = parameters::Default_named_parameters>
std::vector<Singularity> find_singularities(const Neighborhood_graph& graph, const Direction_field& field,
                                            const NamedParameters& np = parameters::default_values()) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  const double min_cos = internal::normal_agreement_cos(np);
  const bool transport = parameters::value_or(np, internal_np::transport_directions, true);
  std::vector<double> index(n, 0.);
  internal::for_each_index<ConcurrencyTag>(n, [&](std::size_t v) {
    if (field.is_directed(Vertex(v))) index[v] = internal::ring_index(graph, field, Vertex(v), min_cos, transport);
  });
  // Adjacent vertices with the same index are one singularity.
  std::vector<Singularity> out;
  std::vector<std::uint8_t> taken(n, 0);
  for (Vertex seed = 0; seed != n; ++seed) {
    if (index[seed] == 0 || taken[seed]) continue;
    Singularity s;
    s.index = index[seed];
    s.vertices.push_back(seed);
    taken[seed] = 1;
    for (std::size_t head = 0; head != s.vertices.size(); ++head)
      for (const Vertex w : graph.neighbors(s.vertices[head]))
        if (!taken[w] && index[w] == s.index && field.normal(s.vertices[head]) * field.normal(w) >= min_cos) {
          taken[w] = 1;
          s.vertices.push_back(w);
        }
    double x = 0, y = 0, z = 0;
    for (const Vertex v : s.vertices) {
      x += graph.point(v).x();
      y += graph.point(v).y();
      z += graph.point(v).z();
    }
    const double m = double(s.vertices.size());
    s.position = internal::Point(x / m, y / m, z / m);
    s.vertex = *std::min_element(s.vertices.begin(), s.vertices.end(), [&](Vertex a, Vertex b) {
      return CGAL::squared_distance(graph.point(a), s.position) < CGAL::squared_distance(graph.point(b), s.position);
    });
    out.push_back(std::move(s));
  }
  return out;
}

/// The sum of the singularities' indices.
inline double index_sum(const std::vector<Singularity>& singularities) {
  double sum = 0;
  for (const Singularity& s : singularities) sum += s.index;
  return sum;
}

/// Whether s lies within `margin` of one of the discontinuities' spheres (it is one of the user's).
inline bool at_discontinuity(const Singularity& s, const std::vector<Discontinuity>& discontinuities, double margin) {
  for (const Discontinuity& d : discontinuities)
    if (std::sqrt(CGAL::squared_distance(s.position, d.center)) <= d.radius + margin) return true;
  return false;
}

/// The singularities that are not at a discontinuity.
inline std::size_t count_spurious(const std::vector<Singularity>& singularities,
                                  const std::vector<Discontinuity>& discontinuities, double margin) {
  return std::size_t(std::count_if(singularities.begin(), singularities.end(), [&](const Singularity& s) {
    return !at_discontinuity(s, discontinuities, margin);
  }));
}

}  // namespace dirfield

#endif  // DIRFIELD_FIELD_ANALYSIS_H
