// dirfield: the direction field, as the algorithms share it.
//
// Representation: on each vertex of a `Neighborhood_graph`, a unit normal n and a unit tangent vector d
// (d . n = 0), the field's representative direction. With symmetry N (1: a vector field, as in the paper;
// 2: a line field; 4: a cross field) d stands for the N directions obtained by rotating it about n by
// multiples of 2 pi / N; `all_directions` returns them. A zero d means "not directed yet". Constrained
// vertices keep their direction in every algorithm. Arrays are in the graph's vertex order;
// `make_direction_field` reads normals from the user's map and `write_directions` writes the field back
// in the user's order.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_DIRECTION_FIELD_H
#define DIRFIELD_DIRECTION_FIELD_H

#include <dirfield/Neighborhood_graph.h>
#include <dirfield/errors.h>
#include <dirfield/internal/kernel.h>
#include <dirfield/internal/fitting/tangent.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/parameters.h>

#include <cmath>
#include <cstdint>
#include <iterator>
#include <string>
#include <vector>

namespace dirfield {

/// A direction field on the vertices of a `Neighborhood_graph`: per vertex a unit normal and a unit tangent
/// direction (zero while not directed) standing for `symmetry()` directions, and a constrained flag. Arrays
/// are in graph order.
class Direction_field {
 public:
  using Vertex = Neighborhood_graph::Vertex;  ///< a vertex index of the graph
  using Vector = dirfield::Vector;            ///< the library's 3D vector type

  Direction_field() = default;
  /// A field with no direction yet and no constraint.
  /// \param normals one per vertex, in graph order; they are normalized
  /// \param symmetry N: 1 (a vector field), 2 (a line field) or 4 (a cross field)
  /// \throws Invalid_input if `symmetry` is not 1, 2 or 4, or a normal is zero or not finite
  Direction_field(Vector_array normals, int symmetry) : normals_(std::move(normals)), symmetry_(symmetry) {
    if (symmetry != 1 && symmetry != 2 && symmetry != 4)
      throw Invalid_input("symmetry must be 1, 2 or 4, not " + std::to_string(symmetry));
    for (std::size_t v = 0; v != normals_.size(); ++v) {
      const double l2 = normals_[v].squared_length();
      if (!(l2 > 0) || !std::isfinite(l2))
        throw Invalid_input("vertex " + std::to_string(v) + " has a zero or non-finite normal");
      normals_[v] = normals_[v] / std::sqrt(l2);
    }
    directions_.assign(normals_.size(), Vector(0, 0, 0));
    constrained_.assign(normals_.size(), 0);
  }

  /// \returns the number of vertices
  std::size_t size() const { return normals_.size(); }
  /// \returns the symmetry N: 1 (vector field), 2 (line field) or 4 (cross field)
  int symmetry() const { return symmetry_; }
  /// \param v a vertex \pre `v < size()` \returns the unit normal of `v`
  const Vector& normal(Vertex v) const { return normals_[v]; }
  /// \param v a vertex \pre `v < size()`
  /// \returns the representative direction of `v`: a unit tangent vector, or zero if `v` is not directed yet
  const Vector& direction(Vertex v) const { return directions_[v]; }
  /// \param v a vertex \pre `v < size()` \returns whether `v` has a direction (a nonzero one)
  bool is_directed(Vertex v) const { return directions_[v] != CGAL::NULL_VECTOR; }
  /// \param v a vertex \pre `v < size()`
  /// \returns whether `v` is constrained, that is keeps its direction in every algorithm
  bool is_constrained(Vertex v) const { return constrained_[v] != 0; }

  /// Sets the direction of `v` to the tangential part of `d`, normalized.
  /// \param v a vertex \param d any vector \pre `v < size()`
  /// \returns false (and leaves `v` unchanged) if `d` has no tangential part, true otherwise
  bool set_direction(Vertex v, const Vector& d) {
    const Vector t = internal::tangent_unit(d, normals_[v]);
    if (t == CGAL::NULL_VECTOR) return false;
    directions_[v] = t;
    return true;
  }
  /// Marks `v` as constrained (or not). \param v a vertex \param constrained the flag \pre `v < size()`
  void set_constrained(Vertex v, bool constrained) { constrained_[v] = constrained ? 1 : 0; }
  /// Makes `v` undirected again (a zero direction). \param v a vertex \pre `v < size()`
  void clear_direction(Vertex v) { directions_[v] = Vector(0, 0, 0); }

  /// \param v a vertex \pre `v < size()`
  /// \returns the N directions `v` stands for, the representative first (zero vectors if `v` is not
  ///   directed)
  std::vector<Vector> all_directions(Vertex v) const {
    std::vector<Vector> out;
    const Vector& d = directions_[v];
    const Vector other = CGAL::cross_product(normals_[v], d);
    for (int k = 0; k != symmetry_; ++k) {
      const double a = 2 * M_PI * k / symmetry_;
      out.push_back(d * std::cos(a) + other * std::sin(a));
    }
    return out;
  }

  /// \returns the unit normals, per vertex, in graph order
  const Vector_array& normals() const { return normals_; }
  /// \returns the representative directions, per vertex, in graph order (zero where not directed)
  const Vector_array& directions() const { return directions_; }
  /// The representative directions, writable.
  /// \returns the directions; values written must be unit vectors tangent at their vertex, or zero
  Vector_array& directions() { return directions_; }
  /// \returns the constrained flags (1 or 0), per vertex, in graph order
  const Large_vector<std::uint8_t>& constrained() const { return constrained_; }

 private:
  Vector_array normals_, directions_;
  Large_vector<std::uint8_t> constrained_;  // std::uint8_t, not bool: written in parallel
  int symmetry_ = 1;
};

/// A field on `graph` with the normals of `points` and the symmetry `symmetry_order`. No vertex is directed
/// yet.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam PointRange a model of \ref PointRange
/// \tparam NamedParameters a sequence of named parameters
/// \param points the range `graph` was built from
/// \param graph the neighborhood graph of `points`
/// \param np a sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{normal_map}
///     \cgalParamDescription{the normals of the elements of `points` (required: a missing one fails to
///       compile)}
///     \cgalParamType{a readable \ref NormalMap}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
///   \cgalParamNBegin{symmetry_order}
///     \cgalParamDescription{N, the symmetry of the field: 1 for a vector field, 2 for a line field, 4 for
///       a cross field}
///     \cgalParamType{`int`: 1, 2 or 4}
///     \cgalParamDefault{1}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the field, with the normals normalized, in graph order
/// \throws Invalid_input if `points` and `graph` differ in size, a normal is zero or not finite, or
///   `symmetry_order` is not 1, 2 or 4
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class PointRange,
          class NamedParameters = parameters::Default_named_parameters>
Direction_field make_direction_field(const PointRange& points, const Neighborhood_graph& graph,
                                     const NamedParameters& np = parameters::default_values()) {
  using Helper = internal::Np_helper<PointRange, NamedParameters>;
  static_assert(Helper::has_normal_map(), "dirfield: make_direction_field needs a normal_map named parameter");
  if (points.size() != graph.number_of_vertices())
    throw Invalid_input("the point range has " + std::to_string(points.size()) + " points, the graph " +
                        std::to_string(graph.number_of_vertices()));
  auto normal_map = Helper::get_normal_map(points, np);
  std::vector<Vector> by_input;
  by_input.reserve(points.size());
  for (const auto& element : points) {
    by_input.push_back(internal::to_work_vector(get(normal_map, element)));
    const double l2 = by_input.back().squared_length();
    if (!(l2 > 0) || !std::isfinite(l2))
      throw Invalid_input("normal " + std::to_string(by_input.size() - 1) + " is zero or not finite");
  }
  Vector_array normals(points.size());
  internal::for_each_index<ConcurrencyTag>(normals.size(), [&](std::size_t v) {
    normals[v] = by_input[graph.input_index(Neighborhood_graph::Vertex(v))];  // (a gather: in parallel)
  });
  return Direction_field(std::move(normals), parameters::value_or(np, internal_np::symmetry_order, 1));
}

/// Writes the field's directions through the named parameter `direction_map`, converted to the map's vector
/// type, in the order of `points`; undirected vertices get the zero vector.
///
/// \tparam PointRange a model of \ref PointRange
/// \tparam NamedParameters a sequence of named parameters
/// \param points the range `graph` was built from
/// \param graph the neighborhood graph of `points`
/// \param field a field on `graph`
/// \param np a sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{direction_map}
///     \cgalParamDescription{where the directions are written (required: a missing one fails to compile)}
///     \cgalParamType{a writable \ref DirectionMap}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \pre `points` is the range `graph` was built from (same order)
/// \throws Invalid_input if `points`, `graph` and `field` differ in size
template <class PointRange, class NamedParameters>
void write_directions(PointRange& points, const Neighborhood_graph& graph, const Direction_field& field,
                      const NamedParameters& np) {
  static_assert(!parameters::is_default_parameter<NamedParameters, internal_np::direction_map_t>::value,
                "dirfield: write_directions needs a direction_map named parameter");
  auto direction_map = parameters::get_parameter(np, internal_np::direction_map);
  using User_vector = typename boost::property_traits<decltype(direction_map)>::value_type;
  if (std::size_t(std::distance(points.begin(), points.end())) != graph.number_of_vertices() ||
      field.size() != graph.number_of_vertices())
    throw Invalid_input("write_directions: the points, the graph and the field differ in size");
  const auto vertex = graph.vertex_of_input();
  std::size_t i = 0;
  for (auto&& element : points) put(direction_map, element, internal::from_work_vector<User_vector>(field.direction(vertex[i++])));
}

}  // namespace dirfield

#endif  // DIRFIELD_DIRECTION_FIELD_H
