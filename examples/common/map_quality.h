// How good a map onto the unit sphere is, measured with the first surface's own triangles (for evaluation
// only: the map never sees them): flipped triangles against the outward orientation, and the images'
// signed and unsigned spherical areas over 4 pi (1 and 1 when they cover the sphere once), and how ragged
// the coordinates that carry it are. Used by the tests, the bunny_to_sphere example and the benchmarks.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PROGRAMS_MAP_QUALITY_H
#define DIRFIELD_PROGRAMS_MAP_QUALITY_H

#include <dirfield/Discontinuity.h>
#include <dirfield/Surface_map.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace dirfield_programs {

struct Sphere_cover {
  std::size_t triangles = 0, counted = 0;  ///< all, and those with three mapped corners
  std::size_t flipped = 0, flipped_outside = 0;  ///< flipped, and of those with no corner in a discontinuity
  double signed_area = 0, unsigned_area = 0;     ///< over 4 pi
};

/// `vertices[i]` is the point whose image is `m.image[i]`; `faces` index them.
template <class Point>
Sphere_cover sphere_cover(const std::vector<Point>& vertices, const std::vector<std::vector<std::size_t>>& faces,
                          const dirfield::Mapped_points& m, const std::vector<dirfield::Discontinuity>& discontinuities) {
  Sphere_cover c;
  c.triangles = faces.size();
  const auto unit = [&](std::size_t i) {
    const auto q = m.image[i] - CGAL::ORIGIN;
    return q / std::sqrt(q.squared_length());
  };
  const auto inside = [&](std::size_t i) {
    const auto p = dirfield::internal::to_work_point(vertices[i]);
    for (const auto& d : discontinuities)
      if (CGAL::squared_distance(p, d.center) <= d.radius * d.radius) return true;
    return false;
  };
  for (const auto& f : faces) {
    if (f.size() != 3 || !m.mapped[f[0]] || !m.mapped[f[1]] || !m.mapped[f[2]]) continue;
    ++c.counted;
    const auto x = unit(f[0]), y = unit(f[1]), z = unit(f[2]);
    const double det = x * CGAL::cross_product(y, z);
    const double area = 2 * std::atan2(det, 1 + x * y + y * z + z * x);  // signed spherical excess
    c.signed_area += area / (4 * M_PI);
    c.unsigned_area += std::abs(area) / (4 * M_PI);
    if (det < 0) {
      ++c.flipped;
      c.flipped_outside += !inside(f[0]) && !inside(f[1]) && !inside(f[2]);
    }
  }
  return c;
}

/// The share of the points that a round trip (m, then `back` from m's images) brings within `tolerance`.
template <class Point>
double round_trip_share(const std::vector<Point>& points, const dirfield::Mapped_points& m,
                        const dirfield::Mapped_points& back, double tolerance) {
  std::size_t close = 0;
  for (std::size_t i = 0; i != points.size(); ++i)
    close += m.mapped[i] && back.mapped[i] &&
             CGAL::squared_distance(back.image[i], dirfield::internal::to_work_point(points[i])) <= tolerance * tolerance;
  return points.empty() ? 0. : double(close) / double(points.size());
}

/// How ragged a function f is on a triangle mesh (`faces` over `vertices` corners): the 99th percentile over
/// the vertices of |the umbrella Laplacian of f| (the mean of f_j - f_i over the edges ij) over the median of
/// |f_j - f_i| along the edges. A smooth function scores about the same as the coordinate functions x, y, z
/// whatever its scale; coordinates whose neighbors disagree by independent errors (each traced along its
/// own path) score higher. `value(i)` is f at vertex i; with `period` > 0 differences are taken modulo it, the
/// short way (an angle across its cut). Vertices with `skip(i)` and those next to them are not counted.
template <class Value, class Skip>
double roughness(std::size_t vertices, const std::vector<std::vector<std::size_t>>& faces, const Value& value,
                 double period, const Skip& skip) {
  std::vector<std::vector<std::size_t>> neighbors(vertices);
  for (const auto& f : faces)
    for (std::size_t k = 0; k != f.size(); ++k) {
      const std::size_t a = f[k], b = f[(k + 1) % f.size()];
      neighbors[a].push_back(b);
      neighbors[b].push_back(a);
    }
  const auto difference = [&](std::size_t i, std::size_t j) {
    const double d = value(j) - value(i);
    return period > 0 ? d - period * std::round(d / period) : d;
  };
  std::vector<double> edge, laplacian;
  for (std::size_t i = 0; i != vertices; ++i) {
    auto& list = neighbors[i];
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    if (skip(i) || list.empty()) continue;
    bool counted = true;
    double sum = 0;
    for (const std::size_t j : list) {
      if (skip(j)) {
        counted = false;
        continue;
      }
      sum += difference(i, j);
      if (i < j) edge.push_back(std::abs(difference(i, j)));
    }
    if (counted) laplacian.push_back(std::abs(sum) / double(list.size()));
  }
  if (edge.empty() || laplacian.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto quantile = [](std::vector<double>& v, double q) {
    const auto at = v.begin() + std::ptrdiff_t(q * double(v.size() - 1));
    std::nth_element(v.begin(), at, v.end());
    return *at;
  };
  const double median = quantile(edge, 0.5);
  return median > 0 ? quantile(laplacian, 0.99) / median : std::numeric_limits<double>::infinity();
}

/// The mesh's own harmonic potential between the discontinuities: 0 at the vertices inside a source, 1 inside
/// a sink, harmonic elsewhere for the mesh's cotangent Laplacian (each edge's weight clamped at 0). A smooth
/// function whose gradient varies over the surface as the potential of the point cloud's does, against which
/// `roughness` separates raggedness from that variation. Empty if the system cannot be solved.
template <class Point>
std::vector<double> mesh_harmonic_potential(const std::vector<Point>& vertices, const std::vector<std::vector<std::size_t>>& faces,
                                            const std::vector<dirfield::Discontinuity>& discontinuities) {
  const std::size_t n = vertices.size();
  std::vector<double> fixed(n, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i != n; ++i)
    for (const auto& d : discontinuities)
      if (CGAL::squared_distance(dirfield::internal::to_work_point(vertices[i]), d.center) <= d.radius * d.radius)
        fixed[i] = d.kind == dirfield::Discontinuity::Kind::source ? 0. : 1.;
  // Half the cotangent of each triangle's angle opposite an edge, summed per edge (ordered pair a < b).
  std::vector<Eigen::Triplet<double>> cotangents;
  for (const auto& f : faces)
    for (std::size_t k = 0; f.size() == 3 && k != 3; ++k) {
      const std::size_t a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
      const auto u = dirfield::internal::to_work_point(vertices[a]) - dirfield::internal::to_work_point(vertices[c]);
      const auto v = dirfield::internal::to_work_point(vertices[b]) - dirfield::internal::to_work_point(vertices[c]);
      const double cross = std::sqrt(CGAL::cross_product(u, v).squared_length());
      if (cross > 0) cotangents.emplace_back(Eigen::Index(std::min(a, b)), Eigen::Index(std::max(a, b)), 0.5 * (u * v) / cross);
    }
  Eigen::SparseMatrix<double> weight(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  weight.setFromTriplets(cotangents.begin(), cotangents.end());  // duplicates summed
  std::vector<Eigen::Index> row(n, -1);
  Eigen::Index unknowns = 0;
  for (std::size_t i = 0; i != n; ++i)
    if (std::isnan(fixed[i])) row[i] = unknowns++;
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns);
  const auto couple = [&](std::size_t i, std::size_t j, double w) {
    if (row[i] < 0) return;
    entries.emplace_back(row[i], row[i], w);
    if (row[j] >= 0) entries.emplace_back(row[i], row[j], -w);
    else rhs[row[i]] += w * fixed[j];
  };
  for (Eigen::Index k = 0; k != weight.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(weight, k); it; ++it) {
      const double w = std::max(0., it.value());
      couple(std::size_t(it.row()), std::size_t(it.col()), w);
      couple(std::size_t(it.col()), std::size_t(it.row()), w);
    }
  Eigen::SparseMatrix<double> matrix(unknowns, unknowns);
  matrix.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(matrix);
  if (solver.info() != Eigen::Success) return {};
  const Eigen::VectorXd x = solver.solve(rhs);
  std::vector<double> potential(n);
  for (std::size_t i = 0; i != n; ++i) potential[i] = row[i] >= 0 ? x[row[i]] : fixed[i];
  return potential;
}

/// The largest `roughness` of the coordinate functions x, y and z of `points` on the same mesh and vertices:
/// the scale a smooth coordinate is measured against.
template <class Point, class Skip>
double coordinate_roughness(const std::vector<Point>& points, const std::vector<std::vector<std::size_t>>& faces,
                            const Skip& skip) {
  double largest = 0;
  for (int axis = 0; axis != 3; ++axis)
    largest = std::max(largest, roughness(points.size(), faces, [&](std::size_t i) { return double(points[i][axis]); }, 0., skip));
  return largest;
}

}  // namespace dirfield_programs

#endif  // DIRFIELD_PROGRAMS_MAP_QUALITY_H
