// dirfield: measuring a field. Its smoothness energy, and its singularities with their indices.
//
// `smoothness_energy(graph, field, np)`: the weighted mean over neighbor pairs (normals agreeing) of
// 1 - cos(N theta), theta the angle between a vertex's direction and its neighbor's brought into its tangent
// plane (as the relaxation brings it); in [0, 2], 0 for a parallel field.
//
// `find_singularities(graph, field, np)`: the field's turning around each point's umbrella ring (the ring of
// the Delaunay triangulation of its neighbors projected onto its tangent plane, see local_triangulation.h) is
// summed, directions brought into the point's tangent plane, angles multiplied by N, each step wrapped to
// (-pi, pi]; the points around which it turns see a singularity in their umbrellas (about three see each one).
// Adjacent such points make one singularity, whose index, k / N for k whole turns, is measured again on a
// wider loop of points around them, clear of the noise at the singularity itself; indices follow the
// right-hand rule about the normals. On a closed surface of genus g the indices sum to 2 - 2g (Poincare-Hopf)
// when the sampling resolves the field; two opposite singularities closer than about a radius h cancel.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_FIELD_ANALYSIS_H
#define DIRFIELD_FIELD_ANALYSIS_H

#include <dirfield/Direction_field.h>
#include <dirfield/Discontinuity.h>
#include <dirfield/Guide.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/field/Edge_weights.h>
#include <dirfield/internal/fitting/Planar_fit.h>
#include <dirfield/internal/field/direction_estimate.h>
#include <dirfield/internal/surface/local_triangulation.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/parameters.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace dirfield {

/// A singularity of the field, found by `find_singularities`: where it lies and its index.
struct Singularity {
  Point position;                   ///< where it lies: the centroid of the points that see it
  double index = 0;                           ///< a multiple of 1/N
  Neighborhood_graph::Vertex vertex = 0;      ///< its point nearest that position
  std::vector<Neighborhood_graph::Vertex> vertices;  ///< the adjacent points whose rings see it
  bool measured_on_loop = false;  ///< whether the index was measured on a loop around it (else: on one ring)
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

/// What every stage of `find_singularities` reads: the graph and the field, how a neighbor's direction is
/// brought into a point's tangent plane, and the least cosine between the normals of points that count as
/// neighbors. Measures the field's turning along loops of points.
struct Field_turning {
  using Vertex = Neighborhood_graph::Vertex;
  const Neighborhood_graph& graph;
  const Direction_field& field;
  Estimate_options options;
  double min_cos;

  /// The field's turning, in units of 1/N, along `loop` (points in counter-clockwise order about `center`),
  /// with every direction brought into the center's tangent plane; false if a point has no direction.
  bool turning_index(Vertex center, const std::vector<Vertex>& loop, double& index) const {
    const int N = field.symmetry();
    const Frame frame(field.normal(center));
    double turning = 0;
    Planar previous;
    for (std::size_t i = 0; i <= loop.size(); ++i) {
      const Vertex w = loop[i % loop.size()];
      if (!field.is_directed(w)) return false;
      const Planar z = neighbor_power(field, frame, center, w, field.direction(w), options);
      if (z.squared_length() == 0) return false;
      if (i > 0) turning += wrap_angle(std::atan2(z.y, z.x) - std::atan2(previous.y, previous.x));
      previous = z;
    }
    index = std::round(turning / (2 * M_PI)) / N;
    return true;
  }

  /// Whether the field cannot turn around any ring of v's neighbors: every one on v's sheet (the umbrella's
  /// candidates) is directed and its N-th power, in v's frame, within a quarter turn of v's own. A closed
  /// loop through values confined to an open half-plane winds zero times, so the umbrella need not be built.
  /// (A neighbor within the quarter turn passes whatever its sheet, so the sheet is asked only of the others.)
  bool surely_regular(Vertex v) const {
    const Frame frame(field.normal(v));
    const Planar own = neighbor_power(field, frame, v, v, field.direction(v), options);
    const auto on_sheet = [&](Vertex w) {
      return same_sheet(field.normal(v), field.normal(w), graph.point(w) - graph.point(v), min_cos);
    };
    for (const Vertex w : graph.neighbors(v)) {
      if (field.normal(v) * field.normal(w) < min_cos) continue;  // on no sheet of v's
      if (!field.is_directed(w)) {
        if (on_sheet(w)) return false;
        continue;
      }
      const Planar z = neighbor_power(field, frame, v, w, field.direction(w), options);
      if (!(z.x * own.x + z.y * own.y > 0) && on_sheet(w)) return false;
    }
    return true;
  }
};

/// Stage 1, the observers: per point, the turning around its umbrella's ring (0 where the field surely does
/// not turn, where the point has no direction, and on the border of the cloud, which is not tested).
template <class ConcurrencyTag>
std::vector<double> ring_indices(const Field_turning& turning) {
  using Vertex = Neighborhood_graph::Vertex;
  const Neighborhood_graph& graph = turning.graph;
  const Direction_field& field = turning.field;
  std::vector<double> ring_index(graph.number_of_vertices(), 0.);
  for_each_block<ConcurrencyTag>(graph.number_of_vertices(), 1024, [&](std::size_t, std::size_t begin, std::size_t end) {
    Umbrella_builder builder(turning.min_cos);
    std::vector<Vertex> ring;
    for (std::size_t i = begin; i != end; ++i) {
      const auto v = Vertex(i);
      if (!field.is_directed(v) || turning.surely_regular(v)) continue;
      bool closed;
      const auto& umbrella = builder.build(graph, field, v, closed);
      if (!closed || umbrella.size() < 3) continue;  // a border of the cloud: not tested
      ring.clear();
      for (const auto& t : umbrella) ring.push_back(t.a);
      double index;
      if (turning.turning_index(v, ring, index)) ring_index[v] = index;
    }
  });
  return ring_index;
}

/// Stage 2: the observers joined to `seed` through graph edges (normals agreeing), marked in `taken`, as one
/// singularity: at their centroid, its vertex the observer nearest it, with that observer's ring index.
/// `extent` is the farthest observer's distance from the centroid.
inline Singularity join_observers(const Field_turning& turning, const std::vector<double>& ring_index,
                                  Neighborhood_graph::Vertex seed, std::vector<std::uint8_t>& taken, double& extent) {
  using Vertex = Neighborhood_graph::Vertex;
  const Neighborhood_graph& graph = turning.graph;
  Singularity s;
  s.vertices.push_back(seed);
  taken[seed] = 1;
  for (std::size_t head = 0; head != s.vertices.size(); ++head)
    for (const Vertex w : graph.neighbors(s.vertices[head]))
      if (!taken[w] && ring_index[w] != 0 &&
          turning.field.normal(s.vertices[head]) * turning.field.normal(w) >= turning.min_cos) {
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
  s.position = Point(x / m, y / m, z / m);
  const auto distance = [&](Vertex v) { return std::sqrt(CGAL::squared_distance(graph.point(v), s.position)); };
  extent = 0;
  for (const Vertex v : s.vertices) extent = std::max(extent, distance(v));
  s.vertex = *std::min_element(s.vertices.begin(), s.vertices.end(),
                               [&](Vertex p, Vertex q) { return distance(p) < distance(q); });
  s.index = ring_index[s.vertex];
  return s;
}

/// Stage 3: a singularity's index measured again on a loop of points around it, with the scratch space the
/// loops share (the points' marks are kept from one loop to the next).
class Singularity_loops {
 public:
  using Vertex = Neighborhood_graph::Vertex;

  explicit Singularity_loops(const Field_turning& turning)
      : turning_(turning), visited_(turning.graph.number_of_vertices(), 0) {}

  /// The turning along a loop between a quarter and three quarters of a radius h beyond `extent` (the loop
  /// is then out of the noise at the singularity, and a pair of opposite ones closer than that cancels), or
  /// where that does not close, between an eighth and three eighths; where neither closes (a border, a part
  /// of the shape thinner than the loop), the ring index stands.
  void measure(Singularity& s, double extent) {
    const double h = turning_.graph.radius();
    double loop_index;
    s.measured_on_loop = loop_turning(s, extent + h / 4, extent + 3 * h / 4, loop_index) ||
                         loop_turning(s, extent + h / 8, extent + 3 * h / 8, loop_index);
    if (s.measured_on_loop) s.index = loop_index;
  }

 private:
  /// The turning along the loop of points at distances in [inner, outer] from s.position, reached from s's
  /// points through the graph, in angular order about s.position; false if gaps wider than a quarter turn
  /// leave it open.
  bool loop_turning(const Singularity& s, double inner, double outer, double& index) {
    const Neighborhood_graph& graph = turning_.graph;
    const Direction_field& field = turning_.field;
    ++visit_;
    const Frame frame(field.normal(s.vertex));
    reached_.assign(s.vertices.begin(), s.vertices.end());
    for (const Vertex v : reached_) visited_[v] = visit_;
    angles_.clear();
    for (std::size_t head = 0; head != reached_.size(); ++head)
      for (const Vertex w : graph.neighbors(reached_[head])) {
        if (visited_[w] == visit_ || field.normal(s.vertex) * field.normal(w) < turning_.min_cos) continue;
        visited_[w] = visit_;
        const double d = std::sqrt(CGAL::squared_distance(graph.point(w), s.position));
        if (d > outer) continue;
        reached_.push_back(w);
        if (d < inner) continue;
        const Planar p = frame.coordinates(graph.point(w) - s.position);
        angles_.push_back({std::atan2(p.y, p.x), w});
      }
    if (angles_.size() < 4) return false;
    std::sort(angles_.begin(), angles_.end());
    double widest_gap = angles_.front().first + 2 * M_PI - angles_.back().first;
    for (std::size_t i = 1; i < angles_.size(); ++i) widest_gap = std::max(widest_gap, angles_[i].first - angles_[i - 1].first);
    if (widest_gap > M_PI / 2) return false;
    loop_.clear();
    for (const auto& a : angles_) loop_.push_back(a.second);
    return turning_.turning_index(s.vertex, loop_, index);
  }

  const Field_turning& turning_;
  std::vector<std::size_t> visited_;  ///< per point: the last loop that reached it
  std::size_t visit_ = 0;             ///< the current loop
  std::vector<Vertex> reached_, loop_;
  std::vector<std::pair<double, Vertex>> angles_;
};

}  // namespace internal

/// The smoothness energy: the weighted mean, over the directed vertices' neighbor pairs whose normals agree,
/// of 1 - cos(N theta), theta the angle between the vertex's direction and its neighbor's brought into its
/// tangent plane; the weights are exp(-|p_i - p|^2 / h^2), h the graph's radius.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam NamedParameters a sequence of named parameters
/// \param graph the graph \param field a field on `graph`
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{transport_directions}
///     \cgalParamDescription{how a neighbor's direction is brought into the vertex's tangent plane: by the
///       smallest rotation between the normals (`true`) or by projection (`false`)}
///     \cgalParamType{`bool`}
///     \cgalParamDefault{`true`}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_agreement_angle}
///     \cgalParamDescription{neighbors whose normals differ by more than this angle, in degrees, are left out}
///     \cgalParamType{`double`, in (0, 180]}
///     \cgalParamDefault{60}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \pre `field.size() == graph.number_of_vertices()`
/// \returns the energy, in [0, 2]: 0 for a parallel field (0 if no pair counts)
/// \throws Invalid_input if `normal_agreement_angle` is outside (0, 180]
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class NamedParameters = parameters::Default_named_parameters>
double smoothness_energy(const Neighborhood_graph& graph, const Direction_field& field,
                         const NamedParameters& np = parameters::default_values()) {
  const auto weights = internal::edge_weights<ConcurrencyTag>(graph, field, graph.radius(),
                                                              internal::normal_agreement_cos(np));
  return internal::smoothness_energy<ConcurrencyTag>(graph, field, weights,
                                                     parameters::value_or(np, internal_np::transport_directions, true));
}

/// The field's singularities: the points around whose umbrella ring the field turns are grouped, and each
/// group's index is measured again on a wider loop of points around it (see the header comment). Points on
/// the border of the cloud are not tested.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam NamedParameters a sequence of named parameters
/// \param graph the graph \param field a field on `graph`
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{transport_directions}
///     \cgalParamDescription{how a neighbor's direction is brought into the tangent plane of the point the
///       turning is measured at: by the smallest rotation between the normals (`true`) or by projection
///       (`false`)}
///     \cgalParamType{`bool`}
///     \cgalParamDefault{`true`}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_agreement_angle}
///     \cgalParamDescription{the umbrellas and loops use the neighbors whose normals differ by at most this
///       angle, in degrees}
///     \cgalParamType{`double`, in (0, 180]}
///     \cgalParamDefault{60}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \pre `field.size() == graph.number_of_vertices()`
/// \returns the singularities with a nonzero index, in the order of their first vertex
/// \throws Invalid_input if `normal_agreement_angle` is outside (0, 180]
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class NamedParameters = parameters::Default_named_parameters>
std::vector<Singularity> find_singularities(const Neighborhood_graph& graph, const Direction_field& field,
                                            const NamedParameters& np = parameters::default_values()) {
  using Vertex = Neighborhood_graph::Vertex;
  const internal::Field_turning turning{
      graph, field,
      internal::Estimate_options{field.symmetry(), parameters::value_or(np, internal_np::transport_directions, true)},
      internal::normal_agreement_cos(np)};
  // 1. Observers: the points whose umbrella's ring the field turns around.
  const std::vector<double> ring_index = internal::ring_indices<ConcurrencyTag>(turning);
  // 2. Observers joined by graph edges (normals agreeing) see one singularity, or a few within a radius:
  // 3. its index is the turning along a loop of points around them all (`Singularity_loops::measure`).
  std::vector<Singularity> out;
  std::vector<std::uint8_t> taken(graph.number_of_vertices(), 0);
  internal::Singularity_loops loops(turning);
  for (Vertex seed = 0; seed != graph.number_of_vertices(); ++seed) {
    if (ring_index[seed] == 0 || taken[seed]) continue;
    double extent;
    Singularity s = internal::join_observers(turning, ring_index, seed, taken, extent);
    loops.measure(s, extent);
    if (s.index != 0) out.push_back(std::move(s));
  }
  return out;
}

/// The discrepancy between the field and a guide: the mean over points with a guide direction, weighted by
/// its confidence, of 1 - cos(N theta) (theta the angle between the field and the guide; for a line guide and
/// a vector field, between the field and the nearer of the guide's two directions).
/// \param field the field \param guide a guide on the same vertices
/// \pre `guide.direction.size() == field.size()`, and `guide.confidence` is empty or as long
/// \returns the discrepancy, in [0, 2] (0 if no directed vertex has a guide direction)
inline double guide_discrepancy(const Direction_field& field, const Guide& guide) {
  double sum = 0, total = 0;
  const int N = field.symmetry();
  for (std::size_t v = 0; v != field.size(); ++v) {
    const auto u = Neighborhood_graph::Vertex(v);
    if (!guide.has_direction(v) || !field.is_directed(u)) continue;
    const internal::Frame frame(field.normal(u));
    const internal::Planar zd = internal::power(frame.coordinates(field.direction(u)), N);
    const internal::Planar zg =
        internal::power(frame.coordinates(internal::tangent_unit(guide.direction[v], field.normal(u))), N);
    double c = zd.x * zg.x + zd.y * zg.y;
    if (guide.symmetry == 2 && N == 1) c = std::abs(c);
    sum += guide.confidence_of(v) * (1 - c);
    total += guide.confidence_of(v);
  }
  return total > 0 ? std::max(0., sum / total) : 0;  // rounding can leave -1e-16 for a perfect fit
}

/// \param singularities singularities, for instance those of `find_singularities`
/// \returns the sum of their indices (2 - 2g on a closed surface of genus g, Poincare-Hopf, when the sampling
///   resolves the field)
inline double index_sum(const std::vector<Singularity>& singularities) {
  double sum = 0;
  for (const Singularity& s : singularities) sum += s.index;
  return sum;
}

/// Whether a singularity is one of the user's: whether it lies within a margin of a discontinuity's sphere.
/// \param s the singularity \param discontinuities the user's sources and sinks
/// \param margin the distance beyond a sphere's radius that still counts
/// \returns whether `s.position` lies within `radius + margin` of a discontinuity's center
inline bool at_discontinuity(const Singularity& s, const std::vector<Discontinuity>& discontinuities, double margin) {
  for (const Discontinuity& d : discontinuities)
    if (std::sqrt(CGAL::squared_distance(s.position, d.center)) <= d.radius + margin) return true;
  return false;
}

/// The singularities that are not the user's.
/// \param singularities the singularities \param discontinuities the user's sources and sinks
/// \param margin as in `at_discontinuity`
/// \returns the number of singularities not `at_discontinuity`
inline std::size_t count_spurious(const std::vector<Singularity>& singularities,
                                  const std::vector<Discontinuity>& discontinuities, double margin) {
  return std::size_t(std::count_if(singularities.begin(), singularities.end(), [&](const Singularity& s) {
    return !at_discontinuity(s, discontinuities, margin);
  }));
}

}  // namespace dirfield

#endif  // DIRFIELD_FIELD_ANALYSIS_H
