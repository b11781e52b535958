// dirfield: Levin's moving-least-squares projection onto a point-set surface (a model of SurfaceProjection,
// see Surface_projection.h), as in Alexa, Behr, Cohen-Or, Fleishman, Levin, Silva, "Point Set Surfaces" (2001).
//
//   dirfield::MLS_projection project(graph, field.normals(), np);
//   std::optional<dirfield::Surface_point> s = project(q);
//
// 1. The local reference plane H = {x : n . x = n . q + t}: the minimum over n and t of
//    sum_i (n . (p_i - q) - t)^2 theta(|p_i - (q + t n)|), theta(d) = exp(-d^2 / sigma^2). With the weights
//    fixed the minimum is the plane through the weighted centroid normal to the weighted covariance's least
//    eigenvector; the weights are then recomputed at the new q + t n, until t settles (as Alexa et al. do).
// 2. A weighted least-squares bivariate polynomial g of degree `degree_fitting` (default 2) over H, around
//    its origin q + t n, with the same weights.
// 3. The foot is q + (t + g(0, 0)) n and the normal is that of the graph of g there.
// The samples used are those within `neighbor_radius` (default: the graph's radius h) of q, or, where fewer
// than 10 are (sparse parts of a scan), the 10 nearest; sigma is half of the support's radius. No sample
// within the radius: no surface (nothing returned); fewer samples than the polynomial needs: the degree
// drops. Normals are oriented like the cloud's nearby normals.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_MLS_PROJECTION_H
#define DIRFIELD_MLS_PROJECTION_H

#include <dirfield/Neighborhood_graph.h>
#include <dirfield/Surface_projection.h>
#include <dirfield/errors.h>
#include <dirfield/internal/search/Sample_search.h>
#include <dirfield/internal/fitting/tangent.h>
#include <dirfield/parameters.h>

#include <Eigen/Dense>

#include <cmath>
#include <optional>
#include <vector>

namespace dirfield {
namespace internal {

/// The weighted least-squares polynomial of degree 0 to 4 z = g(x, y) through samples (x, y, z): its value
/// and gradient at (0, 0). The degree drops while the samples are too few or too flat for it.
class Height_fit {
 public:
  explicit Height_fit(int degree) : degree_(degree) {}
  void clear() { samples_.clear(); }
  void add(double weight, double x, double y, double z) { samples_.push_back({weight, x, y, z}); }

  /// The fitted height g(0, 0) and gradient (g_x, g_y) at the origin; false if nothing could be fitted.
  bool solve(double& height, double& gx, double& gy) const {
    for (int degree = degree_; degree >= 0; --degree) {
      const int terms = (degree + 1) * (degree + 2) / 2;
      if (int(samples_.size()) < terms) continue;
      Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(terms, terms);
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(terms);
      Eigen::VectorXd row(terms);
      double scale = 0;  // monomials are taken in units of the samples' spread, for conditioning
      for (const auto& s : samples_) scale = std::max(scale, std::max(std::abs(s.x), std::abs(s.y)));
      if (!(scale > 0)) scale = 1;
      for (const auto& s : samples_) {
        int k = 0;
        for (int d = 0; d <= degree; ++d)
          for (int i = 0; i <= d; ++i) row[k++] = std::pow(s.x / scale, d - i) * std::pow(s.y / scale, i);
        normal.noalias() += s.weight * row * row.transpose();
        rhs += s.weight * s.z * row;
      }
      const Eigen::LDLT<Eigen::MatrixXd> solver(normal);
      if (solver.info() != Eigen::Success || !(solver.rcond() > 1e-10)) continue;
      const Eigen::VectorXd c = solver.solve(rhs);
      if (!c.allFinite()) continue;
      height = c[0];
      gx = degree >= 1 ? c[1] / scale : 0;  // terms in order 1, x, y, x^2, xy, y^2, ...
      gy = degree >= 1 ? c[2] / scale : 0;
      return true;
    }
    return false;
  }

 private:
  struct Sample {
    double weight, x, y, z;
  };
  int degree_;
  std::vector<Sample> samples_;
};

}  // namespace internal

/// Levin's moving-least-squares projection onto a point-set surface (a model of SurfaceProjection), as in
/// Alexa et al., "Point Set Surfaces" (2001): a local reference plane, then a polynomial height over it.
class MLS_projection {
 public:
  /// Where fewer samples lie within the radius, the support grows to this many nearest ones.
  static constexpr unsigned minimum_samples = 10;

  using Point = dirfield::Point;    ///< the library's 3D point type
  using Vector = dirfield::Vector;  ///< the library's 3D vector type

  /// A projection onto the surface of the samples of `graph`.
  ///
  /// \tparam NamedParameters a sequence of named parameters
  /// \param graph the samples; it must outlive the projection
  /// \param normals one per graph vertex, in graph order (for instance `field.normals()`): they orient the
  ///   result's normals; they must outlive the projection
  /// \param np an optional sequence of named parameters among the ones listed below
  ///
  /// \cgalNamedParamsBegin
  ///   \cgalParamNBegin{neighbor_radius}
  ///     \cgalParamDescription{the radius of the support: the samples within it of the query point are fitted
  ///       (where fewer than `minimum_samples` are, the `minimum_samples` nearest, if the nearest lies within
  ///       it), with Gaussian weights of half the support's radius}
  ///     \cgalParamType{`double`, positive and finite}
  ///     \cgalParamDefault{`graph.radius()`}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{degree_fitting}
  ///     \cgalParamDescription{the degree of the polynomial height over the reference plane; it drops where
  ///       the samples are too few or too flat for it}
  ///     \cgalParamType{`int`, 1 to 4}
  ///     \cgalParamDefault{2}
  ///   \cgalParamNEnd
  /// \cgalNamedParamsEnd
  ///
  /// \throws Invalid_input if the radius is not positive and finite, `degree_fitting` is outside 1 to 4, or
  ///   `normals` is not one per vertex
  template <class NamedParameters = parameters::Default_named_parameters>
  MLS_projection(const Neighborhood_graph& graph, const Vector_array& normals,
                 const NamedParameters& np = parameters::default_values())
      : samples_(graph, normals, "MLS_projection") {
    radius_ = parameters::value_or(np, CGAL::internal_np::neighbor_radius, graph.radius());
    degree_ = int(parameters::value_or(np, CGAL::internal_np::degree_fitting, 2));
    if (!(radius_ > 0) || !std::isfinite(radius_)) throw Invalid_input("MLS_projection: the radius must be positive");
    if (degree_ < 1 || degree_ > 4) throw Invalid_input("MLS_projection: degree_fitting must be 1 to 4");
  }

  /// \returns the radius of the support (`neighbor_radius`, by default the graph's radius h)
  double radius() const { return radius_; }

  /// Projects a point onto the surface.
  /// \param q the point
  /// \returns the foot of `q` on the surface and the unit normal there, oriented like the support's
  ///   normals; nothing when no surface is near `q` (fewer than 3 samples in the support, `q` not finite,
  ///   or the fit fails)
  std::optional<Surface_point> operator()(const Point& q) const {
    if (!std::isfinite(q.x()) || !std::isfinite(q.y()) || !std::isfinite(q.z())) return std::nullopt;
    std::vector<std::uint32_t> near;
    const double support = samples_.gather(q, radius_, minimum_samples, near);
    if (near.size() < 3) return std::nullopt;
    Vector orientation(0, 0, 0);
    for (const auto i : near) orientation = orientation + samples_.normal(i);
    const double sigma2 = support * support / 4;
    const auto theta = [&](const Point& p, const Point& center) { return std::exp(-CGAL::squared_distance(p, center) / sigma2); };

    // 1. The reference plane, by alternating the weights and the weighted fit.
    Vector n(0, 0, 0);
    double t = 0;
    for (int iteration = 0; iteration != 30; ++iteration) {
      const Point center = q + n * t;
      double w = 0, cx = 0, cy = 0, cz = 0;
      for (const auto i : near) {
        const double wi = theta(samples_.point(i), center);
        const Point& p = samples_.point(i);
        w += wi, cx += wi * p.x(), cy += wi * p.y(), cz += wi * p.z();
      }
      if (!(w > 1e-300)) return std::nullopt;
      const Point centroid(cx / w, cy / w, cz / w);
      Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
      for (const auto i : near) {
        const Vector d = samples_.point(i) - centroid;
        const Eigen::Vector3d e(d.x(), d.y(), d.z());
        covariance.noalias() += theta(samples_.point(i), center) * e * e.transpose();
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
      const Eigen::Vector3d least = eigen.eigenvectors().col(0);
      Vector next(least.x(), least.y(), least.z());
      if (next * orientation < 0) next = -next;
      const double next_t = next * (centroid - q);
      const bool settled = iteration > 0 && std::abs(next_t - t) < 1e-9 * support && next * n > 1 - 1e-12;
      n = next;
      t = next_t;
      if (settled) break;
    }

    // 2. The polynomial over the plane, around its origin.
    const Point origin = q + n * t;
    const internal::Frame frame(n);
    internal::Height_fit fit(degree_);
    for (const auto i : near) {
      const Vector d = samples_.point(i) - origin;
      fit.add(theta(samples_.point(i), origin), d * frame.e1, d * frame.e2, d * n);
    }
    double height, gx, gy;
    if (!fit.solve(height, gx, gy)) return std::nullopt;
    const Vector normal = n - frame.e1 * gx - frame.e2 * gy;
    return Surface_point{origin + n * height, normal / std::sqrt(normal.squared_length())};
  }

 private:
  internal::Sample_search samples_;
  double radius_ = 0;
  int degree_ = 2;
};

}  // namespace dirfield

#endif  // DIRFIELD_MLS_PROJECTION_H
