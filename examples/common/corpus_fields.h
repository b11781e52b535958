// Source and sink placements on a corpus mesh, and a field's singularities counted on the mesh's own
// triangles: what the corpus benchmark and the tests judge guided fields by, independently of the library's
// singularity finder.
//
// `draw_placements` draws pairs of far-apart vertices with a fixed seed: a first vertex uniformly, the
// second uniformly among the vertices whose distance along the mesh's edges from the first is at least
// three quarters of the largest; each disc's radius uniform in [2%, 3%] of the bounding box's diagonal.
// `longest_axis_placement` puts them at the two ends of the principal axis of the vertices.
//
// `mesh_singularities` interpolates a vector field given at the vertices linearly over each triangle and
// counts the triangles around which it turns (its angle in the triangle's plane changes by a whole turn
// along the three edges), leaving out triangles near a discontinuity and triangles with a zero vector.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PROGRAMS_CORPUS_FIELDS_H
#define DIRFIELD_PROGRAMS_CORPUS_FIELDS_H

#include "corpus.h"

#include <dirfield/Discontinuity.h>

#include <Eigen/Eigenvalues>

#include <functional>
#include <queue>

namespace dirfield_programs {

/// A source at `source` and a sink at `sink` (vertex indices), with their radius.
struct Placement {
  std::uint32_t source = 0, sink = 0;
  double radius = 0;

  std::vector<dirfield::Discontinuity> discontinuities(const Corpus_mesh& mesh) const {
    const auto at = [&](std::uint32_t v) {
      const auto& p = mesh.vertices[v];
      return dirfield::internal::Point(p.x(), p.y(), p.z());
    };
    return {dirfield::Discontinuity::source(at(source), radius), dirfield::Discontinuity::sink(at(sink), radius)};
  }
};

/// The lengths of the shortest paths along the mesh's edges from vertex `from` to every vertex.
inline std::vector<double> edge_distances(const Corpus_mesh& mesh, std::uint32_t from) {
  std::vector<std::vector<std::uint32_t>> adjacent(mesh.vertices.size());
  for (const auto& f : mesh.triangles)
    for (int k = 0; k != 3; ++k) adjacent[f[k]].push_back(f[(k + 1) % 3]);  // each edge both ways: closed mesh
  std::vector<double> distance(mesh.vertices.size(), std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  distance[from] = 0;
  queue.emplace(0., from);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    for (const auto w : adjacent[v]) {
      const double next = d + std::sqrt(CGAL::squared_distance(mesh.vertices[v], mesh.vertices[w]));
      if (next < distance[w]) queue.emplace(distance[w] = next, w);
    }
  }
  return distance;
}

/// `count` placements drawn with `seed` (see above).
inline std::vector<Placement> draw_placements(const Corpus_mesh& mesh, std::size_t count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::uint32_t> vertex(0, std::uint32_t(mesh.vertices.size() - 1));
  std::uniform_real_distribution<double> radius(0.02, 0.03);
  std::vector<Placement> placements;
  while (placements.size() != count) {
    Placement p;
    p.source = vertex(rng);
    const std::vector<double> distance = edge_distances(mesh, p.source);
    double farthest = 0;
    for (double d : distance)
      if (std::isfinite(d)) farthest = std::max(farthest, d);
    std::vector<std::uint32_t> far;
    for (std::uint32_t v = 0; v != distance.size(); ++v)
      if (std::isfinite(distance[v]) && distance[v] >= 0.75 * farthest) far.push_back(v);
    p.sink = far[std::uniform_int_distribution<std::size_t>(0, far.size() - 1)(rng)];
    p.radius = radius(rng) * mesh.diagonal;
    placements.push_back(p);
  }
  return placements;
}

/// The source and the sink at the two ends of the vertices' principal axis, radius 2.5% of the diagonal.
inline Placement longest_axis_placement(const Corpus_mesh& mesh) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  const auto at = [&](std::size_t v) {
    const auto& p = mesh.vertices[v];
    return Eigen::Vector3d(p.x(), p.y(), p.z());
  };
  for (std::size_t v = 0; v != mesh.vertices.size(); ++v) mean += at(v);
  mean /= double(mesh.vertices.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t v = 0; v != mesh.vertices.size(); ++v) covariance += (at(v) - mean) * (at(v) - mean).transpose();
  const Eigen::Vector3d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvectors().col(2);
  Placement p;
  for (std::uint32_t v = 0; v != mesh.vertices.size(); ++v) {
    if (axis.dot(at(v)) < axis.dot(at(p.source))) p.source = v;
    if (axis.dot(at(v)) > axis.dot(at(p.sink))) p.sink = v;
  }
  p.radius = 0.025 * mesh.diagonal;
  return p;
}

/// Whether vertex v of `mesh` lies within `margin` of a discontinuity's disc.
inline bool near_discontinuity(const Corpus_mesh& mesh, std::uint32_t v,
                               const std::vector<dirfield::Discontinuity>& discontinuities, double margin) {
  const auto& p = mesh.vertices[v];
  for (const auto& d : discontinuities) {
    const double reach = d.radius + margin;
    if (CGAL::squared_distance(dirfield::internal::Point(p.x(), p.y(), p.z()), d.center) <= reach * reach) return true;
  }
  return false;
}

/// The triangles of `mesh` around which the vector field `direction` (per vertex, tangent) turns, none of
/// whose corners lies within `margin` of a discontinuity's disc.
template <class VectorArray>
std::size_t mesh_singularities(const Corpus_mesh& mesh, const VectorArray& direction,
                               const std::vector<dirfield::Discontinuity>& discontinuities, double margin) {
  const auto near_disc = [&](std::uint32_t v) { return near_discontinuity(mesh, v, discontinuities, margin); };
  const auto wrap = [](double a) { return a - 2 * M_PI * std::round(a / (2 * M_PI)); };
  std::size_t count = 0;
  for (std::size_t t = 0; t != mesh.triangles.size(); ++t) {
    const auto& f = mesh.triangles[t];
    if (near_disc(f[0]) || near_disc(f[1]) || near_disc(f[2])) continue;
    const Corpus_mesh::Vector normal = mesh.triangle_normal(t);
    if (!(normal.squared_length() > 0)) continue;
    Corpus_mesh::Vector e1 = mesh.vertices[f[1]] - mesh.vertices[f[0]];
    e1 = e1 / std::sqrt(e1.squared_length());
    const Corpus_mesh::Vector e2 = CGAL::cross_product(normal, e1) / std::sqrt(normal.squared_length());
    double angle[3];
    bool zero = false;
    for (int k = 0; k != 3; ++k) {
      const auto& d = direction[f[k]];
      const double x = d.x() * e1.x() + d.y() * e1.y() + d.z() * e1.z();
      const double y = d.x() * e2.x() + d.y() * e2.y() + d.z() * e2.z();
      zero |= !(x * x + y * y > 0);
      angle[k] = std::atan2(y, x);
    }
    if (zero) continue;
    const double turn = wrap(angle[1] - angle[0]) + wrap(angle[2] - angle[1]) + wrap(angle[0] - angle[2]);
    count += std::abs(turn) > M_PI;
  }
  return count;
}

/// A coordinate per mesh vertex in double-double: value + low part.
struct Split_values {
  std::vector<double> value, low;
  double difference(std::uint32_t from, std::uint32_t to) const { return (value[to] - value[from]) + (low[to] - low[from]); }
};

/// How the mesh's triangles fare under polar coordinates (t, theta): turned over (their image, with theta's
/// differences taken across the cut the short way, is clockwise where the mesh winds counter-clockwise about
/// the outward normal), of zero area (the coordinates do not tell their corners apart), and judged (no corner
/// within `margin` of a discontinuity's disc).
struct Coordinate_flips {
  std::size_t flipped = 0, degenerate = 0, judged = 0;
};

inline Coordinate_flips coordinate_flips(const Corpus_mesh& mesh, const Split_values& t, const Split_values& theta,
                                         const std::vector<dirfield::Discontinuity>& discontinuities, double margin) {
  const auto wrap = [](double a) { return a - 2 * M_PI * std::round(a / (2 * M_PI)); };
  Coordinate_flips out;
  for (const auto& f : mesh.triangles) {
    if (near_discontinuity(mesh, f[0], discontinuities, margin) || near_discontinuity(mesh, f[1], discontinuities, margin) ||
        near_discontinuity(mesh, f[2], discontinuities, margin))
      continue;
    ++out.judged;
    const double t1 = t.difference(f[0], f[1]), t2 = t.difference(f[0], f[2]);
    const double a1 = wrap(theta.difference(f[0], f[1])), a2 = wrap(theta.difference(f[0], f[2]));
    const double area = t1 * a2 - t2 * a1;
    out.flipped += area < 0;
    out.degenerate += area == 0;
  }
  return out;
}

}  // namespace dirfield_programs

#endif  // DIRFIELD_PROGRAMS_CORPUS_FIELDS_H
