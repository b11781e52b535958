// dirfield: the neighborhood graph of a point set, built once and used by every later algorithm.
//
// Computes, for each point, its neighbors within a radius h (default: `spacing_factor` times CGAL's
// average spacing), or optionally its k nearest (made symmetric), in compressed sparse row arrays.
// Input: a range of points with a point map. Output: a `Neighborhood_graph`.
//
// The graph stores its own copy of the points, in double precision and in spatial (Hilbert) order: vertex v
// is the user's point `input_index(v)`. Edge lengths are computed from these points, exactly, rather than
// stored; with neighbor lists in 16 bits where they fit (internal/search/Neighbor_lists.h) that keeps the graph at
// about 2 bytes per neighbor plus 36 bytes per point. Neighbor lists are sorted by vertex. Construction is
// parallel with TBB and gives the same arrays at any thread count.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_NEIGHBORHOOD_GRAPH_H
#define DIRFIELD_NEIGHBORHOOD_GRAPH_H

#include <dirfield/errors.h>
#include <dirfield/internal/search/Cell_grid.h>
#include <dirfield/internal/search/graph_components.h>
#include <dirfield/internal/search/Neighbor_lists.h>
#include <dirfield/internal/search/Point_tree.h>
#include <dirfield/internal/kernel.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/internal/search/spatial_order.h>
#include <dirfield/parameters.h>

#include <CGAL/tags.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dirfield {
namespace internal {
struct Graph_assembly;
}  // namespace internal

/// The connected components of a graph.
struct Graph_components {
  std::vector<std::uint32_t> component_of;  ///< per vertex; components are numbered by their first vertex
  std::vector<std::size_t> size;            ///< per component
  /// \returns the number of components
  std::size_t count() const { return size.size(); }
};

/// The neighborhood graph of a point set: each point's neighbors within a radius h (or its k nearest), in
/// compressed sparse row arrays, with its own copy of the points in spatial order.
class Neighborhood_graph {
 public:
  using Vertex = std::uint32_t;    ///< a vertex index, 0 to `number_of_vertices()` - 1, in graph order
  using Point = dirfield::Point;  ///< the library's 3D point type (double precision)

  /// The neighbors of one vertex: a sorted random-access range of vertices, decoded as it is read.
  using Neighbor_range = dirfield::Neighbor_range;

  Neighborhood_graph() = default;

  /// Assembles a graph from its arrays, in compressed sparse row (CSR) form.
  /// \param points the points, in the graph's vertex order
  /// \param input_index per vertex v, the index in the user's range of the point v stands for
  /// \param offsets one entry per vertex plus one, nondecreasing from 0 to `targets.size()`: the
  ///   neighbors of v are `targets[offsets[v]]` to `targets[offsets[v + 1] - 1]`
  /// \param targets the neighbor lists, each sorted
  /// \param radius h, the graph's radius
  /// \pre `input_index` is a permutation of 0 to n - 1, and the lists are symmetric (w is a neighbor of v
  ///   whenever v is one of w) and do not list a vertex as its own neighbor (not checked)
  /// \throws Invalid_input if the sizes do not match, the offsets are not sorted, a list is not sorted or
  ///   names a vertex out of range
  Neighborhood_graph(Point_array points, Index_array input_index,
                     const Index_array& offsets, const Index_array& targets, double radius)
      : points_(std::move(points)), input_index_(std::move(input_index)), radius_(radius) {
    const std::size_t n = points_.size();
    if (input_index_.size() != n || offsets.size() != n + 1 || offsets.front() != 0 ||
        offsets.back() != targets.size() || !std::is_sorted(offsets.begin(), offsets.end()))
      throw Invalid_input("neighborhood graph: inconsistent CSR arrays");
    for (std::size_t v = 0; v != n; ++v) {
      const auto begin = targets.begin() + offsets[v], end = targets.begin() + offsets[v + 1];
      if (!std::is_sorted(begin, end)) throw Invalid_input("neighborhood graph: a neighbor list is not sorted");
      if (begin != end && end[-1] >= n) throw Invalid_input("neighborhood graph: neighbor index out of range");
    }
    lists_.reserve(n, targets.size());
    for (std::size_t v = 0; v != n; ++v) lists_.append(targets.begin() + offsets[v], targets.begin() + offsets[v + 1]);
  }

  /// \returns the number of vertices, one per input point
  std::size_t number_of_vertices() const { return points_.size(); }
  /// \returns the number of directed edges: a symmetric pair of neighbors counts twice
  std::size_t number_of_edges() const { return lists_.edges(); }
  /// \param v a vertex \pre `v < number_of_vertices()` \returns the neighbors of `v`, sorted by vertex
  Neighbor_range neighbors(Vertex v) const { return lists_.neighbors(v); }
  /// \param v a vertex \pre `v < number_of_vertices()` \returns the number of neighbors of `v`
  std::size_t degree(Vertex v) const { return lists_.degree(v); }
  /// The index of v's first edge: v's neighbors are edges first_edge(v) .. first_edge(v + 1) - 1, in the
  /// order of `neighbors(v)`. Per-edge data (weights) is stored in that order.
  /// \param v a vertex, or `number_of_vertices()` for the end of the last list
  /// \returns the index of the first edge of `v`
  std::size_t first_edge(Vertex v) const { return lists_.first_edge(v); }
  /// \param v a vertex \pre `v < number_of_vertices()`
  /// \returns the position of vertex `v` (working precision)
  const Point& point(Vertex v) const { return points_[v]; }
  /// \returns the positions of all vertices, in graph order (working precision)
  const Point_array& points() const { return points_; }
  /// \param v a vertex \pre `v < number_of_vertices()`
  /// \returns the index, in the user's range, of the point that vertex `v` stands for
  std::size_t input_index(Vertex v) const { return input_index_[v]; }
  /// The inverse of `input_index`.
  /// \returns per index of the user's range, the vertex of that point
  std::vector<Vertex> vertex_of_input() const {
    std::vector<Vertex> vertex(points_.size());
    for (Vertex v = 0; v != Vertex(points_.size()); ++v) vertex[input_index_[v]] = v;
    return vertex;
  }
  /// \returns h, the search radius (for a k-nearest graph, its longest edge); edges added for
  ///   `minimum_neighbors` may be longer
  double radius() const { return radius_; }
  /// \param u a vertex \param v a vertex \pre `u` and `v` are below `number_of_vertices()`
  /// \returns the distance between the points of `u` and `v` (computed, not stored)
  double edge_length(Vertex u, Vertex v) const { return std::sqrt(CGAL::squared_distance(points_[u], points_[v])); }
  /// \returns the mean number of neighbors per vertex (0 for an empty graph)
  double mean_degree() const { return points_.empty() ? 0. : double(lists_.edges()) / double(points_.size()); }

  /// Connected components, numbered by their first vertex (in vertex order); the same at any thread count.
  /// \returns each vertex's component and each component's size
  Graph_components connected_components() const {
    Graph_components c;
    internal::components_over<CGAL::Parallel_if_available_tag>(
        *this, [](Vertex, Vertex, std::size_t) { return true; }, c.component_of, c.size);
    return c;
  }

  /// \returns the bytes held by the graph's arrays, capacity included
  std::size_t memory_bytes() const {
    return points_.capacity() * sizeof(Point) + input_index_.capacity() * sizeof(std::uint32_t) + lists_.memory_bytes();
  }

 private:
  friend struct internal::Graph_assembly;
  // From neighbor lists already encoded (what `build_neighborhood_graph` makes).
  Neighborhood_graph(Point_array points, Index_array input_index, internal::Neighbor_lists lists, double radius)
      : points_(std::move(points)), input_index_(std::move(input_index)), lists_(std::move(lists)), radius_(radius) {
    if (input_index_.size() != points_.size() || lists_.vertices() != points_.size())
      throw Invalid_input("neighborhood graph: inconsistent arrays");
  }

  Point_array points_;
  Index_array input_index_;
  internal::Neighbor_lists lists_;
  double radius_ = 0;
};

namespace internal {
/// Builds a graph from encoded lists (the constructor `build_neighborhood_graph` needs is private).
struct Graph_assembly {
  static Neighborhood_graph assemble(Point_array points, Index_array input_index, Neighbor_lists lists, double radius) {
    return Neighborhood_graph(std::move(points), std::move(input_index), std::move(lists), radius);
  }
};
}  // namespace internal

/// The default radius is this many average spacings (CGAL's definition, `compute_average_spacing` with k = 6).
/// The wavefront needs the neighbors so many spacings give: with fewer its error grows, and a much smaller
/// radius leaves stray points of large samplings without neighbors.
constexpr double default_spacing_factor = 4;
/// In the default radius graph, a point with fewer neighbors than this within h also gets its nearest ones
/// (symmetrically), so that sparse regions and stray points stay connected to the surface.
constexpr unsigned default_minimum_neighbors = 6;
/// The graph-size guard: building fails with `Resource_error` beyond this many bytes of neighbor lists.
constexpr double default_maximum_graph_bytes = 4. * (1u << 30);

namespace internal {

/// What `estimate_degree` finds on a sample of vertices drawn by a fixed hash.
struct Degree_estimate {
  double mean = 0;          ///< the mean degree
  double upper = 0;         ///< the mean plus 3 standard errors: the graph's mean degree is below it but by chance
};

/// The radius-h neighbors of every point, excluding itself, sorted.
/// A neighbor is q with squared_distance(p, q) <= h*h, a test symmetric in p and q, so the graph is symmetric.
/// The candidates come from `grid`'s cubes (internal/search/Cell_grid.h: faster than the kd-tree's ball queries for
/// many searches of one radius), or from `tree` where there is no grid (h tiny against the extent); the
/// lists are the same.
/// The points are searched in blocks, a group of blocks at a time in parallel, each block encoding its own
/// lists; those are then appended in order, so that only one group's lists exist beside the graph's. The
/// lists are reserved for the estimate's upper bound on the edges; past it they grow.
template <class ConcurrencyTag>
Neighbor_lists radius_neighbors(const Point_array& points, const Cell_grid* grid, const Point_tree* tree, double h,
                                const Degree_estimate& degree) {
  const double h2 = h * h;
  const double search_radius = h * (1 + 1e-7);  // a little more, then the exact test
  const std::size_t n = points.size();
  // Blocks depend on n only (determinism); big ones get huge pages (Large_allocator.h).
  const std::size_t block = std::clamp<std::size_t>(n / 64, 1024, 1 << 15), group = 8;
  std::vector<Neighbor_lists> blocks(group);
  Neighbor_lists lists;
  lists.reserve(n, std::size_t(double(n) * degree.upper));
  for (std::size_t first = 0; first < n; first += group * block) {
    const std::size_t count = std::min(n - first, group * block);
    for_each_block<ConcurrencyTag>(count, block, [&](std::size_t b, std::size_t begin, std::size_t end) {
      std::vector<std::uint32_t> found;
      Cell_grid::Runs runs;
      blocks[b].clear(std::uint32_t(first + begin));
      blocks[b].reserve(end - begin, std::size_t(double(end - begin) * degree.mean * 1.25));
      for (std::size_t v = first + begin; v != first + end; ++v) {
        found.clear();
        if (grid) {
          grid->points_in_ball(points[v], h, runs, found);
          found.erase(std::find(found.begin(), found.end(), std::uint32_t(v)));
        } else {
          tree->points_in_ball(points[v], search_radius, found);
          found.erase(std::remove_if(found.begin(), found.end(), [&](std::uint32_t w) {
            return w == v || CGAL::squared_distance(points[v], points[w]) > h2;
          }), found.end());
        }
        std::sort(found.begin(), found.end());
        blocks[b].append(found.begin(), found.end());
      }
    });
    for (std::size_t b = 0; b * block < count; ++b) {
      const std::size_t size = lists.edges() + blocks[b].edges();
      if (size > lists.edge_capacity())  // the estimate was low: extrapolate from the points searched
        lists.reserve(n, std::size_t(double(size) * double(n) / double(first + count) * 1.02));
      lists.append(blocks[b]);  // (the block keeps its memory for the next group: freed, it would be mapped and zeroed again)
    }
  }
  return lists;
}

/// The k nearest points of each vertex in `vertices` (within `max_radius`, excluding itself; ties broken by
/// index so that the result does not depend on the tree's traversal), as directed edges (vertex, neighbor).
template <class ConcurrencyTag>
std::vector<std::pair<std::uint32_t, std::uint32_t>> nearest_edges(const Point_array& points,
                                                                   const Point_tree& tree,
                                                                   const Index_array& vertices,
                                                                   unsigned k, double max_radius) {
  const std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> nearest(vertices.size() * std::size_t(k), none);
  for_each_block<ConcurrencyTag>(vertices.size(), 2048, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<std::pair<std::uint32_t, double>> found;
    for (std::size_t i = begin; i != end; ++i) {
      const std::uint32_t v = vertices[i];
      found.clear();
      tree.nearest(points[v], k + 1, found);
      std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
        return a.second != b.second ? a.second < b.second : a.first < b.first;
      });
      std::size_t kept = 0;
      for (const auto& [w, d2] : found)
        if (w != v && kept < k && d2 <= max_radius * max_radius) nearest[i * k + kept++] = w;
    }
  });
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (std::size_t i = 0; i != nearest.size(); ++i)
    if (nearest[i] != none) edges.emplace_back(vertices[i / k], nearest[i]);
  return edges;
}

/// The lists with `edges` and their reverses added, each list still sorted and free of duplicates.
inline Neighbor_lists add_symmetric_edges(std::vector<std::pair<std::uint32_t, std::uint32_t>> edges,
                                          const Neighbor_lists& lists) {
  const std::size_t added = edges.size();
  for (std::size_t i = 0; i != added; ++i) edges.emplace_back(edges[i].second, edges[i].first);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  Neighbor_lists out;
  out.reserve(lists.vertices(), lists.edges() + edges.size());
  std::vector<std::uint32_t> merged;
  auto extra = edges.cbegin();
  for (std::uint32_t v = 0; v != std::uint32_t(lists.vertices()); ++v) {
    merged.clear();
    const auto list = lists.neighbors(v);
    auto old = list.begin();
    for (; extra != edges.cend() && extra->first == v; ++extra) {
      for (; old != list.end() && *old < extra->second; ++old) merged.push_back(*old);
      if (old != list.end() && *old == extra->second) ++old;
      merged.push_back(extra->second);
    }
    merged.insert(merged.end(), old, list.end());
    out.append(merged.begin(), merged.end());
  }
  return out;
}

/// CGAL's average spacing (`compute_average_spacing` with k = 6: the mean, over points, of the distances to
/// the point itself and its 6 nearest neighbors, divided by 7). Above 20,000 points it is estimated from
/// 20,000 query points spread evenly along the spatial order: the mean of so many distances hardly changes,
/// and its cost no longer grows with the input. `nearest(q, p, d2)` gives the squared distances of query q's
/// (point p's) 7 nearest points, ascending, or false if it cannot; those queries then go to `fallback()`.
template <class ConcurrencyTag, class Nearest, class Fallback>
double average_spacing(const Point_array& points, const Nearest& nearest, const Fallback& fallback) {
  const std::size_t n = points.size(), queries = std::min<std::size_t>(n, 20000), block = 1000;
  std::vector<double> mean(queries, std::numeric_limits<double>::quiet_NaN());
  const auto answer = [&](const auto& search) {
    for_each_block<ConcurrencyTag>(queries, block, [&](std::size_t, std::size_t begin, std::size_t end) {
      std::vector<double> d2;
      for (std::size_t q = begin; q != end; ++q) {
        if (!std::isnan(mean[q]) || !search(q, points[q * n / queries], d2)) continue;
        double sum = 0;
        for (const double d : d2) sum += std::sqrt(d);  // nearest first
        mean[q] = sum / double(d2.size());
      }
    });
  };
  answer(nearest);
  if (std::any_of(mean.begin(), mean.end(), [](double m) { return std::isnan(m); })) answer(fallback());
  double total = 0;  // summed in blocks, in order: the same at any thread count
  for (std::size_t first = 0; first < queries; first += block) {
    double block_sum = 0;
    for (std::size_t q = first; q != std::min(queries, first + block); ++q) block_sum += mean[q];
    total += block_sum;
  }
  return total / double(queries);
}

/// The `nearest` of `average_spacing` that asks a kd-tree.
inline auto nearest_in_tree(const Point_tree& tree) {
  return [&tree](std::size_t, const Point& p, std::vector<double>& d2) {
    std::vector<std::pair<std::uint32_t, double>> found;
    tree.nearest(p, 7, found);
    d2.clear();
    for (const auto& neighbor : found) d2.push_back(neighbor.second);
    return true;
  };
}

/// `average_spacing` over a kd-tree.
template <class ConcurrencyTag>
double average_spacing(const Point_array& points, const Point_tree& tree) {
  const auto nearest = nearest_in_tree(tree);
  return average_spacing<ConcurrencyTag>(points, nearest, [&] { return nearest; });
}

/// An upper bound on `average_spacing`: each query's 7 nearest among the 64 points before and after it in
/// the spatial order (a subset of all points, so none nearer than the true ones; close to them, as the
/// spatial order keeps most neighbors near). It sizes the cubes the exact spacing is then found in; `seventh2` gets, per query, the
/// squared distance of the 7th so found, a bound on the true 7th's.
template <class ConcurrencyTag>
double spacing_upper_bound(const Point_array& points, std::vector<double>& seventh2) {
  const std::size_t n = points.size(), window = 64;
  seventh2.assign(std::min<std::size_t>(n, 20000), 0.);
  const auto nearby = [&](std::size_t q, const Point& p, std::vector<double>& d2) {
    const std::size_t v = std::size_t(&p - points.data());  // average_spacing passes the query's own point
    d2.clear();  // the 7 nearest so far, ascending
    for (std::size_t w = v - std::min(v, window); w != std::min(n, v + window + 1); ++w) {
      const double d = CGAL::squared_distance(p, points[w]);
      if (d2.size() == 7 && !(d < d2.back())) continue;
      if (d2.size() == 7) d2.pop_back();
      d2.insert(std::upper_bound(d2.begin(), d2.end(), d), d);
    }
    seventh2[q] = d2.back();
    return true;
  };
  return average_spacing<ConcurrencyTag>(points, nearby, [&] { return nearby; });
}

/// Estimates the degrees of a radius-h graph from 1,024 vertices drawn by a fixed hash (vertices evenly
/// spaced along the spatial order fall in step with its regular pattern and bias the estimate), and throws `Resource_error` if the graph would
/// exceed `max_bytes` or the 32-bit edge index.
template <class Count_in_ball>
Degree_estimate estimate_degree(const Point_array& points, const Count_in_ball& count_in_ball, double h,
                                double max_bytes) {
  const std::size_t n = points.size(), samples = 1024;
  double sum = 0, sum2 = 0;
  for (std::uint64_t s = 0; s != samples; ++s) {
    std::uint64_t x = (s + 1) * 0x9e3779b97f4a7c15ull;  // splitmix64's finalizer
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    const double degree = double(count_in_ball(points[(x ^ (x >> 31)) % n], h)) - 1;  // not the vertex itself
    sum += degree;
    sum2 += degree * degree;
  }
  const double m = double(samples);
  Degree_estimate estimate;
  estimate.mean = sum / m;
  estimate.upper = estimate.mean + 3 * std::sqrt(std::max(0., sum2 / m - estimate.mean * estimate.mean) / m);
  const double edges = estimate.upper * double(n);
  const double bytes = edges * sizeof(std::int16_t);  // (a few lists take 32 bits: internal/search/Neighbor_lists.h)
  if (bytes > max_bytes || edges >= double(std::numeric_limits<std::uint32_t>::max()))
    throw Resource_error("neighborhood radius " + std::to_string(h) + " gives about " +
                         std::to_string(std::llround(estimate.mean)) + " neighbors per point; the graph of " +
                         std::to_string(n) + " points would need " + std::to_string(std::llround(bytes / 1e6)) +
                         " MB (limit " + std::to_string(std::llround(max_bytes / 1e6)) + " MB): use a smaller radius");
  return estimate;
}

}  // namespace internal

/// Builds the neighborhood graph of `points`: each point's neighbors within a radius h, or its k nearest.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam PointRange a model of \ref PointRange
/// \tparam NamedParameters a sequence of named parameters
/// \param points the input points
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{point_map}
///     \cgalParamDescription{the points of the elements of `points`}
///     \cgalParamType{a readable \ref PointMap}
///     \cgalParamDefault{`CGAL::Identity_property_map` of the range's value type}
///   \cgalParamNEnd
///   \cgalParamNBegin{neighbor_radius}
///     \cgalParamDescription{h, the search radius: q is a neighbor of p if their distance is at most h}
///     \cgalParamType{`double`, positive and finite}
///     \cgalParamDefault{`spacing_factor` times the average spacing (CGAL's, `compute_average_spacing` with
///       k = 6; above 20,000 points, estimated from 20,000 of them spread along the spatial order)}
///   \cgalParamNEnd
///   \cgalParamNBegin{spacing_factor}
///     \cgalParamDescription{the default radius, in average spacings; not used if `neighbor_radius` or
///       `neighbor_count` is given}
///     \cgalParamType{`double`, positive and finite}
///     \cgalParamDefault{`default_spacing_factor` (4)}
///   \cgalParamNEnd
///   \cgalParamNBegin{neighbor_count}
///     \cgalParamDescription{k: build the k-nearest graph instead, each point joined to its k nearest both
///       ways (within `neighbor_radius` if that is given too); its radius is then its longest edge, and
///       `minimum_neighbors` is not used}
///     \cgalParamType{`unsigned int`, at least 1}
///     \cgalParamDefault{none: a radius graph}
///   \cgalParamNEnd
///   \cgalParamNBegin{minimum_neighbors}
///     \cgalParamDescription{m: in a radius graph, a point with fewer than m neighbors within h is also
///       joined to its m nearest points, both ways (sparse regions and stray points stay connected); 0 gives
///       the plain radius graph}
///     \cgalParamType{`unsigned int`}
///     \cgalParamDefault{`default_minimum_neighbors` (6)}
///   \cgalParamNEnd
///   \cgalParamNBegin{maximum_graph_bytes}
///     \cgalParamDescription{the size guard: a radius whose neighbor lists are estimated to take more bytes
///       than this is refused, and so is a `neighbor_count` whose k lists alone would}
///     \cgalParamType{`double`}
///     \cgalParamDefault{`default_maximum_graph_bytes` (4 GiB)}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the graph, with its own copy of the points in spatial order
/// \throws Invalid_input if `points` is empty or has a non-finite coordinate, `neighbor_radius` or
///   `spacing_factor` is not positive and finite, `neighbor_count` is 0, or the default radius cannot be
///   found (a single point, or all points coincide)
/// \throws Resource_error if there are 2^32 - 1 points or more, or the graph's estimated size exceeds
///   `maximum_graph_bytes` or 2^32 edges
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class PointRange,
          class NamedParameters = parameters::Default_named_parameters>
Neighborhood_graph build_neighborhood_graph(const PointRange& points,
                                            const NamedParameters& np = parameters::default_values()) {
  using parameters::is_default_parameter;
  using parameters::value_or;
  Point_array input = internal::copy_points(points, np);
  if (input.size() >= std::numeric_limits<std::uint32_t>::max())
    throw Resource_error("more than 2^32 - 2 points");

  Point_array sorted;
  Index_array order = internal::hilbert_order<ConcurrencyTag>(input, &sorted);
  input = {};

  double h = value_or(np, CGAL::internal_np::neighbor_radius, 0.);
  const bool radius_given = !is_default_parameter<NamedParameters, CGAL::internal_np::neighbor_radius_t>::value;
  if (radius_given && !(h > 0 && std::isfinite(h)))
    throw Invalid_input("neighbor_radius must be positive and finite, not " + std::to_string(h));
  const unsigned k = value_or(np, internal_np::neighbor_count, 0u);
  const bool knn = !is_default_parameter<NamedParameters, internal_np::neighbor_count_t>::value;
  if (knn && k == 0) throw Invalid_input("neighbor_count must be at least 1");
  if (knn) {  // every point gets at least min(k, n - 1) neighbors of 2 bytes or more
    const double edges = double(sorted.size()) * double(std::min<std::size_t>(k, sorted.size() - 1));
    const double max_bytes = value_or(np, internal_np::maximum_graph_bytes, default_maximum_graph_bytes);
    if (2 * edges > max_bytes || edges >= double(std::numeric_limits<std::uint32_t>::max()))
      throw Resource_error("neighbor_count " + std::to_string(k) + " gives at least " + std::to_string(edges) +
                           " edges, beyond the graph's size guard (maximum_graph_bytes)");
  }

  // A radius graph searches cubes of side h (or a little more); the kd-tree is built only where they cannot
  // serve: k-nearest graphs, a radius tiny against the extent, the nearest points of sparse vertices, and
  // the default radius's spacing on small inputs.
  std::optional<internal::Point_tree> tree;
  const auto kd_tree = [&]() -> const internal::Point_tree& {
    if (!tree) tree.emplace(sorted, ConcurrencyTag());
    return *tree;
  };
  std::optional<internal::Cell_grid> grid;
  if (!radius_given && !knn) {
    const double factor = value_or(np, internal_np::spacing_factor, default_spacing_factor);
    if (!(factor > 0 && std::isfinite(factor)))
      throw Invalid_input("spacing_factor must be positive and finite, not " + std::to_string(factor));
    if (sorted.size() < 2) throw Invalid_input("one point has no neighbors; give neighbor_radius to build its graph");
    // On large inputs the spacing is found in the radius search's cubes, sized by an upper bound on it (a
    // kd-tree built for the spacing alone would be a large share of the build); on small ones the kd-tree is
    // cheaper than the cubes.
    std::vector<double> seventh2;  // per query, a bound on its 7th nearest's squared distance
    if (sorted.size() >= 100000) {
      const double bound = factor * internal::spacing_upper_bound<ConcurrencyTag>(sorted, seventh2);
      if (internal::Cell_grid::usable(sorted, bound)) grid.emplace(sorted, bound);
    }
    double spacing = 0;
    if (grid) {
      // The 7 nearest lie within 3 cubes of a query but around stray points: those ask the kd-tree.
      const auto in_cubes = [&](std::size_t q, const Point& p, std::vector<double>& d2) {
        return grid->nearest_squared_distances(p, 7, 3, d2, seventh2[q]);
      };
      spacing = internal::average_spacing<ConcurrencyTag>(sorted, in_cubes, [&] { return internal::nearest_in_tree(kd_tree()); });
    } else {
      spacing = internal::average_spacing<ConcurrencyTag>(sorted, kd_tree());
    }
    if (!(spacing > 0)) throw Invalid_input("all points coincide: the average spacing is 0");
    h = factor * spacing;
    // The bound holds (the same queries, each of its distances no smaller), so the cubes are large enough.
    if (grid && h > grid->radius()) grid.reset();
  }
  if (!knn && !grid && internal::Cell_grid::usable(sorted, h)) grid.emplace(sorted, h);

  internal::Neighbor_lists lists;
  Index_array sparse;  // vertices that get their nearest neighbors added
  unsigned nearest = 0;
  double max_nearest_distance = std::numeric_limits<double>::infinity();
  if (knn) {
    nearest = k;
    if (radius_given) max_nearest_distance = h;
    sparse.resize(sorted.size());
    std::iota(sparse.begin(), sparse.end(), std::uint32_t(0));
    const std::uint32_t* none = nullptr;
    for (std::size_t v = 0; v != sorted.size(); ++v) lists.append(none, none);
  } else {
    nearest = value_or(np, internal_np::minimum_neighbors, default_minimum_neighbors);
    std::vector<std::uint32_t> found;
    internal::Cell_grid::Runs runs;
    const auto count_in_ball = [&](const Point& p, double radius) {
      if (!grid) return kd_tree().count_in_ball(p, radius);
      found.clear();
      grid->points_in_ball(p, radius, runs, found);
      return found.size();
    };
    const internal::Degree_estimate degree = internal::estimate_degree(
        sorted, count_in_ball, h, value_or(np, internal_np::maximum_graph_bytes, default_maximum_graph_bytes));
    lists = internal::radius_neighbors<ConcurrencyTag>(sorted, grid ? &*grid : nullptr, grid ? nullptr : &kd_tree(), h, degree);
    grid.reset();
    for (std::uint32_t v = 0; v != std::uint32_t(sorted.size()); ++v)
      if (lists.degree(v) < nearest) sparse.push_back(v);
  }
  if (!sparse.empty())
    lists = internal::add_symmetric_edges(
        internal::nearest_edges<ConcurrencyTag>(sorted, kd_tree(), sparse, nearest, max_nearest_distance), lists);
  if (knn) {  // a k-nearest graph's radius is its longest edge
    double longest2 = 0;
    for (std::uint32_t v = 0; v != std::uint32_t(sorted.size()); ++v)
      for (const std::uint32_t w : lists.neighbors(v)) longest2 = std::max(longest2, CGAL::squared_distance(sorted[v], sorted[w]));
    h = std::sqrt(longest2);
  }
  return internal::Graph_assembly::assemble(std::move(sorted), std::move(order), std::move(lists), h);
}

}  // namespace dirfield

#endif  // DIRFIELD_NEIGHBORHOOD_GRAPH_H
