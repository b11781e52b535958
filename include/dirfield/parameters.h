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
template <class T, class Tag, class Base = CGAL::internal_np::No_property>
struct Named_function_parameters : CGAL::Named_function_parameters<T, Tag, Base> {
  using Cgal_parameters = CGAL::Named_function_parameters<T, Tag, Base>;  ///< the CGAL chain it derives from
  /// This chain's type, the base of the chains its builders return.
  using Self = Named_function_parameters;  // not `base`: CGAL's lookups read `NP::base`
  using Cgal_parameters::Cgal_parameters;
  /// Converts a CGAL chain of the same parameters (implicit, so that it continues with dirfield's names).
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
inline Named_function_parameters<bool, CGAL::internal_np::all_default_t> default_values() { return {}; }

/// Lets a CGAL chain (for instance `point_set.parameters()`) continue with dirfield's names.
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
template <class NP, class Tag, class D>
auto value_or(const NP& np, Tag tag, const D& default_value) {
  return choose_parameter(get_parameter(np, tag), default_value);
}

/// The `callback` of `np` (called with the progress in [0, 1]; returning false stops), or an empty function.
template <class NP>
std::function<bool(double)> progress_callback(const NP& np) {
  return value_or(np, CGAL::internal_np::callback, std::function<bool(double)>());
}

}  // namespace parameters
}  // namespace dirfield

#endif  // DIRFIELD_PARAMETERS_H
