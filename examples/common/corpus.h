// The closed meshes of a data folder, as point clouds with known outward normals: what the corpus benchmark
// and the tests measure orientation (and later fields and maps) on.
//
// A file counts when it is a closed, manifold, consistently wound triangle mesh that uses every vertex it
// lists: each directed edge appears once and its reverse once, and each vertex's triangles form one fan.
// Every closed component is turned outward (its signed volume made positive); the truth at a vertex is
// its area-weighted outward normal. `resample` draws area-uniform points on the triangles, each with the
// interpolated outward normal of its triangle's vertices (as Phong shading interpolates), moved along that
// normal by Gaussian noise. (A coarse mesh's own triangles may face away from their vertices' normals:
// the triangle's normal is no truth for a smooth estimate.)
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PROGRAMS_CORPUS_H
#define DIRFIELD_PROGRAMS_CORPUS_H

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace dirfield_programs {

struct Corpus_mesh {
  using Kernel = CGAL::Simple_cartesian<double>;
  using Point = Kernel::Point_3;
  using Vector = Kernel::Vector_3;
  using Triangle = std::array<std::uint32_t, 3>;

  std::string name;                     ///< the file's name
  std::vector<Point> vertices;
  std::vector<Triangle> triangles;      ///< wound counter-clockwise seen from outside
  std::vector<Vector> outward_normals;  ///< per vertex, area-weighted, unit
  std::size_t components = 0;
  long genus = 0;                       ///< summed over the components
  double diagonal = 0;                  ///< of the bounding box

  Vector triangle_normal(std::size_t t) const {  // twice the area, outward
    const auto& f = triangles[t];
    return CGAL::cross_product(vertices[f[1]] - vertices[f[0]], vertices[f[2]] - vertices[f[0]]);
  }
};

namespace corpus_detail {

inline std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) { return (std::uint64_t(a) << 32) | b; }

struct Union_find {
  std::vector<std::uint32_t> parent;
  explicit Union_find(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

/// Whether every directed edge appears once with its reverse, and every vertex's triangles make one fan.
inline bool closed_and_manifold(std::size_t vertices, const std::vector<Corpus_mesh::Triangle>& triangles) {
  std::unordered_map<std::uint64_t, std::uint32_t> next;  // directed edge (a, b) -> the triangle's third vertex
  next.reserve(3 * triangles.size());
  for (const auto& f : triangles)
    for (int k = 0; k != 3; ++k)
      if (!next.emplace(edge_key(f[k], f[(k + 1) % 3]), f[(k + 2) % 3]).second) return false;
  for (const auto& entry : next)
    if (!next.count(edge_key(std::uint32_t(entry.first), std::uint32_t(entry.first >> 32)))) return false;
  // Around vertex a, the triangle (a, b, c) leads to the triangle (a, c, d): one cycle must visit them all.
  std::vector<std::uint32_t> degree(vertices, 0), first(vertices, UINT32_MAX);
  for (const auto& f : triangles)
    for (int k = 0; k != 3; ++k) {
      ++degree[f[k]];
      first[f[k]] = f[(k + 1) % 3];
    }
  for (std::uint32_t a = 0; a != vertices; ++a) {
    std::uint32_t b = first[a], steps = 0;
    do {
      b = next.at(edge_key(a, b));
      ++steps;
    } while (b != first[a] && steps <= degree[a]);
    if (steps != degree[a]) return false;
  }
  return true;
}

}  // namespace corpus_detail

/// The mesh in `file` if it is a closed, manifold, consistently wound triangle mesh using all its vertices,
/// with at least `min_vertices` of them; otherwise nothing, and `why` says what it is not.
inline std::optional<Corpus_mesh> read_closed_mesh(const std::string& file, std::size_t min_vertices,
                                                   std::string* why = nullptr) {
  auto refuse = [&](const char* reason) {
    if (why) *why = reason;
    return std::nullopt;
  };
  Corpus_mesh mesh;
  mesh.name = std::filesystem::path(file).filename().string();
  std::vector<std::vector<std::size_t>> polygons;
  if (!CGAL::IO::read_polygon_soup(file, mesh.vertices, polygons, CGAL::parameters::verbose(false)))
    return refuse("unreadable");
  if (mesh.vertices.size() < min_vertices) return refuse("too few vertices");
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const auto& polygon : polygons) {
    if (polygon.size() != 3) return refuse("not a triangle mesh");
    const Corpus_mesh::Triangle f{std::uint32_t(polygon[0]), std::uint32_t(polygon[1]), std::uint32_t(polygon[2])};
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) return refuse("a degenerate triangle");
    for (auto v : f) used[v] = 1;
    mesh.triangles.push_back(f);
  }
  if (std::find(used.begin(), used.end(), 0) != used.end()) return refuse("an unused vertex");
  if (!corpus_detail::closed_and_manifold(mesh.vertices.size(), mesh.triangles))
    return refuse("not closed, manifold and consistently wound");

  const std::size_t n = mesh.vertices.size();
  corpus_detail::Union_find components(n);
  for (const auto& f : mesh.triangles) {
    components.unite(f[0], f[1]);
    components.unite(f[1], f[2]);
  }
  std::unordered_map<std::uint32_t, double> volume;  // six times the signed volume, per component
  for (std::size_t t = 0; t != mesh.triangles.size(); ++t) {
    const auto& f = mesh.triangles[t];
    volume[components.find(f[0])] += (mesh.vertices[f[0]] - CGAL::ORIGIN) * mesh.triangle_normal(t);
  }
  for (auto& f : mesh.triangles)
    if (volume[components.find(f[0])] < 0) std::swap(f[1], f[2]);
  mesh.components = volume.size();
  const long euler = long(n) - long(3 * mesh.triangles.size() / 2) + long(mesh.triangles.size());
  mesh.genus = long(mesh.components) - euler / 2;

  mesh.outward_normals.assign(n, Corpus_mesh::Vector(0, 0, 0));
  for (std::size_t t = 0; t != mesh.triangles.size(); ++t)
    for (auto v : mesh.triangles[t]) mesh.outward_normals[v] = mesh.outward_normals[v] + mesh.triangle_normal(t);
  for (auto& normal : mesh.outward_normals) {
    const double length = std::sqrt(normal.squared_length());
    if (length > 0) normal = normal / length;
  }
  const auto box = CGAL::bbox_3(mesh.vertices.begin(), mesh.vertices.end());
  mesh.diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                            CGAL::square(box.zmax() - box.zmin()));
  return mesh;
}

/// The mesh files (OFF, PLY, OBJ, STL) anywhere under `folder` that `read_closed_mesh` accepts, sorted by name.
inline std::vector<std::string> find_closed_meshes(const std::string& folder, std::size_t min_vertices) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    std::string extension = entry.path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
    if (entry.is_regular_file() && (extension == ".off" || extension == ".ply" || extension == ".obj" ||
                                    extension == ".stl"))
      files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<std::string> closed;
  for (const auto& file : files)
    if (read_closed_mesh(file, min_vertices)) closed.push_back(file);
  return closed;
}

/// Points drawn uniformly by area on a mesh's triangles, each with the interpolated outward unit normal
/// of its triangle's vertices, moved along it by Gaussian noise of standard deviation `noise` (a length).
struct Surface_samples {
  std::vector<Corpus_mesh::Point> points;
  std::vector<Corpus_mesh::Vector> normals;
};

inline Surface_samples resample(const Corpus_mesh& mesh, std::size_t count, double noise, unsigned seed) {
  std::vector<double> cumulative(mesh.triangles.size());
  double total = 0;
  for (std::size_t t = 0; t != mesh.triangles.size(); ++t)
    cumulative[t] = total += std::sqrt(mesh.triangle_normal(t).squared_length());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::normal_distribution<double> gauss(0, noise);
  Surface_samples out;
  for (std::size_t i = 0; i != count; ++i) {
    const std::size_t t = std::min<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), uniform(rng) * total) - cumulative.begin(),
        mesh.triangles.size() - 1);
    const auto& f = mesh.triangles[t];
    double a = uniform(rng), b = uniform(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const auto& p = mesh.vertices;
    const auto& n = mesh.outward_normals;
    Corpus_mesh::Vector normal = (1 - a - b) * n[f[0]] + a * n[f[1]] + b * n[f[2]];
    if (!(normal.squared_length() > 0)) normal = mesh.triangle_normal(t);  // opposite vertex normals
    normal = normal / std::sqrt(normal.squared_length());
    out.points.push_back(p[f[0]] + a * (p[f[1]] - p[f[0]]) + b * (p[f[2]] - p[f[0]]) + gauss(rng) * normal);
    out.normals.push_back(normal);
  }
  return out;
}

}  // namespace dirfield_programs

#endif  // DIRFIELD_PROGRAMS_CORPUS_H
