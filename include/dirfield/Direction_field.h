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
#include <dirfield/internal/tangent.h>
#include <dirfield/parameters.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace dirfield {

/// A direction field on the vertices of a `Neighborhood_graph`: per vertex a unit normal and a unit tangent
/// direction (zero while not directed) standing for `symmetry()` directions, and a constrained flag. Arrays
/// are in graph order.
class Direction_field {
 public:
  using Vertex = Neighborhood_graph::Vertex;  ///< a vertex index of the graph
  using Vector = internal::Vector;            ///< the library's 3D vector type

  Direction_field() = default;
  /// A field with no direction yet. `normals` are per vertex, in graph order; they are normalized, and a
  /// zero or non-finite one is an `Invalid_input`. `symmetry` must be 1, 2 or 4.
  Direction_field(internal::Vector_array normals, int symmetry) : normals_(std::move(normals)), symmetry_(symmetry) {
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

  /// The number of vertices.
  std::size_t size() const { return normals_.size(); }
  /// The symmetry N: 1 (vector field), 2 (line field) or 4 (cross field).
  int symmetry() const { return symmetry_; }
  /// The unit normal of v.
  const Vector& normal(Vertex v) const { return normals_[v]; }
  /// The representative direction of v: a unit tangent vector, or zero if v is not directed yet.
  const Vector& direction(Vertex v) const { return directions_[v]; }
  /// Whether v has a direction (a nonzero one).
  bool is_directed(Vertex v) const { return directions_[v] != CGAL::NULL_VECTOR; }
  /// Whether v is constrained, that is keeps its direction in every algorithm.
  bool is_constrained(Vertex v) const { return constrained_[v] != 0; }

  /// Sets the direction of v to the tangential part of d, normalized; returns false (and leaves v
  /// unchanged) if d has no tangential part.
  bool set_direction(Vertex v, const Vector& d) {
    const Vector t = internal::tangent_unit(d, normals_[v]);
    if (t == CGAL::NULL_VECTOR) return false;
    directions_[v] = t;
    return true;
  }
  /// Marks v as constrained (or not).
  void set_constrained(Vertex v, bool constrained) { constrained_[v] = constrained ? 1 : 0; }
  /// Makes v undirected again (a zero direction).
  void clear_direction(Vertex v) { directions_[v] = Vector(0, 0, 0); }

  /// The N directions v stands for, the representative first.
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

  /// The unit normals, per vertex, in graph order.
  const internal::Vector_array& normals() const { return normals_; }
  /// The representative directions, per vertex, in graph order (zero where not directed).
  const internal::Vector_array& directions() const { return directions_; }
  /// The representative directions, writable: values written must be unit tangent vectors or zero.
  internal::Vector_array& directions() { return directions_; }
  /// The constrained flags (1 or 0), per vertex, in graph order.
  const internal::Large_vector<std::uint8_t>& constrained() const { return constrained_; }

 private:
  internal::Vector_array normals_, directions_;
  internal::Large_vector<std::uint8_t> constrained_;  // std::uint8_t, not bool: written in parallel
  int symmetry_ = 1;
};

/// A field on `graph` with the normals of `points` (named parameter `normal_map`, required) and the
/// symmetry `symmetry_order` (default 1). No vertex is directed yet.
template <class PointRange, class NamedParameters = parameters::Default_named_parameters>
Direction_field make_direction_field(const PointRange& points, const Neighborhood_graph& graph,
                                     const NamedParameters& np = parameters::default_values()) {
  using Helper = internal::Np_helper<PointRange, NamedParameters>;
  static_assert(Helper::has_normal_map(), "dirfield: make_direction_field needs a normal_map named parameter");
  if (points.size() != graph.number_of_vertices())
    throw Invalid_input("the point range has " + std::to_string(points.size()) + " points, the graph " +
                        std::to_string(graph.number_of_vertices()));
  auto normal_map = Helper::get_normal_map(points, np);
  std::vector<internal::Vector> by_input;
  by_input.reserve(points.size());
  for (const auto& element : points) by_input.push_back(internal::to_work_vector(get(normal_map, element)));
  internal::Vector_array normals(points.size());
  for (Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    normals[v] = by_input[graph.input_index(v)];
    const double l2 = normals[v].squared_length();
    if (!(l2 > 0) || !std::isfinite(l2))
      throw Invalid_input("normal " + std::to_string(graph.input_index(v)) + " is zero or not finite");
  }
  return Direction_field(std::move(normals), parameters::value_or(np, internal_np::symmetry_order, 1));
}

/// Writes the field's directions through the named parameter `direction_map` (the user's vector type), in
/// the user's order; undirected vertices get the zero vector.
template <class PointRange, class NamedParameters>
void write_directions(PointRange& points, const Neighborhood_graph& graph, const Direction_field& field,
                      const NamedParameters& np) {
  static_assert(!parameters::is_default_parameter<NamedParameters, internal_np::direction_map_t>::value,
                "dirfield: write_directions needs a direction_map named parameter");
  auto direction_map = parameters::get_parameter(np, internal_np::direction_map);
  using User_vector = typename boost::property_traits<decltype(direction_map)>::value_type;
  const auto vertex = graph.vertex_of_input();
  std::size_t i = 0;
  for (auto&& element : points) put(direction_map, element, internal::from_work_vector<User_vector>(field.direction(vertex[i++])));
}

}  // namespace dirfield

#endif  // DIRFIELD_DIRECTION_FIELD_H
