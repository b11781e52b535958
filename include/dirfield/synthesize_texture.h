// dirfield: texture synthesis on a point set, oriented by its direction field (the paper's "Texture
// synthesis", after Turk 2001 and Wei and Levoy 2001).
//
//   dirfield::IO::Image exemplar = dirfield::IO::read_exemplar("/usr/share/gimp/2.0/patterns/Wood/pine.pat");
//   dirfield::Texture_result texture = dirfield::synthesize_texture(graph, field, exemplar,
//       dirfield::parameters::texel_spacing(0.002).random_seed(7));
//
// Every vertex of the graph gets the color of one exemplar pixel (`source`). A vertex's grid of N x N cells
// (`texture_neighborhood`, default 7), `texel_spacing` apart (default: `default_texel_spacings` average
// spacings of the points), lies in its tangent plane, its x axis (`axis`) along one of the field's
// N-symmetric directions (`texture_direction`, default 0: the representative, the field combed along the
// visiting order so that neighbors agree) and its y axis along n x axis. The neighbors are flattened onto
// that plane (the direction to each projected and scaled to the true distance); a cell takes the color of
// the closest within 2 spacings, or none, and the center takes none. The grid is compared with the
// exemplar's windows (a torus: it wraps at the edges; the texture's x axis is the image's rows, left to
// right, its y axis the columns upward, so a texture seen from outside is not mirrored) by the mean
// squared RGB difference E over the assigned cells, and the vertex draws a window with likelihood
// exp(-(E - E_min) / (2 sigma^2)) (`color_deviation` sigma, default 0.02 of the color range), taking its
// center pixel. Random draws come from (`random_seed`, pass, vertex): the same at any thread count.
//
// The first pass visits the vertices in order of their shortest-path distance from a seed in each
// connected component, as the paper does, with two differences, both because otherwise stripes did not
// form (measured on a plane): the seed is a patch, the vertices within N/2 texels of a random vertex,
// copied from the window of a random pixel; and a cell counts only if its closest point is colored already
// (Wei and Levoy's causal neighborhood), not if merely some colored point lies within 2 spacings.
//
// `texture_search`:
//  - `Texture_search::exhaustive`, the paper's: every window of the exemplar, one pass;
//  - `Texture_search::accelerated` (default): k-coherence candidates (Tong et al. 2002; each colored one of
//    the 8 cells around the center proposes the window its pixel implies, and the `coherence_candidates`
//    windows most like that one, found by a kd-tree over PCA-reduced windows), then `refinement_passes`
//    (default 2) passes after Wei and Levoy's multi-pass method, in which every vertex chooses again with
//    all its neighbors colored by the previous pass (in parallel).
// `texture_matching_error` measures a result independently of how it was made: per vertex, the best match,
// over every exemplar window, of its whole grid.
//
// Isotropic exemplars only need the field for the frame; anisotropic ones (stripes, grain) follow it.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_SYNTHESIZE_TEXTURE_H
#define DIRFIELD_SYNTHESIZE_TEXTURE_H

#include <dirfield/Direction_field.h>
#include <dirfield/IO/PNG.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/errors.h>
#include <dirfield/internal/Exemplar_torus.h>
#include <dirfield/internal/Point_tree.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/internal/similarity_sets.h>
#include <dirfield/internal/tangent.h>
#include <dirfield/parameters.h>
#include <dirfield/propagate_directions.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace dirfield {

/// How `synthesize_texture` searches the exemplar.
enum class Texture_search { exhaustive, accelerated };

struct Texture_result {
  std::vector<std::array<std::uint8_t, 3>> color;  ///< per vertex (graph order)
  std::vector<std::uint32_t> source;               ///< per vertex: the exemplar pixel, y * width + x
  internal::Vector_array axis;                     ///< per vertex: the grid's x axis (unit, tangent)
  std::vector<float> matching_error;               ///< per vertex: E of its final choice, in its final grid
  int neighborhood = 0;                            ///< N
  double texel_spacing = 0;
  int passes = 0;                                  ///< 1 plus the refinement passes
  std::size_t seeds = 0;                           ///< components started at a random pixel
  std::size_t random_choices = 0;                  ///< vertices with no colored neighbor in reach (seeds too)
  std::size_t undirected = 0;                      ///< vertices without a direction: their axis is their neighbors'
  std::size_t windows_compared = 0;                ///< over all passes
  double setup_seconds = 0;   ///< wall-clock: order, axes, grids and (accelerated) similarity sets
  double search_seconds = 0;  ///< wall-clock: the passes

  double mean_matching_error() const {
    double sum = 0;
    for (float e : matching_error) sum += double(e);
    return matching_error.empty() ? 0 : sum / double(matching_error.size());
  }
};

namespace internal {

constexpr std::uint32_t no_cell = std::numeric_limits<std::uint32_t>::max();

/// A uniform number in [0, 1) from (seed, pass, vertex) alone (SplitMix64's finalizer, applied thrice).
inline double texture_uniform(std::uint64_t seed, std::uint64_t pass, std::uint64_t vertex) {
  const auto mix = [](std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  };
  return double(mix(seed ^ mix(pass ^ mix(vertex))) >> 11) * 0x1.0p-53;
}

/// The visiting order: by shortest-path distance from a seed patch in each connected component: the
/// vertices within `patch_radius` of one random vertex (its center).
struct Texture_order {
  std::vector<Neighborhood_graph::Vertex> order;
  std::vector<std::uint32_t> rank;          ///< position of each vertex in `order`
  std::vector<std::uint32_t> patch_center;  ///< per vertex: the center of its seed patch, or no_cell
  std::size_t seeds = 0;
};

inline Texture_order texture_order(const Neighborhood_graph& graph, const Point_tree& tree, double patch_radius,
                                   std::uint64_t seed) {
  using Vertex = Neighborhood_graph::Vertex;
  const std::size_t n = graph.number_of_vertices();
  const Graph_components components = graph.connected_components();
  std::vector<std::vector<Vertex>> members(components.count());
  {
    std::vector<std::uint32_t> dense(n, no_cell);  // components are numbered by their first vertex
    std::uint32_t next = 0;
    for (Vertex v = 0; v != n; ++v) {
      const std::uint32_t c = components.component_of[v];
      if (dense[c] == no_cell) dense[c] = next++;
      members[dense[c]].push_back(v);
    }
  }
  Texture_order out;
  out.seeds = members.size();
  out.patch_center.assign(n, no_cell);
  std::mt19937_64 random(seed);
  std::vector<std::uint8_t> is_seed(n, 0);
  std::vector<std::uint32_t> found;
  for (const auto& m : members) {
    const Vertex center = m[random() % m.size()];
    found.clear();
    tree.points_in_ball(graph.point(center), patch_radius, found);
    found.push_back(center);
    for (const std::uint32_t q : found)
      if (components.component_of[q] == components.component_of[center] &&
          CGAL::squared_distance(graph.point(q), graph.point(center)) <= patch_radius * patch_radius)
        is_seed[q] = 1, out.patch_center[q] = center;
  }
  const auto dist = seed_distances(graph, is_seed);
  out.order.resize(n);
  for (Vertex v = 0; v != n; ++v) out.order[v] = v;
  // The centers first, then the rest of the patches, then the others by distance.
  const auto key = [&](Vertex v) { return out.patch_center[v] == v ? -1. : dist[v]; };
  std::sort(out.order.begin(), out.order.end(), [&](Vertex a, Vertex b) { return key(a) != key(b) ? key(a) < key(b) : a < b; });
  out.rank.resize(n);
  for (std::size_t k = 0; k != n; ++k) out.rank[out.order[k]] = std::uint32_t(k);
  return out;
}

/// The grids' x axes: the field's direction `which` of its N, combed along the order (each vertex takes,
/// of its N directions, the one closest to its earlier neighbors' choices). Returns the number of
/// undirected vertices (they take their earlier neighbors' axis, or any tangent direction).
inline std::size_t texture_axes(const Neighborhood_graph& graph, const Direction_field& field, const Texture_order& order,
                                int which, Vector_array& axis) {
  const std::size_t n = graph.number_of_vertices();
  axis.assign(n, Vector(0, 0, 0));
  std::size_t undirected = 0;
  for (const auto v : order.order) {
    const Vector& normal = field.normal(v);
    Vector reference(0, 0, 0);
    for (const auto w : graph.neighbors(v))
      if (order.rank[w] < order.rank[v] && field.normal(w) * normal > -0.9)
        reference = reference + transport(axis[w], field.normal(w), normal);
    if (field.is_directed(v)) {
      const auto directions = field.all_directions(v);
      Vector best = directions.front();
      for (const Vector& d : directions)
        if (d * reference > best * reference) best = d;
      axis[v] = best;
    } else {
      ++undirected;
      const Vector t = tangent_unit(reference, normal);
      axis[v] = t != CGAL::NULL_VECTOR ? t : Frame(normal).e1;
    }
  }
  // The chosen one of the N: a rotation by which * 2 pi / N, the same for all.
  const double angle = 2 * M_PI * which / field.symmetry();
  if (which != 0)
    for (std::size_t v = 0; v != n; ++v) {
      const Vector side = CGAL::cross_product(field.normal(Neighborhood_graph::Vertex(v)), axis[v]);
      axis[v] = axis[v] * std::cos(angle) + side * std::sin(angle);
    }
  return undirected;
}

/// q flattened onto the tangent plane at p (its normal and the grid's x axis): the direction to q projected
/// onto the plane and scaled to the true distance, in spacings. False where q lies straight above or below p.
inline bool flatten(const Point& p, const Vector& normal, const Vector& axis, const Point& q, double spacing, Planar& out) {
  const Vector offset = q - p, tangent = project(offset, normal);
  const double tangent_length = std::sqrt(tangent.squared_length());
  if (!(tangent_length > 1e-12 * spacing)) return false;
  const double scale = std::sqrt(offset.squared_length()) / (tangent_length * spacing);
  out = {tangent * axis * scale, tangent * CGAL::cross_product(normal, axis) * scale};
  return true;
}

/// Per vertex, N * N cells (row j + r, column i + r; r = (N - 1) / 2): the neighbor whose flattened
/// position is closest to the cell within 2 spacings, or `no_cell` (and at the center).
struct Texture_grids {
  int size = 0;
  std::vector<std::uint32_t> cells;
  const std::uint32_t* of(std::size_t v) const { return cells.data() + v * std::size_t(size * size); }
};

template <class ConcurrencyTag>
Texture_grids texture_grids(const Neighborhood_graph& graph, const Point_tree& tree, const Direction_field& field,
                            const Vector_array& axis, int size, double spacing) {
  const std::size_t n = graph.number_of_vertices(), cells = std::size_t(size * size);
  const int r = size / 2;
  Texture_grids grids;
  grids.size = size;
  grids.cells.assign(n * cells, no_cell);
  const double reach = spacing * (r * std::sqrt(2.) + 2);
  // The flattened neighbors are put in buckets by their rounded position; a cell then looks at the
  // buckets around it, ring by ring, until no farther ring can hold a closer point.
  const int reach_cells = r + 2, buckets = 2 * reach_cells + 1;
  struct Flat {
    std::uint32_t vertex;
    double x, y;
  };
  for_each_block<ConcurrencyTag>(n, 256, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<std::uint32_t> found;
    std::vector<int> bucket_of, start(std::size_t(buckets * buckets + 1));
    std::vector<Flat> flat, sorted;
    for (std::size_t v = begin; v != end; ++v) {
      const Point& p = graph.point(Neighborhood_graph::Vertex(v));
      const Vector& normal = field.normal(Neighborhood_graph::Vertex(v));
      found.clear();
      tree.points_in_ball(p, reach, found);
      flat.clear();
      bucket_of.clear();
      std::fill(start.begin(), start.end(), 0);
      for (const std::uint32_t q : found) {
        Planar f;
        if (q == v || !flatten(p, normal, axis[v], graph.point(q), spacing, f)) continue;
        const long bi = std::lround(f.x) + reach_cells, bj = std::lround(f.y) + reach_cells;
        if (bi < 0 || bj < 0 || bi >= buckets || bj >= buckets) continue;
        flat.push_back({q, f.x, f.y});
        bucket_of.push_back(int(bj * buckets + bi));
        ++start[std::size_t(bucket_of.back() + 1)];
      }
      for (std::size_t b = 1; b != start.size(); ++b) start[b] += start[b - 1];
      sorted.resize(flat.size());
      {
        std::vector<int> next(start.begin(), start.end() - 1);
        for (std::size_t k = 0; k != flat.size(); ++k) sorted[std::size_t(next[std::size_t(bucket_of[k])]++)] = flat[k];
      }
      std::uint32_t* grid = grids.cells.data() + v * cells;
      for (int j = -r; j <= r; ++j)
        for (int i = -r; i <= r; ++i) {
          if (i == 0 && j == 0) continue;
          double best = 4;  // squared, in spacings: within 2
          std::uint32_t who = no_cell;
          for (int ring = 0; ring <= 2; ++ring) {
            if (ring > 0 && who != no_cell && best <= (ring - 0.5) * (ring - 0.5)) break;  // the ring is farther
            for (int bj = j - ring; bj <= j + ring; ++bj)
              for (int bi = i - ring; bi <= i + ring; ++bi) {
                if (std::max(std::abs(bi - i), std::abs(bj - j)) != ring) continue;
                const int b = (bj + reach_cells) * buckets + bi + reach_cells;
                for (int k = start[std::size_t(b)]; k != start[std::size_t(b) + 1]; ++k) {
                  const Flat& f = sorted[std::size_t(k)];
                  const double d2 = (f.x - i) * (f.x - i) + (f.y - j) * (f.y - j);
                  if (d2 < best || (d2 == best && f.vertex < who)) best = d2, who = f.vertex;
                }
              }
          }
          grid[(j + r) * size + i + r] = who;
        }
    }
  });
  return grids;
}

/// The assigned cells of one grid, with the colors of their neighbors' pixels.
inline void grid_cells(const Exemplar_torus& exemplar, const std::uint32_t* cells, int size,
                       const std::vector<std::uint32_t>& source, std::vector<Grid_cell>& out) {
  out.clear();
  const int r = size / 2;
  for (int c = 0; c != size * size; ++c)
    if (cells[c] != no_cell) out.push_back({exemplar.cell_offset(c % size - r, c / size - r), exemplar.color(source[cells[c]])});
}

/// Draws one of `count` windows with likelihood exp(-(E - E_min) / (2 sigma^2)), u uniform in [0, 1).
inline std::size_t draw_window(const float* errors, std::size_t count, double sigma, double u, float& chosen_error) {
  const float lowest = *std::min_element(errors, errors + count);
  const double scale = 1 / (2 * sigma * sigma), negligible = 40;  // e^-40: below double's resolution of the sum
  double total = 0;
  for (std::size_t k = 0; k != count; ++k) {
    const double x = (double(errors[k]) - lowest) * scale;
    if (x < negligible) total += std::exp(-x);
  }
  double target = u * total;
  std::size_t last = 0;
  for (std::size_t k = 0; k != count; ++k) {
    const double x = (double(errors[k]) - lowest) * scale;
    if (x >= negligible) continue;
    last = k;
    target -= std::exp(-x);
    if (target < 0) break;
  }
  chosen_error = errors[last];
  return last;
}

/// The indices of the 8 cells around the center of an N x N grid.
inline std::array<int, 8> near_cells(int size) {
  const int center = (size / 2) * (size + 1);
  return {center - size - 1, center - size, center - size + 1, center - 1, center + 1, center + size - 1, center + size, center + size + 1};
}

/// What one choice needs, shared by the passes.
struct Texture_chooser {
  const Exemplar_torus& exemplar;
  const std::vector<std::uint32_t>* similar;  ///< k-coherence sets, or null: exhaustive search
  int similar_count, size;
  double sigma;
  std::uint64_t seed;

  /// The new pixel of vertex v from its grid's cells (`source` holds the neighbors' pixels); `own`, if not
  /// no_cell, is v's current pixel, a candidate too. Scratch vectors are the caller's (one per thread).
  template <class ConcurrencyTag>
  std::uint32_t choose(std::size_t v, int pass, const std::uint32_t* cells, const std::vector<std::uint32_t>& source,
                       std::uint32_t own, std::vector<Grid_cell>& grid, std::vector<std::uint32_t>& candidates,
                       std::vector<float>& errors, std::vector<std::uint32_t>& stamp, float& error,
                       std::size_t& compared) const {
    const double u = texture_uniform(seed, std::uint64_t(pass), v);
    grid_cells(exemplar, cells, size, source, grid);
    if (grid.empty()) {
      error = 0;
      return std::uint32_t(std::min(exemplar.pixels() - 1, std::size_t(u * double(exemplar.pixels()))));
    }
    if (!similar) {
      exemplar.all_window_errors<ConcurrencyTag>(grid, errors);
      compared += errors.size();
      return std::uint32_t(draw_window(errors.data(), errors.size(), sigma, u, error));
    }
    // k-coherence: the windows the neighbors' pixels imply, and those most like them.
    candidates.clear();
    const std::uint32_t mark = std::uint32_t(v + 1);  // stamp: each vertex marks its own candidates
    const auto add = [&](std::uint32_t p) {
      if (stamp[p] != mark) stamp[p] = mark, candidates.push_back(p);
    };
    if (own != no_cell) add(own);
    // From the 8 cells around the center (Lefebvre and Hoppe's choice; farther cells seldom propose a
    // window the near ones do not), or from all cells where those are empty.
    const int r = size / 2;
    const bool near_empty = std::all_of(near_cells(size).begin(), near_cells(size).end(), [&](int c) { return cells[c] == no_cell; });
    for (int c = 0; c != size * size; ++c) {
      if (cells[c] == no_cell) continue;
      const int i = c % size - r, j = c / size - r;
      if (!near_empty && (std::abs(i) > 1 || std::abs(j) > 1)) continue;
      const std::uint32_t q = source[cells[c]];
      const std::uint32_t implied = exemplar.pixel(int(q % std::uint32_t(exemplar.width())) - i,
                                                   int(q / std::uint32_t(exemplar.width())) + j);
      add(implied);
      for (int m = 0; m != similar_count; ++m) add((*similar)[std::size_t(implied) * std::size_t(similar_count) + std::size_t(m)]);
    }
    errors.resize(candidates.size());
    for (std::size_t k = 0; k != candidates.size(); ++k) errors[k] = exemplar.window_error(grid, candidates[k]);
    compared += candidates.size();
    return candidates[draw_window(errors.data(), errors.size(), sigma, u, error)];
  }
};

}  // namespace internal

/// The default texel spacing, in average spacings of the points: about four points per cell. At one
/// spacing the cells outnumber the points and share them, and the grids blur the texture: stripes of
/// 4 texels on 20k plane samples matched the exemplar with a mean error of 0.040 there, 0.021 at two.
constexpr double default_texel_spacings = 2;

/// Synthesizes the texture; see the header comment for the method and the named parameters:
///   \cgalParamNBegin{texture_neighborhood} N, odd, 3 to 31; default 7 \cgalParamNEnd
///   \cgalParamNBegin{texel_spacing} the grid spacing; default `default_texel_spacings` average spacings \cgalParamNEnd
///   \cgalParamNBegin{texture_direction} which of the field's N directions is the texture's x axis; default 0 \cgalParamNEnd
///   \cgalParamNBegin{texture_search} `Texture_search::accelerated` (default) or `exhaustive` \cgalParamNEnd
///   \cgalParamNBegin{refinement_passes} default 2 with the accelerated search, 0 with the exhaustive one \cgalParamNEnd
///   \cgalParamNBegin{coherence_candidates} similar windows per k-coherence candidate; default 4 \cgalParamNEnd
///   \cgalParamNBegin{color_deviation} sigma of the likelihood, in the color range; default 0.02 \cgalParamNEnd
///   \cgalParamNBegin{random_seed} default 0 \cgalParamNEnd
/// Throws `Invalid_input` for an empty exemplar, a field of another size than the graph, or a parameter
/// out of its range.
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class NamedParameters = parameters::Default_named_parameters>
Texture_result synthesize_texture(const Neighborhood_graph& graph, const Direction_field& field, const IO::Image& exemplar,
                                  const NamedParameters& np = parameters::default_values()) {
  using parameters::value_or;
  const std::size_t n = graph.number_of_vertices();
  if (field.size() != n) throw Invalid_input("synthesize_texture: the field has " + std::to_string(field.size()) +
                                             " vertices, the graph " + std::to_string(n));
  const int size = value_or(np, internal_np::texture_neighborhood, 7);
  if (size < 3 || size > 31 || size % 2 == 0)
    throw Invalid_input("texture_neighborhood must be odd, from 3 to 31, not " + std::to_string(size));
  const int which = value_or(np, internal_np::texture_direction, 0);
  if (which < 0 || which >= field.symmetry())
    throw Invalid_input("texture_direction must be from 0 to " + std::to_string(field.symmetry() - 1) + " for a field of symmetry " +
                        std::to_string(field.symmetry()) + ", not " + std::to_string(which));
  const Texture_search search = value_or(np, internal_np::texture_search, Texture_search::accelerated);
  const int passes = value_or(np, internal_np::refinement_passes, search == Texture_search::accelerated ? 2 : 0);
  if (passes < 0 || passes > 100) throw Invalid_input("refinement_passes must be from 0 to 100, not " + std::to_string(passes));
  const int similar_count = value_or(np, internal_np::coherence_candidates, 4);
  if (similar_count < 0 || similar_count > 64)
    throw Invalid_input("coherence_candidates must be from 0 to 64, not " + std::to_string(similar_count));
  const double sigma = value_or(np, internal_np::color_deviation, 0.02);
  if (!(sigma > 0 && sigma <= 1)) throw Invalid_input("color_deviation must be in (0, 1], not " + std::to_string(sigma));
  const std::uint64_t seed = value_or(np, CGAL::internal_np::random_seed, 0u);
  const internal::Exemplar_torus torus(exemplar, size / 2);

  Texture_result result;
  result.neighborhood = size;
  result.passes = 1 + passes;
  result.texel_spacing = value_or(np, internal_np::texel_spacing, 0.);
  if (n == 0) return result;
  const internal::Point_tree tree(graph.points(), ConcurrencyTag());
  if (result.texel_spacing == 0)
    result.texel_spacing = default_texel_spacings * internal::average_spacing<ConcurrencyTag>(graph.points(), tree);
  if (!(result.texel_spacing > 0 && std::isfinite(result.texel_spacing)))
    throw Invalid_input("texel_spacing must be positive and finite, not " + std::to_string(result.texel_spacing));

  const auto start = std::chrono::steady_clock::now();
  const auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  const internal::Texture_order order = internal::texture_order(graph, tree, (size / 2) * result.texel_spacing, seed);
  result.seeds = order.seeds;
  result.undirected = internal::texture_axes(graph, field, order, which, result.axis);
  const auto grids = internal::texture_grids<ConcurrencyTag>(graph, tree, field, result.axis, size, result.texel_spacing);
  std::vector<std::uint32_t> similar;
  if (search == Texture_search::accelerated) similar = internal::similarity_sets<ConcurrencyTag>(torus, size / 2, similar_count);
  const internal::Texture_chooser chooser{torus, search == Texture_search::accelerated ? &similar : nullptr, similar_count, size,
                                          sigma, seed};

  result.setup_seconds = seconds_since(start);
  const auto search_start = std::chrono::steady_clock::now();

  // The first pass, in order: each seed patch is a copy of the window at a random pixel, laid out in its
  // center's grid (a single seed point would give its first neighbors grids of one color, and the texture
  // can lock into that color); then each vertex sees the ones before it.
  result.source.assign(n, internal::no_cell);
  result.matching_error.assign(n, 0.f);
  {
    std::vector<internal::Grid_cell> grid;
    std::vector<std::uint32_t> candidates, stamp(torus.pixels(), 0), causal(std::size_t(size * size));
    std::vector<float> errors;
    for (const auto v : order.order) {
      const std::uint32_t center = order.patch_center[v];
      if (center == v) {
        const double u = internal::texture_uniform(seed, 0, v);
        result.source[v] = std::uint32_t(std::min(torus.pixels() - 1, std::size_t(u * double(torus.pixels()))));
        ++result.random_choices;
      } else if (center != internal::no_cell) {
        internal::Planar f{0, 0};
        internal::flatten(graph.point(center), field.normal(center), result.axis[center], graph.point(v), result.texel_spacing, f);
        const auto width = std::uint32_t(torus.width());
        result.source[v] = torus.pixel(int(result.source[center] % width) + int(std::lround(f.x)),
                                       int(result.source[center] / width) - int(std::lround(f.y)));
      } else {
        // What the first pass sees: the cells whose closest point is colored already. (Filling every cell
        // from the closest colored point would carry the front's colors 2 spacings ahead of it, and a
        // texture so extrapolated matches best by going on unchanged: stripes widened without end.)
        const std::uint32_t* all = grids.of(v);
        for (int c = 0; c != size * size; ++c)
          causal[std::size_t(c)] = all[c] != internal::no_cell && order.rank[all[c]] < order.rank[v] ? all[c] : internal::no_cell;
        if (std::all_of(causal.begin(), causal.end(), [](std::uint32_t c) { return c == internal::no_cell; })) ++result.random_choices;
        result.source[v] = chooser.choose<ConcurrencyTag>(v, 0, causal.data(), result.source, internal::no_cell, grid, candidates, errors,
                                                          stamp, result.matching_error[v], result.windows_compared);
      }
    }
  }
  // Refinement: every vertex again, with all its neighbors as the previous pass left them.
  for (int pass = 1; pass <= passes; ++pass) {
    std::vector<std::uint32_t> next(n);
    std::vector<std::size_t> compared((n + 255) / 256, 0);
    internal::for_each_block<ConcurrencyTag>(n, 256, [&](std::size_t b, std::size_t begin, std::size_t end) {
      std::vector<internal::Grid_cell> grid;
      std::vector<std::uint32_t> candidates, stamp(torus.pixels(), 0);
      std::vector<float> errors;
      for (std::size_t v = begin; v != end; ++v)
        next[v] = chooser.choose<CGAL::Sequential_tag>(v, pass, grids.of(v), result.source, result.source[v], grid,
                                                       candidates, errors, stamp, result.matching_error[v], compared[b]);
    });
    for (const std::size_t c : compared) result.windows_compared += c;
    result.source.swap(next);
  }
  result.search_seconds = seconds_since(search_start);
  result.color.resize(n);
  for (std::size_t v = 0; v != n; ++v) {
    const std::uint8_t* c = exemplar.pixel(int(result.source[v] % std::uint32_t(exemplar.width)),
                                           int(result.source[v] / std::uint32_t(exemplar.width)));
    result.color[v] = {c[0], c[1], c[2]};
  }
  return result;
}

/// Per vertex, min over every exemplar window of E for the vertex's whole grid (every neighbor colored as in
/// `texture`, the center left out): 0 where the neighborhood is a copy of part of the exemplar. The grids
/// are those of `texture` (its axes, spacing and N). Costs one exhaustive search per vertex.
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag>
std::vector<float> texture_matching_error(const Neighborhood_graph& graph, const Direction_field& field,
                                          const IO::Image& exemplar, const Texture_result& texture) {
  const std::size_t n = graph.number_of_vertices();
  if (texture.source.size() != n || texture.axis.size() != n || field.size() != n)
    throw Invalid_input("texture_matching_error: the texture, the field and the graph differ in size");
  const internal::Exemplar_torus torus(exemplar, texture.neighborhood / 2);
  const internal::Point_tree tree(graph.points(), ConcurrencyTag());
  const auto grids = internal::texture_grids<ConcurrencyTag>(graph, tree, field, texture.axis, texture.neighborhood,
                                                             texture.texel_spacing);
  std::vector<float> out(n, 0.f);
  internal::for_each_block<ConcurrencyTag>(n, 64, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<internal::Grid_cell> grid;
    std::vector<float> errors;
    for (std::size_t v = begin; v != end; ++v) {
      internal::grid_cells(torus, grids.of(v), texture.neighborhood, texture.source, grid);
      if (grid.empty()) continue;
      torus.all_window_errors<CGAL::Sequential_tag>(grid, errors);
      out[v] = *std::min_element(errors.begin(), errors.end());
    }
  });
  return out;
}

}  // namespace dirfield

#endif  // DIRFIELD_SYNTHESIZE_TEXTURE_H
