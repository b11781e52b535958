// dirfield: a headless picture of a point set and its direction field.
//
// `render_points(points, normals, options, colors, directions, symmetry)` draws every point as a shaded disc
// (splat) in its tangent plane, blended with its neighbors by Gaussian weights so that the surface reads as
// continuous (internal/render/splat_raster.h), and the field as short streaks drawn on a regular screen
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
#include <dirfield/IO/Image.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/errors.h>
#include <dirfield/internal/render/splat_raster.h>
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
  Point position;  ///< where it lies, in world coordinates
  Color color{220, 30, 30};  ///< red by default
};

/// A polyline drawn over the picture where visible, two pixels wide (streamlines, contours).
struct Render_polyline {
  std::vector<Point> points;  ///< its vertices, in world coordinates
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

/// A perceptually ordered colormap (viridis-like).
/// \param t a value in [0, 1] (clamped; NaN counts as 0)
/// \returns its color, from dark purple at 0 to yellow at 1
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

/// Colors for scalar values, mapped by `colormap` from their 1st to 99th percentile.
/// \param values the values
/// \returns one color per value (gray for a value that is not finite)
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

namespace internal {
/// The field as short streaks on a regular screen grid over the visible surface: shaded from dark head to
/// light tail for a vector field, plain for line fields, crossed for cross fields.
inline void draw_streaks(const Splat_raster& raster, const Render_camera& camera, const std::vector<Point>& points,
                         const std::vector<Vector>& normals, const std::vector<Vector>& directions, int symmetry,
                         double length, int spacing, double tolerance, IO::Image& image) {
  auto draw = [&](const Point& a, const Point& b, bool shaded_head) {
    raster.segment(a, b, 1, tolerance, [&](double t) {
      const std::uint8_t level = shaded_head ? std::uint8_t(200 * (1 - t)) : 20;
      return Color{level, level, level};
    }, image);
  };
  for (int y = spacing / 2; y < camera.height; y += spacing)
    for (int x = spacing / 2; x < camera.width; x += spacing) {
      std::size_t k = 0;
      camera.index(x, y, k);
      const std::uint32_t i = raster.owner(k);
      if (i == Splat_raster::none) continue;
      const Vector& d = directions[i];
      if (d.squared_length() == 0) continue;
      const Vector half = d * (length / 2 / std::sqrt(d.squared_length()));
      draw(points[i] - half, points[i] + half, symmetry == 1);
      if (symmetry == 4) {
        const Vector other = CGAL::cross_product(normals[i], half);
        draw(points[i] - other, points[i] + other, false);
      }
    }
}
}  // namespace internal

/// Draws `points` with their `normals` as shaded splats, seen by an orthographic camera (`options`), colored
/// by `colors` (default light gray), with the field `directions` of symmetry `symmetry` as streaks if given,
/// then `options.polylines` and `options.markers`.
/// \param points the points \param normals one unit normal per point
/// \param options the image size, the camera, and what is drawn over the points
/// \param colors one color per point, or null: light gray
/// \param directions one direction per point (zero: none), or null: no streaks
/// \param symmetry N of the directions: 1 (streaks shaded from head to tail), 2 (plain), 4 (crossed)
/// \returns the RGB image
/// \throws Invalid_input for no points, arrays of different sizes, or an image size outside 8 to 16384
///   pixels
inline IO::Image render_points(const std::vector<Point>& points, const std::vector<Vector>& normals,
                               const Render_options& options, const std::vector<Color>* colors = nullptr,
                               const std::vector<Vector>* directions = nullptr, int symmetry = 1) {
  const std::size_t n = points.size();
  if (n == 0) throw Invalid_input("render_points: no points");
  if (normals.size() != n || (colors && colors->size() != n) || (directions && directions->size() != n))
    throw Invalid_input("render_points: the arrays differ in size");
  if (options.width < 8 || options.height < 8 || options.width > 16384 || options.height > 16384)
    throw Invalid_input("render_points: the image size must be between 8 and 16384 pixels");

  const internal::Render_camera camera(points, options.width, options.height, options.azimuth, options.elevation);
  std::vector<double> local;
  double spacing = internal::splat_spacing(points, local);
  if (!(spacing > 0)) spacing = std::max(options.width, options.height) / camera.scale / std::sqrt(double(n));
  const double splat = options.splat_radius > 0 ? options.splat_radius : 0.9 * spacing;
  const double streak = options.streak_length != 0 ? options.streak_length : 4 * spacing;
  // Each splat reaches 1.25 times its 4th neighbor's distance, so that sparse parts show no holes.
  std::vector<double> radius(n, splat);
  if (!(options.splat_radius > 0))
    for (std::size_t i = 0; i != n; ++i) radius[i] = std::max(splat, 1.25 * local[i]);

  IO::Image image(options.width, options.height);
  internal::Splat_raster raster(camera);
  const Color gray{200, 200, 200};
  raster.draw(points, normals, radius, splat, [&](std::size_t i) { return colors ? (*colors)[i] : gray; }, image);

  // Overlays show where they are no deeper than 3 splat radii under the surface.
  const double tolerance = 3 * splat;
  if (directions && streak > 0) internal::draw_streaks(raster, camera, points, normals, *directions, symmetry, streak,
                                                      options.streak_spacing, tolerance, image);
  for (const Render_polyline& line : options.polylines)
    for (std::size_t i = 0; i + 1 < line.points.size() + (line.closed ? 1 : 0); ++i)
      raster.segment(line.points[i], line.points[(i + 1) % line.points.size()], 2, tolerance,
                     [&](double) { return line.color; }, image);
  for (const Marker& marker : options.markers) raster.dot(marker.position, marker.color, tolerance, image);
  return image;
}

/// Markers at singularities: red for positive indices, blue for the others.
/// \tparam SingularityRange a range of elements with `position` (a `dirfield::Point`) and `index`, such as
///   the `std::vector<Singularity>` of `find_singularities`
/// \param singularities the singularities
/// \returns one marker per singularity, in order
template <class SingularityRange>
std::vector<Marker> singularity_markers(const SingularityRange& singularities) {
  std::vector<Marker> out;
  for (const auto& s : singularities) out.push_back({s.position, s.index > 0 ? Color{220, 30, 30} : Color{30, 80, 230}});
  return out;
}

/// Draws a field on its graph's points, by `render_points`.
/// \param graph the graph \param field a field on `graph` \param options as in `render_points`
/// \param values one value per vertex (graph order) the points are colored by (see `colors_of`), or null:
///   light gray
/// \returns the RGB image
/// \throws Invalid_input as `render_points` does (`values` of another size than the graph included)
inline IO::Image render_field(const Neighborhood_graph& graph, const Direction_field& field, const Render_options& options,
                              const std::vector<double>* values = nullptr) {
  const std::vector<Point> points(graph.points().begin(), graph.points().end());
  const std::vector<Vector> normals(field.normals().begin(), field.normals().end());
  const std::vector<Vector> directions(field.directions().begin(), field.directions().end());
  if (!values) return render_points(points, normals, options, nullptr, &directions, field.symmetry());
  const std::vector<Color> colors = colors_of(*values);
  return render_points(points, normals, options, &colors, &directions, field.symmetry());
}

}  // namespace dirfield

#endif  // DIRFIELD_RENDER_POINTS_H
