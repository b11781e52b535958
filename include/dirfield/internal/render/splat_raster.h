// Internal: the rasterizer behind render_points. An orthographic camera, blended surface splats with a depth
// buffer, and overlays (segments, dots) that show where they lie on the visible surface.
//
// Splats are blended as in surface splatting (Zwicker et al. 2001, without the screen-space prefilter): a
// first pass finds each pixel's front-most depth; a second accumulates, over the splats within a depth
// tolerance of it, Gaussian weights of the distance to the splat's center in its tangent plane, and the
// pixel takes the weighted mean of their shaded colors. Neighboring splats then fade into one another and
// the surface reads as continuous instead of as a mosaic of discs.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_SPLAT_RASTER_H
#define DIRFIELD_INTERNAL_SPLAT_RASTER_H

#include <dirfield/IO/Image.h>
#include <dirfield/internal/search/Point_tree.h>
#include <dirfield/internal/kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace dirfield {
namespace internal {

/// An orthographic camera at `azimuth` about +y and `elevation`, fitting the points' bounding box into
/// the image with a margin.
struct Render_camera {
  int width = 0, height = 0;
  Vector right, up, toward, light;  // `toward` points from the scene to the camera
  double scale = 1, cx = 0, cy = 0;

  Render_camera(const std::vector<Point>& points, int w, int h, double azimuth_deg, double elevation_deg)
      : width(w), height(h) {
    const double az = azimuth_deg * M_PI / 180, el = elevation_deg * M_PI / 180;
    toward = Vector(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
    right = CGAL::cross_product(Vector(0, 1, 0), toward);
    if (right.squared_length() < 1e-12) right = Vector(1, 0, 0);
    right = right / std::sqrt(right.squared_length());
    up = CGAL::cross_product(toward, right);
    const Vector l = toward + up * 0.6 - right * 0.4;
    light = l / std::sqrt(l.squared_length());
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Point& p : points) {
      const Vector v = p - CGAL::ORIGIN;
      x0 = std::min(x0, v * right);
      x1 = std::max(x1, v * right);
      y0 = std::min(y0, v * up);
      y1 = std::max(y1, v * up);
    }
    scale = 0.92 * std::min(w / std::max(x1 - x0, 1e-300), h / std::max(y1 - y0, 1e-300));
    cx = (x0 + x1) / 2;
    cy = (y0 + y1) / 2;
  }
  /// The pixel position of `p` and its depth (larger is nearer the camera).
  void screen(const Point& p, double& sx, double& sy, double& depth) const {
    const Vector v = p - CGAL::ORIGIN;
    sx = width / 2. + (v * right - cx) * scale;
    sy = height / 2. - (v * up - cy) * scale;
    depth = v * toward;
  }
  /// The pixel index of (x, y), or none outside the image.
  bool index(int x, int y, std::size_t& k) const {
    if (x < 0 || y < 0 || x >= width || y >= height) return false;
    k = std::size_t(y) * std::size_t(width) + std::size_t(x);
    return true;
  }
};

/// The mean distance to the nearest neighbor, and each point's distance to its 4th nearest one (a splat
/// must reach that far where the sampling is sparse, so that no holes show).
inline double splat_spacing(const std::vector<Point>& points, std::vector<double>& local) {
  Point_array copy(points.begin(), points.end());
  const Point_tree tree(copy, CGAL::Sequential_tag());
  local.assign(points.size(), 0);
  std::vector<std::pair<std::uint32_t, double>> near;
  double spacing = 0;
  for (std::size_t i = 0; i != points.size(); ++i) {
    near.clear();
    tree.nearest(points[i], 5, near);
    local[i] = near.size() > 1 ? std::sqrt(near.back().second) : 0;
    spacing += near.size() > 1 ? std::sqrt(near[1].second) : 0;
  }
  return spacing / double(points.size());
}

/// Blended splats: each point a disc of radius `radius[i]` in its tangent plane, shaded by its normal's
/// angle to the light. Keeps, per pixel, the front depth and the point weighing most there (`owner`).
class Splat_raster {
 public:
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();

  explicit Splat_raster(const Render_camera& camera)
      : camera_(camera), depth_(std::size_t(camera.width) * std::size_t(camera.height), -infinity()),
        owner_(depth_.size(), none) {}

  /// Draws every splat into `image`; `tolerance` is how far behind the front a splat still blends in.
  template <class ColorOf>
  void draw(const std::vector<Point>& points, const std::vector<Vector>& normals, const std::vector<double>& radius,
            double tolerance, const ColorOf& color_of, IO::Image& image) {
    // A splat seen at a grazing angle spans a long depth range, and its neighbors lie behind its plane
    // by up to that range: they still blend in.
    std::vector<float> extent(points.size()), front_extent(depth_.size(), 0);
    for (std::size_t i = 0; i != points.size(); ++i) {
      const double nt = std::max(0.25, std::abs(normals[i] * camera_.toward));
      extent[i] = float(radius[i] * std::sqrt(std::max(0., 1 - nt * nt)) / nt);
      for_each_pixel(points[i], normals[i], radius[i], [&](std::size_t k, double depth, double) {
        if (float(depth) <= depth_[k]) return;
        depth_[k] = float(depth);
        front_extent[k] = extent[i];
      });
    }
    std::vector<std::array<float, 4>> sum(depth_.size(), {0, 0, 0, 0});  // weighted color and weight
    std::vector<float> heaviest(depth_.size(), 0);
    const double rim = std::exp(-2.);  // the weight falls to 0 at the splat's rim: no visible edge
    for (std::size_t i = 0; i != points.size(); ++i) {
      const double shade = 0.3 + 0.7 * std::abs(normals[i] * camera_.light);
      const auto base = color_of(i);
      for_each_pixel(points[i], normals[i], radius[i], [&](std::size_t k, double depth, double rho2) {
        if (depth < depth_[k] - tolerance - std::max(extent[i], front_extent[k])) return;  // hidden
        const float w = float(std::exp(-2 * rho2 / (radius[i] * radius[i])) - rim);
        for (int c = 0; c != 3; ++c) sum[k][c] += w * float(base[c] * shade);
        sum[k][3] += w;
        if (w > heaviest[k]) heaviest[k] = w, owner_[k] = std::uint32_t(i);
      });
    }
    for (std::size_t k = 0; k != sum.size(); ++k) {
      if (sum[k][3] <= 0) continue;
      std::uint8_t* px = image.rgb.data() + 3 * k;
      for (int c = 0; c != 3; ++c) px[c] = std::uint8_t(std::min(255.f, sum[k][c] / sum[k][3] + 0.5f));
    }
  }
  /// The front depth at pixel k (minus infinity where no splat is).
  float depth(std::size_t k) const { return depth_[k]; }
  /// The point that weighs most at pixel k among the visible ones, or `none`.
  std::uint32_t owner(std::size_t k) const { return owner_[k]; }

  /// Paints a segment from a to b, `width` pixels wide, where it lies no deeper than `tolerance` under the
  /// surface; `color(t)` gives its color from a (t = 0) to b (t = 1).
  template <class ColorAt>
  void segment(const Point& a, const Point& b, int width, double tolerance, const ColorAt& color, IO::Image& image) const {
    double ax, ay, ad, bx, by, bd;
    camera_.screen(a, ax, ay, ad);
    camera_.screen(b, bx, by, bd);
    const int steps = std::max(1, int(std::ceil(std::max(std::abs(bx - ax), std::abs(by - ay)) * 2)));
    for (int s = 0; s <= steps; ++s) {
      const double t = double(s) / steps;
      for (int dy = 0; dy != width; ++dy)
        for (int dx = 0; dx != width; ++dx) {
          std::size_t k;
          if (!camera_.index(int(ax + (bx - ax) * t) + dx, int(ay + (by - ay) * t) + dy, k)) continue;
          if (ad + (bd - ad) * t < depth_[k] - tolerance) continue;
          const auto c = color(t);
          std::copy(c.begin(), c.end(), image.rgb.data() + 3 * k);
        }
    }
  }
  /// Paints a dot of 5 pixels' radius with a dark rim at `p`, where it is no deeper than `tolerance`.
  template <class Color>
  void dot(const Point& p, const Color& color, double tolerance, IO::Image& image) const {
    double mx, my, depth;
    camera_.screen(p, mx, my, depth);
    for (int dy = -5; dy <= 5; ++dy)
      for (int dx = -5; dx <= 5; ++dx) {
        std::size_t k;
        if (dx * dx + dy * dy > 25 || !camera_.index(int(mx) + dx, int(my) + dy, k)) continue;
        if (depth < depth_[k] - tolerance) continue;
        const bool rim = dx * dx + dy * dy > 12;
        for (int c = 0; c != 3; ++c) image.rgb[3 * k + std::size_t(c)] = rim ? 0 : color[c];
      }
  }

 private:
  static float infinity() { return std::numeric_limits<float>::infinity(); }

  // Calls f(pixel, depth, rho^2) for each pixel of p's splat: the pixel's ray meets the tangent plane at
  // distance rho from p, within the radius (an ellipse on screen). Grazing splats are thickened.
  template <class F>
  void for_each_pixel(const Point& p, const Vector& n, double radius, const F& f) const {
    double sx, sy, depth;
    camera_.screen(p, sx, sy, depth);
    const int radius_px = std::max(1, int(std::ceil(radius * camera_.scale)));
    const double nr = n * camera_.right, nu = n * camera_.up, nt_raw = n * camera_.toward;
    const double nt = std::abs(nt_raw) < 0.25 ? (nt_raw < 0 ? -0.25 : 0.25) : nt_raw;
    const int x0 = int(std::floor(sx)), y0 = int(std::floor(sy));
    for (int y = y0 - radius_px; y <= y0 + radius_px; ++y)
      for (int x = x0 - radius_px; x <= x0 + radius_px; ++x) {
        // The pixel's center, in world units from p along right and up, and the plane's depth there.
        const double ux = (x + 0.5 - sx) / camera_.scale, uy = (sy - y - 0.5) / camera_.scale;
        const double t = -(nr * ux + nu * uy) / nt, rho2 = ux * ux + uy * uy + t * t;
        std::size_t k;
        if (rho2 > radius * radius || !camera_.index(x, y, k)) continue;
        f(k, depth + t, rho2);
      }
  }

  const Render_camera& camera_;
  std::vector<float> depth_;
  std::vector<std::uint32_t> owner_;
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_SPLAT_RASTER_H
