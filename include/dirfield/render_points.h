// dirfield: a headless picture of a point set and its direction field.
//
// `render_points(points, normals, options, colors, directions, symmetry)` draws every point as a shaded disc
// (splat) in its tangent plane, with a per-pixel depth buffer, and the field as short streaks drawn on a regular screen
// grid over the visible surface: dark at the head and light at the tail for a vector field (N = 1), plain
// for line fields, crossed for cross fields. The camera is orthographic, looking at the bounding box from
// the given azimuth (about the +y axis) and elevation; +y is up. The result is an RGB image
// (`IO::write_PNG` saves it). `render_field(graph, field, options, values)` draws a field on its graph;
// `options.markers` adds dots, for instance `singularity_markers(find_singularities(graph, field))`.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_RENDER_POINTS_H
#define DIRFIELD_RENDER_POINTS_H

#include <dirfield/Direction_field.h>
#include <dirfield/IO/PNG.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/errors.h>
#include <dirfield/internal/Point_tree.h>
#include <dirfield/internal/kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace dirfield {

/// An RGB color, 0 to 255 per channel.
using Color = std::array<std::uint8_t, 3>;

/// A dot drawn over the picture where visible, for instance at a singularity.
struct Marker {
  internal::Point position;  ///< where it lies, in world coordinates
  Color color{220, 30, 30};  ///< red by default
};

/// A polyline drawn over the picture where visible, two pixels wide (streamlines, contours).
struct Render_polyline {
  std::vector<internal::Point> points;  ///< its vertices, in world coordinates
  bool closed = false;                  ///< the last point joins the first
  Color color{20, 20, 20};              ///< near-black by default
};

/// How `render_points` and `render_field` draw: the image size, the camera, the sizes of splats and streaks,
/// and what is drawn over the picture.
struct Render_options {
  ///@{
  int width = 900, height = 900;  ///< the image size, in pixels
  ///@}
  ///@{
  double azimuth = 0, elevation = 0;  ///< degrees; azimuth 0 looks along -z, elevation 90 from above
  ///@}
  double splat_radius = 0;            ///< world units; 0: from the points' spacing
  double streak_length = 0;           ///< world units; 0: from the spacing; negative: no streaks
  int streak_spacing = 14;            ///< pixels between streaks
  std::vector<Render_polyline> polylines;  ///< drawn two pixels wide where visible
  std::vector<Marker> markers;        ///< drawn as dots of 5 pixels' radius
};

/// A perceptually ordered colormap (viridis-like) for t in [0, 1].
inline Color colormap(double t) {
  static const double stops[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0., 0., 1.) * 4;
  const int i = std::min(3, int(t));
  const double f = t - i;
  Color c;
  for (int k = 0; k != 3; ++k) c[k] = std::uint8_t(stops[i][k] * (1 - f) + stops[i + 1][k] * f + 0.5);
  return c;
}

/// Colors for scalar values, mapped from their 1st to 99th percentile.
inline std::vector<Color> colors_of(const std::vector<double>& values) {
  std::vector<double> finite;
  for (double v : values)
    if (std::isfinite(v)) finite.push_back(v);
  std::vector<Color> out(values.size(), Color{128, 128, 128});
  if (finite.empty()) return out;
  std::sort(finite.begin(), finite.end());
  const double lo = finite[finite.size() / 100], hi = finite[finite.size() - 1 - finite.size() / 100];
  for (std::size_t i = 0; i != values.size(); ++i)
    if (std::isfinite(values[i])) out[i] = colormap(hi > lo ? (values[i] - lo) / (hi - lo) : 0.5);
  return out;
}

/// Draws `points` with their `normals` as shaded splats, seen by an orthographic camera (`options`), colored
/// by `colors` (default light gray), with the field `directions` of symmetry `symmetry` as streaks if given,
/// then `options.polylines` and `options.markers`. Every array has one entry per point. Throws
/// `Invalid_input` for no points, arrays of different sizes, or an image size outside 8 to 16384 pixels.
inline IO::Image render_points(const std::vector<internal::Point>& points, const std::vector<internal::Vector>& normals,
                               const Render_options& options, const std::vector<Color>* colors = nullptr,
                               const std::vector<internal::Vector>* directions = nullptr, int symmetry = 1) {
  using internal::Point;
  using internal::Vector;
  const std::size_t n = points.size();
  if (n == 0) throw Invalid_input("render_points: no points");
  if (normals.size() != n || (colors && colors->size() != n) || (directions && directions->size() != n))
    throw Invalid_input("render_points: the arrays differ in size");
  if (options.width < 8 || options.height < 8 || options.width > 16384 || options.height > 16384)
    throw Invalid_input("render_points: the image size must be between 8 and 16384 pixels");

  // Camera frame: `toward` points from the scene to the camera.
  const double az = options.azimuth * M_PI / 180, el = options.elevation * M_PI / 180;
  const Vector toward(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
  Vector right = CGAL::cross_product(Vector(0, 1, 0), toward);
  if (right.squared_length() < 1e-12) right = Vector(1, 0, 0);
  right = right / std::sqrt(right.squared_length());
  const Vector up = CGAL::cross_product(toward, right);
  const Vector light = [&] {
    const Vector l = toward + up * 0.6 - right * 0.4;
    return l / std::sqrt(l.squared_length());
  }();

  // Fit the projected points into the image, with a margin.
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Point& p : points) {
    const Vector v = p - CGAL::ORIGIN;
    x0 = std::min(x0, v * right);
    x1 = std::max(x1, v * right);
    y0 = std::min(y0, v * up);
    y1 = std::max(y1, v * up);
  }
  const double scale = 0.92 * std::min(options.width / std::max(x1 - x0, 1e-300), options.height / std::max(y1 - y0, 1e-300));
  const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  auto screen = [&](const Point& p, double& sx, double& sy, double& depth) {
    const Vector v = p - CGAL::ORIGIN;
    sx = options.width / 2. + (v * right - cx) * scale;
    sy = options.height / 2. - (v * up - cy) * scale;
    depth = v * toward;
  };

  // The spacing: the mean distance to the nearest neighbor; and each point's own splat radius, larger
  // where the sampling is sparse (1.25 times the distance to its 4th nearest neighbor), so that no holes show.
  internal::Point_array copy(points.begin(), points.end());
  const internal::Point_tree tree(copy, CGAL::Sequential_tag());
  std::vector<double> local(n);
  std::vector<std::pair<std::uint32_t, double>> near;
  double spacing = 0;
  for (std::size_t i = 0; i != n; ++i) {
    near.clear();
    tree.nearest(points[i], 5, near);
    local[i] = near.size() > 1 ? std::sqrt(near.back().second) : 0;
    spacing += near.size() > 1 ? std::sqrt(near[1].second) : 0;
  }
  spacing /= double(n);
  if (!(spacing > 0)) spacing = std::max(x1 - x0, y1 - y0) / std::sqrt(double(n));
  const double splat = options.splat_radius > 0 ? options.splat_radius : 0.9 * spacing;
  const double streak = options.streak_length != 0 ? options.streak_length : 4 * spacing;

  IO::Image image(options.width, options.height);
  std::vector<float> zbuffer(std::size_t(options.width) * std::size_t(options.height),
                             -std::numeric_limits<float>::infinity());
  std::vector<std::uint32_t> owner(zbuffer.size(), std::numeric_limits<std::uint32_t>::max());
  for (std::size_t i = 0; i != n; ++i) {
    double sx, sy, depth;
    screen(points[i], sx, sy, depth);
    const double radius = options.splat_radius > 0 ? splat : std::max(splat, 1.25 * local[i]);
    const int radius_px = std::max(1, int(std::ceil(radius * scale)));
    const double shade = 0.3 + 0.7 * std::abs(normals[i] * light);
    const Color base = colors ? (*colors)[i] : Color{200, 200, 200};
    // The splat is the point's tangent disc: each pixel takes the depth of the tangent plane under it, and
    // belongs to the disc if that plane point is within the radius (an ellipse on screen).
    const double nr = normals[i] * right, nu = normals[i] * up, nt_raw = normals[i] * toward;
    const double nt = std::abs(nt_raw) < 0.25 ? (nt_raw < 0 ? -0.25 : 0.25) : nt_raw;  // grazing: thickened
    for (int dy = -radius_px; dy <= radius_px; ++dy)
      for (int dx = -radius_px; dx <= radius_px; ++dx) {
        const double ux = dx / scale, uy = -dy / scale, t = -(nr * ux + nu * uy) / nt;
        if (ux * ux + uy * uy + t * t > radius * radius) continue;
        const int x = int(sx) + dx, y = int(sy) + dy;
        if (x < 0 || y < 0 || x >= options.width || y >= options.height) continue;
        const std::size_t k = std::size_t(y) * std::size_t(options.width) + std::size_t(x);
        if (float(depth + t) <= zbuffer[k]) continue;
        zbuffer[k] = float(depth + t);
        owner[k] = std::uint32_t(i);
        std::uint8_t* px = image.pixel(x, y);
        for (int c = 0; c != 3; ++c) px[c] = std::uint8_t(std::min(255., base[c] * shade));
      }
  }

  // A segment over the surface: a pixel shows if it is no deeper than 3 splat radii under the surface; its
  // color is `color(t)` for t from a (0) to b (1), widened by `width` pixels.
  const double tolerance = 3 * splat;
  const auto segment = [&](const Point& a, const Point& b, int width, const auto& color) {
    double ax, ay, ad, bx, by, bd;
    screen(a, ax, ay, ad);
    screen(b, bx, by, bd);
    const int steps = std::max(1, int(std::ceil(std::max(std::abs(bx - ax), std::abs(by - ay)) * 2)));
    for (int s = 0; s <= steps; ++s) {
      const double t = double(s) / steps;
      for (int dy = 0; dy != width; ++dy)
        for (int dx = 0; dx != width; ++dx) {
          const int x = int(ax + (bx - ax) * t) + dx, y = int(ay + (by - ay) * t) + dy;
          if (x < 0 || y < 0 || x >= options.width || y >= options.height) continue;
          const std::size_t k = std::size_t(y) * std::size_t(options.width) + std::size_t(x);
          if (ad + (bd - ad) * t < zbuffer[k] - tolerance) continue;
          const Color c = color(t);
          std::uint8_t* px = image.pixel(x, y);
          for (int i = 0; i != 3; ++i) px[i] = c[i];
        }
    }
  };
  if (directions && streak > 0) {
    auto draw = [&](const Point& a, const Point& b, bool shaded_head) {
      segment(a, b, 1, [&](double t) {
        const std::uint8_t level = shaded_head ? std::uint8_t(200 * (1 - t)) : 20;
        return Color{level, level, level};
      });
    };
    for (int y = options.streak_spacing / 2; y < options.height; y += options.streak_spacing)
      for (int x = options.streak_spacing / 2; x < options.width; x += options.streak_spacing) {
        const std::uint32_t i = owner[std::size_t(y) * std::size_t(options.width) + std::size_t(x)];
        if (i == std::numeric_limits<std::uint32_t>::max()) continue;
        const Vector& d = (*directions)[i];
        if (d.squared_length() == 0) continue;
        const Vector half = d * (streak / 2 / std::sqrt(d.squared_length()));
        draw(points[i] - half, points[i] + half, symmetry == 1);
        if (symmetry == 4) {
          const Vector other = CGAL::cross_product(normals[i], half);
          draw(points[i] - other, points[i] + other, false);
        }
      }
  }

  for (const Render_polyline& line : options.polylines)
    for (std::size_t i = 0; i + 1 < line.points.size() + (line.closed ? 1 : 0); ++i)
      segment(line.points[i], line.points[(i + 1) % line.points.size()], 2, [&](double) { return line.color; });

  const double marker_tolerance = 3 * splat;
  for (const Marker& marker : options.markers) {
    double mx, my, depth;
    screen(marker.position, mx, my, depth);
    for (int dy = -5; dy <= 5; ++dy)
      for (int dx = -5; dx <= 5; ++dx) {
        const int x = int(mx) + dx, y = int(my) + dy;
        if (dx * dx + dy * dy > 25 || x < 0 || y < 0 || x >= options.width || y >= options.height) continue;
        if (depth < zbuffer[std::size_t(y) * std::size_t(options.width) + std::size_t(x)] - marker_tolerance) continue;
        std::uint8_t* px = image.pixel(x, y);
        const bool rim = dx * dx + dy * dy > 12;
        for (int c = 0; c != 3; ++c) px[c] = rim ? 0 : marker.color[c];
      }
  }
  return image;
}

/// Markers at singularities: red for positive indices, blue for negative ones.
template <class SingularityRange>
std::vector<Marker> singularity_markers(const SingularityRange& singularities) {
  std::vector<Marker> out;
  for (const auto& s : singularities) out.push_back({s.position, s.index > 0 ? Color{220, 30, 30} : Color{30, 80, 230}});
  return out;
}

/// A field on its graph's points, colored by `values` (one per vertex, graph order; see `colors_of`) if given.
inline IO::Image render_field(const Neighborhood_graph& graph, const Direction_field& field, const Render_options& options,
                              const std::vector<double>* values = nullptr) {
  const std::vector<internal::Point> points(graph.points().begin(), graph.points().end());
  const std::vector<internal::Vector> normals(field.normals().begin(), field.normals().end());
  const std::vector<internal::Vector> directions(field.directions().begin(), field.directions().end());
  if (!values) return render_points(points, normals, options, nullptr, &directions, field.symmetry());
  const std::vector<Color> colors = colors_of(*values);
  return render_points(points, normals, options, &colors, &directions, field.symmetry());
}

}  // namespace dirfield

#endif  // DIRFIELD_RENDER_POINTS_H
