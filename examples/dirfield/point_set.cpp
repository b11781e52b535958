// SPDX-License-Identifier: GPL-3.0-or-later
#include "point_set.h"

#include <dirfield/IO/read_points.h>

#include <CGAL/IO/PLY.h>
#include <CGAL/Point_set_3/IO.h>

#include <fstream>

namespace cli {

void read_point_set_with_properties(const std::string& in, Point_set& points) {
  if (dirfield::IO::internal::lowercase_extension(in) != "ply") {
    dirfield::IO::read_point_set(in, points);
    return;
  }
  dirfield::IO::internal::Point_file_header header;
  dirfield::IO::internal::read_checked(in, header);  // the same checks as every reader: a clear error
  std::ifstream stream(in, std::ios::binary);
  dirfield::IO::internal::Cerr_capture quiet;
  if (!CGAL::IO::read_PLY(stream, points)) throw dirfield::IO_error(in + ": malformed PLY file");
}

std::optional<std::vector<double>> scalar_values(const Point_set& points, const std::string& name) {
  std::optional<std::vector<double>> out;
  auto try_type = [&](auto sample) {
    using T = decltype(sample);
    if (out) return;
    auto [map, found] = points.property_map<T>(name);
    if (!found) return;
    out.emplace();
    for (auto i : points) out->push_back(double(map[i]));
  };
  try_type(float());
  try_type(double());
  try_type((unsigned char)(0));
  try_type((signed char)(0));
  try_type(int());
  try_type((unsigned int)(0));
  try_type(short());
  try_type((unsigned short)(0));
  return out;
}

std::optional<std::vector<dirfield::Vector>> field_directions(const Point_set& points) {
  const auto dx = scalar_values(points, "dx"), dy = scalar_values(points, "dy"), dz = scalar_values(points, "dz");
  if (!dx || !dy || !dz) return std::nullopt;
  std::vector<dirfield::Vector> out;
  out.reserve(dx->size());
  for (std::size_t i = 0; i != dx->size(); ++i) out.emplace_back((*dx)[i], (*dy)[i], (*dz)[i]);
  return out;
}

std::optional<std::vector<dirfield::Color>> point_colors(const Point_set& points) {
  auto [red, has_red] = points.property_map<unsigned char>("red");
  auto [green, has_green] = points.property_map<unsigned char>("green");
  auto [blue, has_blue] = points.property_map<unsigned char>("blue");
  if (!has_red || !has_green || !has_blue) return std::nullopt;
  std::vector<dirfield::Color> out;
  out.reserve(points.size());
  for (auto i : points) out.push_back({red[i], green[i], blue[i]});
  return out;
}

}  // namespace cli
