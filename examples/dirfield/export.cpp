// dirfield export IN.ply OUT.ply: a PLY file that point-cloud viewers show as the field. MeshLab and
// CloudCompare load a vertex's position, normal, color and (CloudCompare) properties named scalar_*;
// they drop the rest. So the field's direction becomes the normal (drawn as the normal's glyph), one chosen
// property a scalar (scalar_NAME, and MeshLab's vertex quality), and colors pass through.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands.h"
#include "point_set.h"

#include <dirfield/IO/write_PLY.h>

#include <cmath>
#include <iostream>

namespace cli {
namespace {

/// The direction to show at each point: the field's, unit length, or the normal where the file has no field.
std::vector<Vector> shown_directions(const Point_set& points, const std::optional<std::vector<dirfield::Vector>>& field,
                                     const std::string& in) {
  if (!field && !points.has_normal_map())
    throw dirfield::Invalid_input(in + ": no field (dx dy dz) and no normals to export");
  std::vector<Vector> out;
  out.reserve(points.size());
  std::size_t k = 0;
  for (auto i : points) {
    const dirfield::Vector d = field ? (*field)[k] : dirfield::internal::to_work_vector(points.normal(i));
    const double length = std::sqrt(d.squared_length());
    out.push_back(length > 0 && std::isfinite(length) ? Vector(d.x() / length, d.y() / length, d.z() / length)
                                                      : Vector(0, 0, 0));
    ++k;
  }
  return out;
}

int run_export(const Arguments& args) {
  const Thread_limit threads(args.integer("threads", 0, 0, 1024));
  Report report;
  report.stage("read");
  const std::string in = args.positional[0];
  Point_set points;
  read_point_set_with_properties(in, points);
  const auto field = field_directions(points);
  const std::vector<Vector> directions = shown_directions(points, field, in);
  std::vector<float> scalar;
  const std::string name = args.text("scalar");
  if (!name.empty()) {
    const auto values = scalar_values(points, name);
    if (!values) throw dirfield::Invalid_input(in + ": no property '" + name + "' to export as a scalar");
    for (double v : *values) scalar.push_back(std::isfinite(v) ? float(v) : 0.f);
  }
  const auto colors = point_colors(points);

  report.stage("write");
  std::vector<Point> positions(points.points().begin(), points.points().end());
  std::vector<std::size_t> indices(points.size());
  for (std::size_t i = 0; i != indices.size(); ++i) indices[i] = i;
  const auto np = dirfield::parameters::point_map(CGAL::make_property_map(positions))
                      .normal_map(CGAL::make_property_map(directions))
                      .use_binary_mode(!args.has("ascii"))
                      .float_coordinates(args.has("float"));
  namespace IO = dirfield::IO;
  const std::string& out = args.positional[1];
  // (A property map over an empty vector would bind a reference to its null data: maps only where used.)
  const auto scalar_property = [&](const std::string& ply_name) {
    return IO::scalar_property<float>(ply_name, CGAL::make_property_map(scalar));
  };
  const auto color_property = [&] { return IO::color_property(CGAL::make_property_map(*colors)); };
  if (!name.empty() && colors)
    IO::write_PLY(out, indices, np, scalar_property("scalar_" + name), scalar_property("quality"), color_property());
  else if (!name.empty())
    IO::write_PLY(out, indices, np, scalar_property("scalar_" + name), scalar_property("quality"));
  else if (colors)
    IO::write_PLY(out, indices, np, color_property());
  else
    IO::write_PLY(out, indices, np);
  report.end_stage();
  std::cout << "export: " << points.size() << " points, the " << (field ? "field" : "normals")
            << " as normals" << (name.empty() ? "" : ", " + name + " as scalar_" + name)
            << (colors ? ", colors" : "") << '\n';
  finish(report, args, threads, points.size());
  return 0;
}

}  // namespace

const Command& export_command() {
  static const Command command{
      "export",
      {"IN", "OUT.ply"},
      "Writes a PLY that MeshLab and CloudCompare show: the field (dx dy dz) as the normals.\n"
      "A chosen property becomes a scalar (scalar_NAME, and MeshLab's quality); red green blue pass\n"
      "through. Without a field the normals are kept.",
      {{"scalar", "PROPERTY", "also write this property of IN as scalar_PROPERTY and quality"},
       {"float", "", "write float coordinates (for viewers that read no doubles, such as PCL)"},
       {"ascii", "", "write ASCII PLY instead of binary"}},
      run_export};
  return command;
}

}  // namespace cli
