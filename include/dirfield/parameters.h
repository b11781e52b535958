// dirfield: named parameters.
//
// dirfield's functions take CGAL-style named parameters. `dirfield::parameters::` starts a chain that has
// every CGAL parameter (point_map, normal_map, geom_traits, callback, neighbor_radius, degree_fitting, ...)
// and dirfield's own (neighbor_count, spacing_factor, ...), in any order:
//
//   dirfield::build_neighborhood_graph(points, dirfield::parameters::point_map(pm).spacing_factor(3.));
//
// A plain CGAL chain (`CGAL::parameters::...`, `point_set.parameters()`) is accepted too, and
// `dirfield::parameters::extend(cgal_chain)` lets it continue with dirfield's names. Since the builder derives
// from CGAL's class, a dirfield chain can be handed to CGAL's own functions, which ignore dirfield's tags.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PARAMETERS_H
#define DIRFIELD_PARAMETERS_H

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <functional>

namespace dirfield {

namespace internal_np {
#define DIRFIELD_add_named_parameter(X, Y, Z) enum X { Y };
#include <dirfield/internal/parameters_interface.h>
#undef DIRFIELD_add_named_parameter
}  // namespace internal_np

/// The named-parameter chain: CGAL's class, with dirfield's builders added. The chain's type stays a
/// `dirfield::Named_function_parameters` whatever order the parameters are given in.
/// \tparam T the type of the value of the last parameter added
/// \tparam Tag the tag of the last parameter added
/// \tparam Base the rest of the chain
template <class T, class Tag, class Base = CGAL::internal_np::No_property>
struct Named_function_parameters : CGAL::Named_function_parameters<T, Tag, Base> {
  using Cgal_parameters = CGAL::Named_function_parameters<T, Tag, Base>;  ///< the CGAL chain it derives from
  /// This chain's type, the base of the chains its builders return.
  using Self = Named_function_parameters;  // not `base`: CGAL's lookups read `NP::base`
  using Cgal_parameters::Cgal_parameters;
  /// Converts a CGAL chain of the same parameters (implicit, so that it continues with dirfield's names).
  /// \param np the CGAL chain
  Named_function_parameters(const Cgal_parameters& np) : Cgal_parameters(np) {}

#define CGAL_add_named_parameter(X, Y, Z)                                  \
  template <class K>                                                       \
  Named_function_parameters<K, CGAL::internal_np::X, Self> Z(const K& k) const { return {k, *this}; }
#include <CGAL/STL_Extension/internal/parameters_interface.h>
#undef CGAL_add_named_parameter

#define DIRFIELD_add_named_parameter(X, Y, Z)                              \
  template <class K>                                                       \
  Named_function_parameters<K, internal_np::X, Self> Z(const K& k) const { return {k, *this}; }
#include <dirfield/internal/parameters_interface.h>
#undef DIRFIELD_add_named_parameter
};

/// Named parameters: the functions that start a chain (`dirfield::parameters::point_map(pm)`, one per CGAL
/// and dirfield parameter), and the helpers that read one.
namespace parameters {

/// CGAL's type of the empty chain: the default type of every `NamedParameters` template parameter.
using Default_named_parameters = CGAL::parameters::Default_named_parameters;
using CGAL::parameters::choose_parameter;
using CGAL::parameters::get_parameter;
using CGAL::parameters::is_default_parameter;

/// The empty chain: every parameter takes its default.
/// \returns the empty chain
inline Named_function_parameters<bool, CGAL::internal_np::all_default_t> default_values() { return {}; }

/// Lets a CGAL chain (for instance `point_set.parameters()`) continue with dirfield's names.
/// \tparam T the type of the value of the chain's last parameter
/// \tparam Tag the tag of the chain's last parameter
/// \tparam Base the rest of the chain
/// \param np the CGAL chain
/// \returns the same parameters as a dirfield chain
template <class T, class Tag, class Base>
Named_function_parameters<T, Tag, Base> extend(const CGAL::Named_function_parameters<T, Tag, Base>& np) {
  return np;
}

#define CGAL_add_named_parameter(X, Y, Z) \
  template <class K>                      \
  Named_function_parameters<K, CGAL::internal_np::X> Z(const K& k) { return {k}; }
#include <CGAL/STL_Extension/internal/parameters_interface.h>
#undef CGAL_add_named_parameter

#define DIRFIELD_add_named_parameter(X, Y, Z) \
  template <class K>                          \
  Named_function_parameters<K, internal_np::X> Z(const K& k) { return {k}; }
#include <dirfield/internal/parameters_interface.h>
#undef DIRFIELD_add_named_parameter

/// The value of `tag` in `np`, or `default_value`. Read by value: CGAL's `get_parameter` returns a
/// temporary, and binding it to a reference dangles.
/// \tparam NP a sequence of named parameters
/// \tparam Tag the tag type of the parameter
/// \tparam D the type of the default
/// \param np the chain
/// \param tag the parameter's tag, for instance `dirfield::internal_np::spacing_factor`
/// \param default_value what to return if `np` has no such parameter
/// \returns the parameter's value, or `default_value`
template <class NP, class Tag, class D>
auto value_or(const NP& np, Tag tag, const D& default_value) {
  return choose_parameter(get_parameter(np, tag), default_value);
}

/// The `callback` of `np` (called with the progress in [0, 1]; returning false stops), or an empty function.
/// \tparam NP a sequence of named parameters
/// \param np the chain
/// \returns the callback as a `std::function`, empty if `np` has none
template <class NP>
std::function<bool(double)> progress_callback(const NP& np) {
  return value_or(np, CGAL::internal_np::callback, std::function<bool(double)>());
}

}  // namespace parameters

/// \page PointRange PointRange
///
/// The user's range of elements, from which the property maps read points (and normals or directions):
/// a `std::vector` of points or of anything else, a `CGAL::Point_set_3`, a range of indices. The functions
/// read the range through `size()` and a range-based `for`; they never copy the elements into their own
/// types and never reorder the range. Functions that write through a map (normals, directions) take the
/// range by non-const reference.
///
/// The graph's vertices refer to positions in the range (`Neighborhood_graph::input_index`): a range
/// given with a graph must be the one the graph was built from, with its elements in the same order.
///
/// The element type is the key type of the maps: \ref PointMap, \ref NormalMap, \ref DirectionMap,
/// \ref ConstraintMap. A `CGAL::Point_set_3` brings its own point and normal maps:
/// `dirfield::parameters::extend(points.parameters())`.

/// \page PointMap PointMap
///
/// The named parameter `point_map`: a property map from the elements of a \ref PointRange to their points,
/// a model of `ReadablePropertyMap` (Boost.PropertyMap) whose key type is the range's value type and whose
/// value type is a `Point_3` of a CGAL kernel (any kernel: dirfield converts the points to double
/// precision).
/// `IO::read_points` writes the points it reads through it: there the map must be a
/// `WritablePropertyMap` too.
///
/// Default: `CGAL::Identity_property_map` of the range's value type (the elements are points).
///
/// Read by `build_neighborhood_graph`, `estimate_normals`, `prepare_normals`, `compute_direction_field`,
/// `prepare_map_surface`, `map_points` and `IO::write_PLY`; written by `IO::read_points`.

/// \page NormalMap NormalMap
///
/// The named parameter `normal_map`: a property map from the elements of a \ref PointRange to their
/// normals, a model of `ReadablePropertyMap` whose key type is the range's value type and whose value type
/// is a `Vector_3` of a CGAL kernel; also a `WritablePropertyMap` for the functions that write normals. The normals need not
/// be unit vectors; where they are read they must be nonzero and finite.
///
/// No default. Written by `estimate_normals` and `IO::read_points` (where the file has normals); read,
/// checked and written back normalized by `prepare_normals`; read by `make_direction_field` and
/// `IO::write_PLY`. `compute_direction_field` and `prepare_map_surface` prepare the normals through it if it
/// is given, and estimate normals of their own if not.

/// \page DirectionMap DirectionMap
///
/// The named parameter `direction_map`: a property map from the elements of a \ref PointRange to tangent
/// directions, a model of `ReadablePropertyMap` whose key type is the range's value type and whose value
/// type is a `Vector_3` of a CGAL kernel; also a `WritablePropertyMap` for the functions that write
/// directions.
///
/// No default. `initialize_directions` reads the user's initial directions through it (a zero vector:
/// none; the others are projected onto the tangent plane and normalized); `write_directions` writes the
/// field's directions through it (zero where a vertex has none). `compute_direction_field` and
/// `prepare_map_surface` do both: they read the initial directions and write the result.

/// \page ConstraintMap ConstraintMap
///
/// The named parameter `point_is_constrained_map`: a property map from the elements of a \ref PointRange
/// to whether their given direction is kept, a model of `ReadablePropertyMap` whose key type is the range's
/// value type and whose value type converts to `bool`.
///
/// Default: every direction given through the \ref DirectionMap is constrained. Read by
/// `initialize_directions` (and so by `compute_direction_field` and `prepare_map_surface`) for the
/// elements whose given direction is nonzero.

}  // namespace dirfield

#endif  // DIRFIELD_PARAMETERS_H
