// dirfield render IN.ply OUT.png: a picture of a point set in its own colors or colored by a property, with
// its field as streaks.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands.h"
#include "point_set.h"

#include <dirfield/IO/PNG.h>
#include <dirfield/estimate_normals.h>
#include <dirfield/render_points.h>

#include <iostream>
#include <optional>

namespace cli {
namespace {

std::pair<double, double> two_numbers(const std::string& option, const std::string& text) {
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos) throw Usage_error(option + ": expected two numbers A,B, got '" + text + "'");
  return {parse_real(option, text.substr(0, comma), -1e6, 1e6), parse_real(option, text.substr(comma + 1), -1e6, 1e6)};
}

int run_render(const Arguments& args) {
  const Thread_limit threads(args.integer("threads", 0, 0, 1024));
  dirfield::Render_options options;
  if (args.has("view")) std::tie(options.azimuth, options.elevation) = two_numbers("--view", args.text("view"));
  if (args.has("size")) {
    const auto [w, h] = two_numbers("--size", args.text("size"));
    if (w != std::floor(w) || h != std::floor(h) || w < 8 || h < 8 || w > 16384 || h > 16384)
      throw Usage_error("--size: expected whole widths and heights in [8, 16384], got '" + args.text("size") + "'");
    options.width = int(w);
    options.height = int(h);
  }
  const long symmetry = args.integer("symmetry", 1, 1, 4);
  if (symmetry == 3) throw Usage_error("--symmetry: expected 1, 2 or 4");
  Report report;
  report.stage("read");
  const std::string in = args.positional[0];
  Point_set points;
  read_point_set_with_properties(in, points);
  if (!points.has_normal_map()) {
    report.stage("normals");
    points.add_normal_map();
    dirfield::estimate_normals(points, points.parameters());
  }
  std::vector<dirfield::Point> p;
  std::vector<dirfield::Vector> n;
  for (auto i : points) {
    p.push_back(dirfield::internal::to_work_point(points.point(i)));
    n.push_back(dirfield::internal::to_work_vector(points.normal(i)));
  }
  // The colors: a scalar asked for, else the file's own (a texture), else none (light gray).
  std::optional<std::vector<dirfield::Color>> colors;
  if (args.has("color-by")) {
    const auto values = scalar_values(points, args.text("color-by"));
    if (!values) throw dirfield::Invalid_input(in + ": no property '" + args.text("color-by") + "' to color by");
    colors = dirfield::colors_of(*values);
  } else {
    colors = point_colors(points);
  }
  // The streaks: as asked, else unless the picture shows the file's own colors.
  const std::string streaks = args.text("streaks", args.has("color-by") || !colors ? "yes" : "no");
  if (streaks != "yes" && streaks != "no") throw Usage_error("--streaks: expected yes or no, got '" + streaks + "'");
  std::optional<std::vector<dirfield::Vector>> directions;
  if (streaks == "yes") directions = field_directions(points);
  report.stage("render");
  const dirfield::IO::Image image = dirfield::render_points(p, n, options, colors ? &*colors : nullptr,
                                                            directions ? &*directions : nullptr, int(symmetry));
  report.stage("write");
  dirfield::IO::write_PNG(args.positional[1], image);
  report.end_stage();
  std::cout << "render: " << p.size() << " points" << (directions ? " with a field" : "") << ", "
            << options.width << "x" << options.height << " image\n";
  finish(report, args, threads, p.size());
  return 0;
}

}  // namespace

const Command& render_command() {
  static const Command command{
      "render",
      {"IN", "OUT.png"},
      "Draws a point set as shaded splats, with its field (dx dy dz) as streaks, headless, to a PNG.\n"
      "Colors: a scalar property (--color-by), else the file's red green blue, else light gray.\n"
      "+y is up; the view is orthographic.",
      {{"color-by", "PROPERTY", "color by a scalar property of IN (e.g. dist)"},
       {"streaks", "yes|no", "draw the field (default: yes, but no when showing the file's own colors)"},
       {"view", "AZIMUTH,ELEVATION", "camera angles in degrees (default 0,0: looking along -z)"},
       {"size", "W,H", "image size in pixels (default 900,900)"},
       {"symmetry", "N", "draw the field as 1, 2 or 4 directions (default 1)"}},
      run_render};
  return command;
}

}  // namespace cli
