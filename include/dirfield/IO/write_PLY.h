// dirfield: writing point sets with per-point properties as PLY.
//
// `write_PLY(filename, points, np, properties...)` writes one vertex per element of `points`, in range order:
// x y z (double, or float with `float_coordinates(true)`: what viewers without double support read), nx ny
// nz (float, if `np` has a normal map), then each property in the order given.
// Properties are property maps over the range's elements, declared with the PLY names and type to write:
//
//   IO::write_PLY("out.ply", points, parameters::point_map(pm).normal_map(nm),
//                 IO::vector_property<float>({"dx", "dy", "dz"}, direction_map),
//                 IO::scalar_property<unsigned char>("constrained", constrained_map),
//                 IO::scalar_property<float>("dist", dist_map));
//
// Binary little-endian by default; `use_binary_mode(false)` writes ASCII. The file appears whole or not at
// all: a non-finite value, an unwritable folder or a full disk throws `IO_error` and leaves no file behind.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_IO_WRITE_PLY_H
#define DIRFIELD_IO_WRITE_PLY_H

#include <dirfield/errors.h>
#include <dirfield/internal/Atomic_file.h>
#include <dirfield/internal/kernel.h>
#include <dirfield/parameters.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <ostream>
#include <string>
#include <type_traits>

namespace dirfield {
namespace IO {

namespace internal {

template <class T>
const char* ply_type_name() {
  if constexpr (std::is_same_v<T, float>) return "float";
  else if constexpr (std::is_same_v<T, double>) return "double";
  else if constexpr (std::is_same_v<T, unsigned char>) return "uchar";
  else if constexpr (std::is_same_v<T, signed char>) return "char";
  else if constexpr (std::is_same_v<T, std::int16_t>) return "short";
  else if constexpr (std::is_same_v<T, std::uint16_t>) return "ushort";
  else if constexpr (std::is_same_v<T, std::int32_t>) return "int";
  else if constexpr (std::is_same_v<T, std::uint32_t>) return "uint";
  else static_assert(sizeof(T) == 0, "dirfield::IO::write_PLY: no PLY type for this value type");
}

}  // namespace internal

/// Writes a PLY vertex's values one by one, binary little-endian or ASCII: what a property (`Ply_property`)
/// writes its values through.
class Ply_value_writer {
 public:
  /// A writer onto `out`.
  /// \param out the stream, past the header \param binary binary little-endian, else ASCII
  /// \param filename the file's name, for error messages (kept by reference)
  Ply_value_writer(std::ostream& out, bool binary, const std::string& filename)
      : out_(out), binary_(binary), filename_(filename) {}

  /// Writes `value` as a PLY value of type T. \throws IO_error for a non-finite floating-point value
  /// \tparam T the PLY value type (float, double, an integer type)
  /// \tparam V an arithmetic type or a kernel's number type
  /// \param value the value
  template <class T, class V>
  void write(const V& value) {
    T v;
    if constexpr (std::is_arithmetic_v<V>) v = T(value);
    else v = T(CGAL::to_double(value));  // a kernel's number type
    if constexpr (std::is_floating_point_v<T>)
      if (!std::isfinite(v))
        throw IO_error(filename_ + ": refusing to write a non-finite value for vertex " + std::to_string(vertex_));
    if (binary_) {
      unsigned char bytes[sizeof(T)];
      std::memcpy(bytes, &v, sizeof(T));
      if (!little_endian())
        for (std::size_t i = 0; i != sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
      out_.write(reinterpret_cast<const char*>(bytes), sizeof(T));
    } else {
      if (!first_in_line_) out_ << ' ';
      if constexpr (sizeof(T) == 1) out_ << int(v);
      else out_ << std::setprecision(std::is_same_v<T, double> ? 17 : 9) << v;  // round-trips
      first_in_line_ = false;
    }
  }
  /// Ends the current vertex (a line in ASCII).
  void end_vertex() {
    if (!binary_) out_ << '\n';
    first_in_line_ = true;
    ++vertex_;
  }

 private:
  static bool little_endian() {
    const std::uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    return first == 1;
  }
  std::ostream& out_;
  bool binary_;
  const std::string& filename_;
  bool first_in_line_ = true;
  std::size_t vertex_ = 0;
};

/// A per-point property written as N PLY values of type T: a scalar (N = 1) or the coordinates of a vector
/// (N = 3).
/// \tparam T the PLY value type: `float`, `double`, `unsigned char`, `signed char`, `std::int16_t`,
///   `std::uint16_t`, `std::int32_t` or `std::uint32_t`
/// \tparam N the number of values per point, 1 or 3
/// \tparam Map a `ReadablePropertyMap` whose key type is the range's value type, and whose values are
///   numbers (N = 1) or have `[0]`, `[1]`, `[2]` (N = 3)
template <class T, std::size_t N, class Map>
struct Ply_property {
  std::array<std::string, N> names;  ///< the PLY property names, one per value
  Map map;                           ///< the property map the values are read from

  /// Writes the header's `property` lines, one per name.
  /// \param out the stream, in the header's vertex element
  void write_header(std::ostream& out) const {
    for (const std::string& name : names) out << "property " << internal::ply_type_name<T>() << ' ' << name << '\n';
  }
  /// Writes the N values of `element` through `writer` (`write_PLY` calls it for every point).
  /// \tparam Element the range's value type
  /// \param writer the vertex's writer \param element the element
  /// \throws IO_error for a non-finite floating-point value
  template <class Element>
  void write(Ply_value_writer& writer, const Element& element) const {
    const auto value = get(map, element);
    if constexpr (N == 1) writer.write<T>(value);
    else
      for (std::size_t i = 0; i != N; ++i) writer.write<T>(value[int(i)]);
  }
};

/// A scalar property, written as one value of type T.
/// \tparam T the PLY value type (see `Ply_property`) \tparam Map a readable property map of numbers
/// \param name the PLY property name \param map the values
/// \returns the property, for `write_PLY`
template <class T, class Map>
Ply_property<T, 1, Map> scalar_property(const std::string& name, Map map) {
  return {{name}, map};
}
/// A vector property (anything with [0], [1], [2]: a CGAL Vector_3, a std::array), written as three T.
/// \tparam T the PLY value type (see `Ply_property`) \tparam Map a readable property map of vectors
/// \param names the three PLY property names \param map the values
/// \returns the property, for `write_PLY`
template <class T, class Map>
Ply_property<T, 3, Map> vector_property(const std::array<std::string, 3>& names, Map map) {
  return {names, map};
}
/// A color as red green blue (uchar); the map's values have [0], [1], [2] in 0..255.
/// \tparam Map a readable property map of colors (a `Color`, a `std::array` of three numbers)
/// \param map the colors
/// \returns the property, for `write_PLY`
template <class Map>
Ply_property<unsigned char, 3, Map> color_property(Map map) {
  return {{"red", "green", "blue"}, map};
}

/// Writes `points` with positions, normals (if `np` has a normal map) and `properties` to `filename`, one
/// vertex per element in range order; whole or not at all.
///
/// \tparam PointRange a model of \ref PointRange
/// \tparam NamedParameters a sequence of named parameters
/// \tparam Properties `Ply_property` types (from `scalar_property`, `vector_property`, `color_property`)
/// \param filename the file
/// \param points the points
/// \param np a sequence of named parameters among the ones listed below
/// \param properties the per-point properties, written in this order after the normals
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{point_map}
///     \cgalParamDescription{the points of the elements of `points`, written as x y z}
///     \cgalParamType{a readable \ref PointMap}
///     \cgalParamDefault{`CGAL::Identity_property_map` of the range's value type}
///   \cgalParamNEnd
///   \cgalParamNBegin{float_coordinates}
///     \cgalParamDescription{whether x y z are written as float (what viewers without double support
///       read) instead of double}
///     \cgalParamType{`bool`}
///     \cgalParamDefault{`false`}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_map}
///     \cgalParamDescription{the normals, written as nx ny nz (float)}
///     \cgalParamType{a readable \ref NormalMap}
///     \cgalParamDefault{none: no normals are written}
///   \cgalParamNEnd
///   \cgalParamNBegin{use_binary_mode}
///     \cgalParamDescription{binary little-endian PLY, or ASCII}
///     \cgalParamType{`bool`}
///     \cgalParamDefault{`true`}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \throws IO_error for a non-finite value, an unwritable folder or a full disk (no file is left behind)
template <class PointRange, class NamedParameters, class... Properties>
void write_PLY(const std::string& filename, const PointRange& points, const NamedParameters& np,
               const Properties&... properties) {
  using Helper = dirfield::internal::Np_helper<PointRange, NamedParameters>;
  const bool binary = parameters::value_or(np, CGAL::internal_np::use_binary_mode, true);
  const bool as_float = parameters::value_or(np, dirfield::internal_np::float_coordinates, false);
  auto point_map = Helper::get_const_point_map(points, np);

  dirfield::internal::Atomic_file file(filename);
  std::ostream& out = file.stream();
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\ncomment written by dirfield\n"
      << "element vertex " << points.size() << '\n'
      << (as_float ? "property float x\nproperty float y\nproperty float z\n"
                   : "property double x\nproperty double y\nproperty double z\n");
  if constexpr (Helper::has_normal_map()) out << "property float nx\nproperty float ny\nproperty float nz\n";
  (properties.write_header(out), ...);
  out << "end_header\n";

  Ply_value_writer writer(out, binary, filename);
  [[maybe_unused]] auto normal_map = Helper::get_normal_map(points, np);
  for (const auto& element : points) {
    const auto& p = get(point_map, element);
    if (as_float) {
      writer.write<float>(p.x());
      writer.write<float>(p.y());
      writer.write<float>(p.z());
    } else {
      writer.write<double>(p.x());
      writer.write<double>(p.y());
      writer.write<double>(p.z());
    }
    if constexpr (Helper::has_normal_map()) {
      const auto& n = get(normal_map, element);
      writer.write<float>(n.x());
      writer.write<float>(n.y());
      writer.write<float>(n.z());
    }
    (properties.write(writer, element), ...);
    writer.end_vertex();
  }
  file.commit();
}

}  // namespace IO
}  // namespace dirfield

#endif  // DIRFIELD_IO_WRITE_PLY_H
