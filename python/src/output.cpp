// The Python module: pictures (render_points.h, to a numpy RGB array and to PNG) and PLY files
// (IO/write_PLY.h) with numpy columns as properties.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "bindings.h"
#include "call.h"
#include "common.h"

#include <dirfield/IO/PNG.h>
#include <dirfield/IO/write_PLY.h>
#include <dirfield/render_points.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dirfield_python {
namespace {

/// `object` as an (N, 3) uint8 array of colors (a ValueError if it is not one).
py::array checked_colors(const py::object& object, std::size_t n) {
  const auto array = py::cast<py::array>(object);
  if (!array.dtype().is(py::dtype::of<std::uint8_t>()) || array.ndim() != 2 || array.shape(1) != 3 ||
      std::size_t(array.shape(0)) != n)
    throw py::value_error("colors: expected an (" + std::to_string(n) + ", 3) uint8 array (red, green, blue in 0..255)");
  return array;
}

/// (N, 3) uint8 colors, checked.
std::vector<dirfield::Color> colors_of_array(const py::object& object, std::size_t n) {
  const auto c = py::array_t<std::uint8_t>::ensure(checked_colors(object, n)).unchecked<2>();
  std::vector<dirfield::Color> out(n);
  for (std::size_t i = 0; i != n; ++i) out[i] = {c(py::ssize_t(i), 0), c(py::ssize_t(i), 1), c(py::ssize_t(i), 2)};
  return out;
}

/// (N,) finite numbers, checked.
std::vector<double> values_of_array(const py::object& object, std::size_t n, const std::string& name) {
  const auto values = py::cast<std::vector<double>>(object);
  if (values.size() != n)
    throw py::value_error(name + ": expected " + std::to_string(n) + " values (one per point), got " + std::to_string(values.size()));
  return values;
}

struct Render_arguments {
  py::object points, normals, colors, values, directions, markers;
  py::sequence polylines;
  int symmetry = 1;
  std::pair<double, double> view;
  std::pair<int, int> size;
  std::optional<std::string> path;
};

py::array_t<std::uint8_t> render(const Render_arguments& a, long threads) {
  const Rows3 rows(a.points, "points");
  const std::size_t n = rows.size();
  if (a.symmetry != 1 && a.symmetry != 2 && a.symmetry != 4) throw py::value_error("symmetry: expected 1, 2 or 4");
  if (!a.colors.is_none() && !a.values.is_none()) throw py::value_error("colors and values: give one or neither");
  std::vector<Point> points(n);
  for (std::size_t i = 0; i != n; ++i) points[i] = rows.point(i);
  std::vector<Vector> normals = normals_of(a.normals, n);
  std::optional<std::vector<dirfield::Color>> colors;
  if (!a.colors.is_none()) colors = colors_of_array(a.colors, n);
  if (!a.values.is_none()) colors = dirfield::colors_of(values_of_array(a.values, n, "values"));
  std::optional<std::vector<Vector>> directions;
  if (!a.directions.is_none()) directions = normals_of(a.directions, n);
  dirfield::Render_options options;
  std::tie(options.azimuth, options.elevation) = a.view;
  std::tie(options.width, options.height) = a.size;
  for (std::size_t k = 0; k != a.polylines.size(); ++k) {
    const Rows3 line(a.polylines[k], "polylines[" + std::to_string(k) + "]");
    options.polylines.emplace_back();
    for (std::size_t i = 0; i != line.size(); ++i) options.polylines.back().points.push_back(line.point(i));
  }
  if (!a.markers.is_none()) {
    const Rows3 at(a.markers, "markers");
    for (std::size_t i = 0; i != at.size(); ++i) options.markers.push_back({at.point(i), dirfield::Color{220, 30, 30}});
  }
  Long_call call(py::none(), threads);
  dirfield::IO::Image image = call.run([&] {
    if (a.normals.is_none()) {  // estimated, as `dirfield render` does for a file without normals
      const auto indices = row_indices(n);
      dirfield::estimate_normals(indices, params::point_map(Row_point_map{&rows}).normal_map(CGAL::make_property_map(normals)));
    }
    dirfield::IO::Image drawn = dirfield::render_points(points, normals, options, colors ? &*colors : nullptr,
                                                        directions ? &*directions : nullptr, a.symmetry);
    if (a.path) dirfield::IO::write_PNG(*a.path, drawn);
    return drawn;
  });
  py::array_t<std::uint8_t> out({py::ssize_t(image.height), py::ssize_t(image.width), py::ssize_t(3)});
  std::memcpy(out.mutable_data(), image.rgb.data(), image.rgb.size());
  return out;
}

/// Numpy columns written as PLY properties: one (N,) array per name, each with the PLY type of its dtype, or
/// three names for an (N, 3) array. A property object of `IO::write_PLY` (write_header, write).
class Ply_columns {
 public:
  Ply_columns(std::size_t n) : n_(n) {}

  /// Adds `array` under `names` (one name for (N,), three for (N, 3)).
  void add(std::vector<std::string> names, const py::handle& object) {
    const auto array = py::cast<py::array>(object);
    const std::size_t width = names.size();
    const bool fits = width == 1 ? array.ndim() == 1 : array.ndim() == 2 && std::size_t(array.shape(1)) == width;
    if (!fits || std::size_t(array.shape(0)) != n_)
      throw py::value_error(names[0] + ": expected " + std::to_string(n_) + (width == 1 ? " values" : " rows of 3"));
    const std::string type = ply_type(array.dtype(), names[0]);
    // A C-ordered copy of the values, as doubles: exact for every type PLY has.
    const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
    columns_.push_back({std::move(names), type, std::vector<double>(values.data(), values.data() + values.size())});
  }

  void write_header(std::ostream& out) const {
    for (const Column& c : columns_)
      for (const std::string& name : c.names) out << "property " << c.type << ' ' << name << '\n';
  }
  void write(dirfield::IO::Ply_value_writer& writer, std::size_t i) const {
    for (const Column& c : columns_)
      for (std::size_t k = 0; k != c.names.size(); ++k) write_value(writer, c.type, c.values[i * c.names.size() + k]);
  }

 private:
  struct Column {
    std::vector<std::string> names;
    std::string type;
    std::vector<double> values;
  };

  static std::string ply_type(const py::dtype& dtype, const std::string& name) {
    const char kind = dtype.kind();
    const auto size = dtype.itemsize();
    if (kind == 'f' && (size == 4 || size == 8)) return size == 4 ? "float" : "double";
    if (kind == 'b') return "uchar";
    if (kind == 'u' && size <= 4) return size == 1 ? "uchar" : size == 2 ? "ushort" : "uint";
    if (kind == 'i' && size <= 4) return size == 1 ? "char" : size == 2 ? "short" : "int";
    throw py::value_error(name + ": PLY has no type for dtype " + std::string(py::str(py::handle(dtype))) +
                          " (float32, float64, bool and integers of at most 32 bits)");
  }
  static void write_value(dirfield::IO::Ply_value_writer& writer, const std::string& type, double v) {
    if (type == "float") writer.write<float>(v);
    else if (type == "double") writer.write<double>(v);
    else if (type == "uchar") writer.write<std::uint8_t>(v);
    else if (type == "char") writer.write<std::int8_t>(v);
    else if (type == "ushort") writer.write<std::uint16_t>(v);
    else if (type == "short") writer.write<std::int16_t>(v);
    else if (type == "uint") writer.write<std::uint32_t>(v);
    else writer.write<std::int32_t>(v);
  }

  std::size_t n_;
  std::vector<Column> columns_;
};

void write_ply(const std::string& path, const py::object& points, const py::object& normals, const py::object& colors,
               const py::object& directions, bool binary, bool float_coordinates, const py::kwargs& properties) {
  const Rows3 rows(points, "points");
  const std::size_t n = rows.size();
  Ply_columns columns(n);
  if (!colors.is_none()) columns.add({"red", "green", "blue"}, checked_colors(colors, n));
  if (!directions.is_none()) columns.add({"dx", "dy", "dz"}, directions);
  for (const auto& [name, values] : properties) columns.add({py::cast<std::string>(name)}, values);
  const std::vector<Vector> normal = normals_of(normals, n);
  const auto indices = row_indices(n);
  const auto np = params::point_map(Row_point_map{&rows}).use_binary_mode(binary).float_coordinates(float_coordinates);
  py::gil_scoped_release release;
  if (normals.is_none()) dirfield::IO::write_PLY(path, indices, np, columns);
  else dirfield::IO::write_PLY(path, indices, np.normal_map(CGAL::make_property_map(normal)), columns);
}

}  // namespace

void bind_output(py::module_& m) {
  m.def(
      "render",
      [](const py::object& points, const py::object& normals, const py::object& colors, const py::object& values,
         const py::object& directions, int symmetry, std::pair<double, double> view, std::pair<int, int> size,
         const py::sequence& polylines, const py::object& markers, std::optional<std::string> path, long threads) {
        return render({points, normals, colors, values, directions, markers, polylines, symmetry, view, size, path}, threads);
      },
      "points"_a, "normals"_a = py::none(), py::kw_only(), "colors"_a = py::none(), "values"_a = py::none(),
      "directions"_a = py::none(), "symmetry"_a = 1, "view"_a = std::pair<double, double>(0, 0),
      "size"_a = std::pair<int, int>(900, 900), "polylines"_a = py::tuple(), "markers"_a = py::none(),
      "path"_a = py::none(), "threads"_a = 0,
      "Draws points as shaded splats seen by an orthographic camera, headless.\n\n"
      "points, normals: (N, 3); normals None: estimated. colors: (N, 3) uint8, or values: (N,) numbers colored by\n"
      "a viridis-like map from their 1st to 99th percentile (default light gray). directions: (N, 3), a field\n"
      "drawn as streaks (symmetry 1, 2 or 4). view: (azimuth, elevation) in degrees; (0, 0) looks along -z with +y\n"
      "up. size: (width, height) in pixels, 8 to 16384. polylines: (M, 3) arrays drawn over the points (for\n"
      "instance streamlines' points). markers: (K, 3) positions drawn as red dots (singularities).\n"
      "path: also write the picture there as PNG.\n"
      "Returns the picture, an (height, width, 3) uint8 array.");
  m.def("write_ply", &write_ply, "path"_a, "points"_a, "normals"_a = py::none(), py::kw_only(), "colors"_a = py::none(),
        "directions"_a = py::none(), "binary"_a = true, "float_coordinates"_a = false,
        "Writes points as a PLY file, whole or not at all: x y z (double, or float), nx ny nz (float) with\n"
        "normals, red green blue with colors ((N, 3) uint8), dx dy dz with directions ((N, 3), written with their\n"
        "dtype), then every further keyword argument as a property of that name: an (N,) array of float32,\n"
        "float64, bool or an integer type of at most 32 bits, written as that type.\n"
        "Raises OSError for a folder that cannot be written or a non-finite value (no file is left).\n\n"
        "    dirfield.write_ply('field.ply', points, field.normals, directions=field.directions, dist=field.dist)");
}

}  // namespace dirfield_python
