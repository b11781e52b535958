// dirfield: projection onto a point-set surface through CGAL's jet fitting (a model of SurfaceProjection,
// see Surface_projection.h).
//
//   dirfield::Jet_projection project(graph, field.normals(), np);
//   std::optional<dirfield::Surface_point> s = project(q);
//
// `CGAL::Monge_via_jet_fitting` of degree `degree_fitting` (default 2) fits a height function over the
// `neighbor_count` (default 40) samples nearest q, the nearest first (the Monge frame's origin lies on the
// jet above it). In that frame (d1, d2, n) the jet is
//   z = (k1 x^2 + k2 y^2) / 2 + (b0 x^3 + 3 b1 x^2 y + 3 b2 x y^2 + b3 y^3) / 6
//       + (c0 x^4 + 4 c1 x^3 y + 6 c2 x^2 y^2 + 4 c3 x y^3 + c4 y^4) / 24,
// and the foot is the point of the jet nearest q (a few Gauss-Newton steps from the point above q). The
// normal is the jet's there, oriented like the nearest sample's normal. No surface is returned when q is
// farther than the graph's radius h from every sample.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_JET_PROJECTION_H
#define DIRFIELD_JET_PROJECTION_H

#include <dirfield/Neighborhood_graph.h>
#include <dirfield/Surface_projection.h>
#include <dirfield/errors.h>
#include <dirfield/internal/search/Sample_search.h>
#include <dirfield/internal/fitting/jet_fit.h>
#include <dirfield/parameters.h>

#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace dirfield {

/// Projection onto a point-set surface (a model of SurfaceProjection) through a jet, CGAL's
/// `Monge_via_jet_fitting`, fitted to the samples nearest the query point.
class Jet_projection {
 public:
  using Point = dirfield::Point;    ///< the library's 3D point type
  using Vector = dirfield::Vector;  ///< the library's 3D vector type

  /// A projection onto the surface of the samples of `graph`.
  ///
  /// \tparam NamedParameters a sequence of named parameters
  /// \param graph the samples; it must outlive the projection
  /// \param normals one per graph vertex, in graph order (for instance `field.normals()`): they orient the
  ///   jets' normals; they must outlive the projection
  /// \param np an optional sequence of named parameters among the ones listed below
  ///
  /// \cgalNamedParamsBegin
  ///   \cgalParamNBegin{degree_fitting}
  ///     \cgalParamDescription{the jet's degree}
  ///     \cgalParamType{`int`: 2, 3 or 4}
  ///     \cgalParamDefault{2}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{neighbor_count}
  ///     \cgalParamDescription{the number of samples nearest the query point each jet is fitted to}
  ///     \cgalParamType{`unsigned int`, at least the degree's (d + 1)(d + 2) / 2 coefficients}
  ///     \cgalParamDefault{40}
  ///   \cgalParamNEnd
  /// \cgalNamedParamsEnd
  ///
  /// \throws Invalid_input if `degree_fitting` is not 2, 3 or 4, `neighbor_count` or the graph's number of
  ///   vertices is below the jet's number of coefficients, or `normals` is not one per vertex
  template <class NamedParameters = parameters::Default_named_parameters>
  Jet_projection(const Neighborhood_graph& graph, const Vector_array& normals,
                 const NamedParameters& np = parameters::default_values())
      : samples_(graph, normals, "Jet_projection") {
    degree_ = unsigned(parameters::value_or(np, CGAL::internal_np::degree_fitting, 2));
    if (degree_ < 2 || degree_ > 4) throw Invalid_input("Jet_projection: degree_fitting must be 2, 3 or 4");
    const unsigned needed = (degree_ + 1) * (degree_ + 2) / 2;
    k_ = unsigned(parameters::value_or(np, internal_np::neighbor_count, 40u));
    if (k_ < needed) throw Invalid_input("Jet_projection: neighbor_count must be at least " + std::to_string(needed));
    if (graph.number_of_vertices() < needed) throw Invalid_input("Jet_projection: too few points for the jet");
  }

  /// Projects a point onto the surface.
  /// \param q the point
  /// \returns the point of the jet nearest `q` and the jet's unit normal there, oriented like the nearest
  ///   sample's normal; nothing when `q` is farther than the graph's radius from every sample (or is not
  ///   finite, or the fit fails)
  std::optional<Surface_point> operator()(const Point& q) const {
    if (!std::isfinite(q.x()) || !std::isfinite(q.y()) || !std::isfinite(q.z())) return std::nullopt;
    std::vector<std::pair<std::uint32_t, double>> near;
    samples_.tree.nearest(q, k_, near);
    if (near.empty() || near.front().second > samples_.graph->radius() * samples_.graph->radius()) return std::nullopt;
    std::vector<Point> patch;
    for (const auto& [i, d2] : near) patch.push_back(samples_.point(i));
    std::optional<internal::Monge_form> fitted = internal::fit_jet(patch, degree_, degree_);
    if (!fitted) return std::nullopt;
    internal::Monge_form& form = *fitted;
    form.comply_wrt_given_normal(samples_.normal(near.front().first));
    const Point o = form.origin();
    const Vector d1 = form.maximal_principal_direction(), d2 = form.minimal_principal_direction(),
                 n = form.normal_direction();
    std::array<double, 11> c{};  // k1 k2 | b0..b3 | c0..c4, zero beyond the degree
    const auto& coefficients = form.coefficients();
    for (std::size_t i = 0; i != std::min(c.size(), coefficients.size()); ++i) c[i] = coefficients[i];

    // The jet z(x, y) and its gradient.
    const auto jet = [&](double x, double y, double& zx, double& zy) {
      zx = c[0] * x + (c[2] * x * x + 2 * c[3] * x * y + c[4] * y * y) / 2 +
           (c[6] * x * x * x + 3 * c[7] * x * x * y + 3 * c[8] * x * y * y + c[9] * y * y * y) / 6;
      zy = c[1] * y + (c[3] * x * x + 2 * c[4] * x * y + c[5] * y * y) / 2 +
           (c[7] * x * x * x + 3 * c[8] * x * x * y + 3 * c[9] * x * y * y + c[10] * y * y * y) / 6;
      return (c[0] * x * x + c[1] * y * y) / 2 +
             (c[2] * x * x * x + 3 * c[3] * x * x * y + 3 * c[4] * x * y * y + c[5] * y * y * y) / 6 +
             (c[6] * x * x * x * x + 4 * c[7] * x * x * x * y + 6 * c[8] * x * x * y * y + 4 * c[9] * x * y * y * y +
              c[10] * y * y * y * y) / 24;
    };
    const Vector r0 = q - o;
    double x = r0 * d1, y = r0 * d2, zx = 0, zy = 0, z = jet(x, y, zx, zy);
    for (int step = 0; step != 8; ++step) {  // Gauss-Newton toward the nearest point of the jet
      const Vector sx = d1 + n * zx, sy = d2 + n * zy;
      const Vector r = q - (o + d1 * x + d2 * y + n * z);
      const double a = sx * sx, b = sx * sy, d = sy * sy, det = a * d - b * b;
      if (!(det > 1e-12)) break;
      const double dx = (d * (r * sx) - b * (r * sy)) / det, dy = (a * (r * sy) - b * (r * sx)) / det;
      x += dx, y += dy;
      z = jet(x, y, zx, zy);
      if (std::abs(dx) + std::abs(dy) < 1e-12 * samples_.graph->radius()) break;
    }
    const Vector normal = n - d1 * zx - d2 * zy;
    const Point foot = o + d1 * x + d2 * y + n * z;
    if (!std::isfinite(foot.x()) || !std::isfinite(foot.y()) || !std::isfinite(foot.z())) return std::nullopt;
    return Surface_point{foot, normal / std::sqrt(normal.squared_length())};
  }

 private:
  internal::Sample_search samples_;
  unsigned degree_ = 2, k_ = 40;
};

}  // namespace dirfield

#endif  // DIRFIELD_JET_PROJECTION_H
