// The dirfield program: reading a point set with all its PLY properties, and the properties the
// program's own outputs carry (a field dx dy dz, colors red green blue, scalars), for `render` and `export`.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_CLI_POINT_SET_H
#define DIRFIELD_CLI_POINT_SET_H

#include "cli.h"

#include <dirfield/render_points.h>

#include <CGAL/Point_set_3.h>

#include <optional>
#include <string>
#include <vector>

namespace cli {

using Point_set = CGAL::Point_set_3<Point, Vector>;

/// Reads `in` with every property of a PLY file (other formats: points and normals); the same errors as
/// every reader for a missing or malformed file.
void read_point_set_with_properties(const std::string& in, Point_set& points);
/// A scalar property of any PLY number type, as doubles; none if the file has no such property.
std::optional<std::vector<double>> scalar_values(const Point_set& points, const std::string& name);
/// The field written by `dirfield field` (dx dy dz), if the file has one.
std::optional<std::vector<dirfield::Vector>> field_directions(const Point_set& points);
/// The colors written by `dirfield texture` (red green blue), if the file has them.
std::optional<std::vector<dirfield::Color>> point_colors(const Point_set& points);

}  // namespace cli

#endif  // DIRFIELD_CLI_POINT_SET_H
