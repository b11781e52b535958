// dirfield: a map between two surfaces with one source and one sink each, through their harmonic polar
// coordinates (beyond the paper; Surface_map.h is the paper's, through streamline fans).
//
//   dirfield::Harmonic_chart a = dirfield::harmonic_chart(graph_a, field_a, np.discontinuities(ds_a));
//   dirfield::Harmonic_chart b = dirfield::harmonic_chart(graph_b, field_b, np.discontinuities(ds_b));
//   dirfield::Mapped_points m = dirfield::map_points(a, b, points_near_a);
//
// A surface's chart sends every sample to a point of the unit sphere, its canonical point: the height
// z = 1 - 2 t from the area-balanced potential t (area_balanced_potential.h: t is about the share of the area
// below the sample's level, so z is about where Archimedes' area-preserving projection puts that share) and
// the longitude theta, the harmonic angle (harmonic_angle.h). The source goes to the north pole, the sink to
// the south pole. The convex hull of the canonical points is a triangulation of the sphere; lifted back to the
// samples it is a triangulation of the surface, and barycentric interpolation on it makes the chart a
// continuous, piecewise-linear map in both directions. A point of A maps to B by its canonical point on A,
// then the point of B's lifted triangulation with the same canonical point.
//
// Where (t, theta) is one to one on the samples (on a continuous surface of genus 0 with one source and one
// sink, the potential and its conjugate are; benchmark/corpus_fields counts the triangles where the
// point-cloud Laplacian breaks that), the map is a bijection by construction: no streamline is traced, and
// its cost is two sparse solves and two convex hulls. The disc of a source or a sink maps onto the matched
// disc by the same coordinates (inside it the potential continues as the logarithm of the distance).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_HARMONIC_MAP_H
#define DIRFIELD_HARMONIC_MAP_H

#include <dirfield/Neighborhood_graph.h>
#include <dirfield/Surface_map.h>
#include <dirfield/Surface_projection.h>
#include <dirfield/harmonic_polar.h>
#include <dirfield/internal/search/Point_tree.h>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <unordered_map>
#include <vector>

namespace dirfield {

/// One surface's harmonic polar coordinates and the triangulation of its samples they induce (see above).
class Harmonic_chart {
 public:
  using Vertex = Neighborhood_graph::Vertex;  ///< a sample: a vertex of the graph the chart was built on
  using Face = std::array<Vertex, 3>;          ///< a triangle of samples

  /// The chart of the samples of `graph` with the normals of `field` and the given coordinates; it keeps
  /// copies of them all.
  /// \param graph the samples \param field a field on `graph` (its normals are interpolated by `point_at`)
  /// \param t per vertex (graph order): 0 at the source, 1 at the sink, nondecreasing along the potential
  /// \param theta per vertex (graph order): the angle, in [0, 2 pi)
  /// \throws Invalid_input if the sizes differ or a value is not finite
  Harmonic_chart(const Neighborhood_graph& graph, const Direction_field& field, const Large_vector<double>& t,
                 const Large_vector<double>& theta)
      : points_(graph.points()), normals_(field.normals()), t_(t), theta_(theta) {
    const std::size_t n = points_.size();
    if (field.size() != n || t.size() != n || theta.size() != n)
      throw Invalid_input("Harmonic_chart: the graph, the field and the coordinates differ in size");
    canonical_.reserve(n);
    for (std::size_t v = 0; v != n; ++v) {
      if (!std::isfinite(t[v]) || !std::isfinite(theta[v]))
        throw Invalid_input("Harmonic_chart: the coordinates of vertex " + std::to_string(v) + " are not finite");
      canonical_.push_back(canonical_point(t[v], theta[v]));
    }
    triangulate();
    tree_ = std::make_unique<internal::Point_tree>(points_, CGAL::Sequential_tag());
  }

  /// The canonical point of given coordinates.
  /// \param t the height coordinate (clamped to [0, 1]) \param theta the angle
  /// \returns the point of the unit sphere at height z = 1 - 2 t and longitude `theta`
  static Point canonical_point(double t, double theta) {
    const double z = std::clamp(1 - 2 * t, -1., 1.), ring = std::sqrt(std::max(0., 1 - z * z));
    return {ring * std::cos(theta), ring * std::sin(theta), z};
  }

  std::size_t size() const { return points_.size(); }  ///< \returns the number of samples
  /// \param v a sample \pre `v < size()` \returns the canonical point of `v`
  const Point& canonical(Vertex v) const { return canonical_[v]; }
  /// \param v a sample \pre `v < size()` \returns the coordinate t of `v`
  double t(Vertex v) const { return t_[v]; }
  /// \param v a sample \pre `v < size()` \returns the coordinate theta of `v`
  double theta(Vertex v) const { return theta_[v]; }
  /// \returns the triangles of the samples (graph vertices), counter-clockwise about the canonical sphere's
  ///   outward normal: the convex hull of the canonical points, lifted (none if the canonical points do not
  ///   span space)
  const std::vector<Face>& faces() const { return faces_; }

  /// The inverse of `canonical_at`.
  /// \param c a point, projected onto the unit sphere from its center
  /// \returns the point of the lifted triangulation whose canonical point is `c`, with the normal
  ///   interpolated there; nothing if `c` is the center, there are no faces, or the ray through `c` misses
  ///   the hull (a chart whose canonical points do not surround the center)
  std::optional<Surface_point> point_at(const Point& c) const {
    const auto located = locate(c - CGAL::ORIGIN);
    if (!located) return std::nullopt;
    const auto& [face, weight] = *located;
    Vector position(0, 0, 0), normal(0, 0, 0);
    for (int k = 0; k != 3; ++k) {
      position = position + (points_[faces_[face][k]] - CGAL::ORIGIN) * weight[k];
      normal = normal + normals_[faces_[face][k]] * weight[k];
    }
    const double length = std::sqrt(normal.squared_length());
    return Surface_point{CGAL::ORIGIN + position, length > 0 ? normal / length : normal};
  }

  /// A point's canonical point.
  /// \param p a point on (or near) the surface
  /// \returns the canonical point of the point of the lifted triangulation nearest `p`, among the triangles
  ///   around its 12 nearest samples (the canonical point of `p` itself if it is a sample, of its nearest
  ///   sample if none of those triangles has an image; the center if the chart has no samples)
  Point canonical_at(const Point& p) const {
    std::vector<std::pair<std::uint32_t, double>> nearest;
    tree_->nearest(p, 12, nearest);
    if (nearest.empty()) return CGAL::ORIGIN;
    if (!(nearest.front().second > 0)) return canonical_[nearest.front().first];
    double best = std::numeric_limits<double>::infinity();
    Vector c = canonical_[nearest.front().first] - CGAL::ORIGIN;
    for (const auto& [v, d2] : nearest)
      for (std::size_t i = first_face_[v]; i != first_face_[v + 1]; ++i) {
        const Face& f = faces_[vertex_faces_[i]];
        std::array<double, 3> w = barycentric(p, points_[f[0]], points_[f[1]], points_[f[2]]);
        double sum = 0;
        for (double& x : w) sum += x = std::max(x, 0.);
        if (!(sum > 0)) continue;
        Vector foot(0, 0, 0), image(0, 0, 0);
        for (int k = 0; k != 3; ++k) {
          foot = foot + (points_[f[k]] - CGAL::ORIGIN) * (w[k] / sum);
          image = image + (canonical_[f[k]] - CGAL::ORIGIN) * (w[k] / sum);
        }
        const double distance = (p - (CGAL::ORIGIN + foot)).squared_length();
        if (distance < best && image.squared_length() > 0) {
          best = distance;
          c = image;
        }
      }
    return CGAL::ORIGIN + c / std::sqrt(c.squared_length());
  }

 private:
  // The hull's faces in vertex indices, each face's neighbors across its edges (opposite corner k), and each
  // vertex's faces (CSR). Vertices with the same canonical point as another have none.
  void triangulate() {
    // The hull's facets from a Delaunay triangulation of the canonical points: robust with repeated and
    // coplanar points (CGAL's quickhull is not, there), each facet oriented counter-clockwise seen from outside.
    using Exact = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Vb = CGAL::Triangulation_vertex_base_with_info_3<Vertex, Exact>;
    using Delaunay = CGAL::Delaunay_triangulation_3<Exact, CGAL::Triangulation_data_structure_3<Vb>>;
    std::vector<std::pair<Exact::Point_3, Vertex>> input;
    input.reserve(canonical_.size());
    for (Vertex v = 0; v != canonical_.size(); ++v)
      input.emplace_back(Exact::Point_3(canonical_[v].x(), canonical_[v].y(), canonical_[v].z()), v);
    const Delaunay dt(input.begin(), input.end());
    if (dt.dimension() == 3)
      for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c) {
        if (!dt.is_infinite(c)) continue;
        const int i = c->index(dt.infinite_vertex());
        Face face{c->vertex((i + 1) % 4)->info(), c->vertex((i + 2) % 4)->info(), c->vertex((i + 3) % 4)->info()};
        const auto at = [&](int k) { return Exact::Point_3(canonical_[face[k]].x(), canonical_[face[k]].y(), canonical_[face[k]].z()); };
        if (CGAL::orientation(Exact::Point_3(0, 0, 0), at(0), at(1), at(2)) == CGAL::NEGATIVE) std::swap(face[1], face[2]);
        faces_.push_back(face);
      }
    std::sort(faces_.begin(), faces_.end());  // an order independent of the triangulation's storage
    std::unordered_map<std::uint64_t, std::uint32_t> edge_face;  // directed edge (a, b) -> its face
    const auto key = [](Vertex a, Vertex b) { return (std::uint64_t(a) << 32) | b; };
    for (std::uint32_t i = 0; i != faces_.size(); ++i)
      for (int k = 0; k != 3; ++k) edge_face[key(faces_[i][(k + 1) % 3], faces_[i][(k + 2) % 3])] = i;
    neighbors_.resize(faces_.size());
    for (std::uint32_t i = 0; i != faces_.size(); ++i)
      for (int k = 0; k != 3; ++k) neighbors_[i][k] = edge_face.at(key(faces_[i][(k + 2) % 3], faces_[i][(k + 1) % 3]));
    first_face_.assign(canonical_.size() + 1, 0);
    for (const Face& f : faces_)
      for (const Vertex v : f) ++first_face_[v + 1];
    std::partial_sum(first_face_.begin(), first_face_.end(), first_face_.begin());
    vertex_faces_.resize(faces_.size() * 3);
    std::vector<std::size_t> slot(first_face_.begin(), first_face_.end() - 1);
    for (std::uint32_t i = 0; i != faces_.size(); ++i)
      for (const Vertex v : faces_[i]) vertex_faces_[slot[v]++] = i;
    start_ = std::make_unique<internal::Point_tree>(canonical_, CGAL::Sequential_tag());
  }

  // The hull face the ray from the center along q passes through, with q's barycentric weights there: a walk
  // from a face of the hull vertex nearest q across edges q lies beyond, decided by exact orientation tests
  // (slivers abound where the coordinates are compressed) and chosen in turn among the candidates, which makes
  // the walk end on any triangulation; nothing if it does not end within its bound.
  std::optional<std::pair<std::uint32_t, std::array<double, 3>>> locate(const Vector& q) const {
    using Exact = CGAL::Exact_predicates_inexact_constructions_kernel;
    if (faces_.empty() || !(q.squared_length() > 0)) return std::nullopt;
    const auto exact = [](const Point& p) { return Exact::Point_3(p.x(), p.y(), p.z()); };
    const Exact::Point_3 origin(0, 0, 0), target = exact(CGAL::ORIGIN + q);
    std::vector<std::pair<std::uint32_t, double>> nearest;
    start_->nearest(CGAL::ORIGIN + q / std::sqrt(q.squared_length()), 1, nearest);
    const Vertex v = nearest.empty() ? 0 : nearest.front().first;
    std::uint32_t face = first_face_[v] != first_face_[v + 1] ? vertex_faces_[first_face_[v]] : 0;
    // From the nearest vertex a walk takes a few steps; a ray that misses the hull (a chart whose canonical
    // points do not surround the center) would walk on, so the walk is bounded.
    const std::size_t steps = 1000 + 10 * std::size_t(std::sqrt(double(faces_.size())));
    for (std::size_t step = 0; step <= steps; ++step) {
      int beyond = -1;
      for (int j = 0; j != 3 && beyond < 0; ++j) {
        const int k = int((step + std::size_t(j)) % 3);
        const auto& a = canonical_[faces_[face][(k + 1) % 3]];
        const auto& b = canonical_[faces_[face][(k + 2) % 3]];
        if (CGAL::orientation(origin, exact(a), exact(b), target) == CGAL::NEGATIVE) beyond = k;
      }
      if (beyond < 0) return std::pair{face, weights(face, q)};
      face = neighbors_[face][beyond];
    }
    return std::nullopt;
  }

  // q's barycentric weights in face i (the ray's intersection with its plane), from the triple products.
  std::array<double, 3> weights(std::uint32_t i, const Vector& q) const {
    std::array<double, 3> d;
    for (int k = 0; k != 3; ++k)
      d[k] = std::max(0., CGAL::cross_product(canonical_[faces_[i][(k + 1) % 3]] - CGAL::ORIGIN,
                                              canonical_[faces_[i][(k + 2) % 3]] - CGAL::ORIGIN) * q);
    const double sum = d[0] + d[1] + d[2];
    if (!(sum > 0)) return {1. / 3, 1. / 3, 1. / 3};  // a degenerate face: its centroid
    return {d[0] / sum, d[1] / sum, d[2] / sum};
  }

  // p's barycentric weights in the triangle (a, b, c), p projected onto its plane.
  static std::array<double, 3> barycentric(const Point& p, const Point& a, const Point& b,
                                           const Point& c) {
    const Vector n = CGAL::cross_product(b - a, c - a);
    const double area = n.squared_length();
    if (!(area > 0)) return {-1, -1, -1};
    return {CGAL::cross_product(c - b, p - b) * n / area, CGAL::cross_product(a - c, p - c) * n / area,
            CGAL::cross_product(b - a, p - a) * n / area};
  }

  Point_array points_;
  Vector_array normals_;
  Large_vector<double> t_, theta_;
  Point_array canonical_;
  std::vector<Face> faces_;
  std::vector<std::array<std::uint32_t, 3>> neighbors_;
  std::vector<std::size_t> first_face_;
  std::vector<std::uint32_t> vertex_faces_;
  std::unique_ptr<internal::Point_tree> tree_, start_;  // over the samples, over the canonical points
};

/// A surface's chart from the samples of `graph` with the normals of `field`: t and theta of `harmonic_polar`
/// (the area-balanced potential and the harmonic angle, on one Laplacian built once); the field's directions
/// are not used.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam NamedParameters a sequence of named parameters
/// \param graph the graph \param field a field on `graph` (its normals are used)
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{discontinuities}
///     \cgalParamDescription{exactly one source and one sink (in either order): they go to the north and
///       the south pole}
///     \cgalParamType{`std::vector<Discontinuity>`}
///     \cgalParamDefault{none (an error)}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_agreement_angle}
///     \cgalParamDescription{as in `harmonic_polar`}
///     \cgalParamType{`double`, in (0, 180]}
///     \cgalParamDefault{60}
///   \cgalParamNEnd
///   \cgalParamNBegin{harmonic_solver}
///     \cgalParamDescription{as in `harmonic_polar`}
///     \cgalParamType{`Harmonic_solver`}
///     \cgalParamDefault{`Harmonic_solver::automatic`}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the chart
/// \throws Invalid_input what `harmonic_polar` throws
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag,
          class NamedParameters = parameters::Default_named_parameters>
Harmonic_chart harmonic_chart(const Neighborhood_graph& graph, const Direction_field& field,
                              const NamedParameters& np = parameters::default_values()) {
  const Harmonic_polar polar = internal::harmonic_coordinates<ConcurrencyTag>(graph, field, np, false);
  return Harmonic_chart(graph, field, polar.t, polar.angle.theta);
}

/// Maps every point of `points`, near the surface of chart `a`, onto the surface of chart `b`: its canonical
/// point on `a`, then the point of `b` with that canonical point (`Harmonic_chart::point_at`). In parallel;
/// the same at any thread count.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam PointRange a model of \ref PointRange
/// \tparam NamedParameters a sequence of named parameters
/// \param a the chart of the surface the points are near \param b the chart of the surface they map onto
/// \param points the points
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{point_map}
///     \cgalParamDescription{the points of the elements of `points` (any kernel)}
///     \cgalParamType{a readable \ref PointMap}
///     \cgalParamDefault{`CGAL::Identity_property_map` of the range's value type}
///   \cgalParamNEnd
///   \cgalParamNBegin{callback}
///     \cgalParamDescription{called on this thread after every 4,096 points with the share of the points
///       mapped; returning false leaves the rest unmapped (`Mapped_points::cancelled`)}
///     \cgalParamType{`std::function<bool(double)>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns per point, in the order of `points`, its image and the normal there, whether it is mapped, and
///   its coordinates on `a` (region `Fan_region::way`, source 0 and sink 1 in the chart's own numbering,
///   theta and t of its canonical point)
/// \throws Invalid_input if `points` is empty or has a non-finite coordinate
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class PointRange,
          class NamedParameters = parameters::Default_named_parameters>
Mapped_points map_points(const Harmonic_chart& a, const Harmonic_chart& b, const PointRange& points,
                         const NamedParameters& np = parameters::default_values()) {
  return internal::map_in_chunks<ConcurrencyTag>(points, np, [&](const Point& p, Mapped_points& out, std::size_t i) {
    const Point c = a.canonical_at(p);
    Fan_coordinates& coordinates = out.coordinates[i];
    coordinates.region = Fan_region::way;
    coordinates.source = 0;
    coordinates.sink = 1;
    coordinates.t = (1 - c.z()) / 2;
    const double theta = std::atan2(c.y(), c.x());
    coordinates.theta = theta < 0 ? theta + 2 * M_PI : theta;
    if (const auto image = b.point_at(c)) {
      out.image[i] = image->point;
      out.normal[i] = image->normal;
      out.mapped[i] = 1;
    }
  });
}

}  // namespace dirfield

#endif  // DIRFIELD_HARMONIC_MAP_H
