// Internal: one texture synthesis choice: a vertex's grid against the exemplar's windows (all of them, or
// k-coherence candidates), and the draw among them.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_TEXTURE_CHOICE_H
#define DIRFIELD_INTERNAL_TEXTURE_CHOICE_H

#include <dirfield/internal/texture/Exemplar_torus.h>
#include <dirfield/internal/texture/similarity_sets.h>
#include <dirfield/internal/texture/texture_grids.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace dirfield {
namespace internal {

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

/// The assigned cells of one grid, with the colors of their neighbors' pixels.
inline void grid_cells(const Exemplar_torus& exemplar, const std::uint32_t* cells, int size,
                       const std::vector<std::uint32_t>& source, std::vector<Grid_cell>& out) {
  out.clear();
  const int r = size / 2;
  for (int j = -r; j <= r; ++j)
    for (int i = -r; i <= r; ++i, ++cells)
      if (*cells != no_cell) out.push_back({exemplar.color(source[*cells]), exemplar.cell_offset(i, j)});
}

/// Draws one of `count` windows with likelihood exp(-(E - E_min) / (2 sigma^2)), u uniform in [0, 1);
/// `weights` is scratch space.
inline std::size_t draw_window(const float* errors, std::size_t count, double sigma, double u, std::vector<float>& weights,
                               float& chosen_error) {
  const float lowest = *std::min_element(errors, errors + count);
  const float scale = float(1 / (2 * sigma * sigma)), negligible = 40;  // e^-40: below double's resolution of the sum
  weights.resize(count);
  // In Eigen's vector operations: std::exp in a loop does not vectorize, Eigen's exp does.
  Eigen::Map<Eigen::ArrayXf> x(weights.data(), Eigen::Index(count));
  x = (Eigen::Map<const Eigen::ArrayXf>(errors, Eigen::Index(count)) - lowest) * scale;
  x = (x < negligible).select((-x.min(negligible)).exp(), 0.f);
  const float* w = weights.data();
  double total = 0;
  for (std::size_t k = 0; k != count; ++k) total += double(w[k]);
  double target = u * total;
  std::size_t last = 0;
  for (std::size_t k = 0; k != count; ++k) {
    if (w[k] == 0) continue;
    last = k;
    target -= double(w[k]);
    if (target < 0) break;
  }
  chosen_error = errors[last];
  return last;
}

/// The same grid packed for `Exemplar_torus::window_error`.
inline void pack_grid(const Exemplar_torus& exemplar, const std::uint32_t* cells, int size, const std::vector<std::uint32_t>& source,
                      Packed_grid& out) {
  exemplar.pack(size, [&](int c) { return cells[c] == no_cell ? Exemplar_torus::no_pixel : source[cells[c]]; }, out);
}

/// The indices of the 8 cells around the center of an N x N grid.
inline std::array<int, 8> near_cells(int size) {
  const int center = (size / 2) * (size + 1);
  return {center - size - 1, center - size, center - size + 1, center - 1, center + 1, center + size - 1, center + size, center + size + 1};
}

/// One thread's scratch space for its choices.
struct Choice_scratch {
  std::vector<Grid_cell> grid;
  Packed_grid packed;
  std::vector<std::uint32_t> candidates, found;
  std::vector<float> errors;
  std::vector<float> weights;
  std::vector<std::uint32_t> stamp;   ///< per exemplar pixel: the last vertex that made it a candidate, plus 1
  std::vector<std::uint32_t> causal;  ///< the first pass's grid: the cells seen so far
  std::size_t searches = 0;           ///< choices that searched the whole exemplar
  std::size_t compared = 0;           ///< windows compared
  std::size_t random_choices = 0;     ///< choices with no colored neighbor in reach
  explicit Choice_scratch(std::size_t pixels) : stamp(pixels, 0) {}
};

/// What one choice needs, shared by the passes.
struct Texture_chooser {
  const Exemplar_torus& exemplar;
  const Similarity_sets* similar;  ///< k-coherence sets, or null: exhaustive search
  const Window_pca* pca;           ///< with k-coherence: the search of the whole exemplar
  int similar_count;               ///< similar windows per k-coherence candidate
  int searched_count;              ///< windows the search adds
  double search_threshold;         ///< the first pass searches where no candidate's error is below this
  int size;
  double sigma;
  std::uint64_t seed;

  /// The new pixel of vertex v from its grid's cells (`source` holds the neighbors' pixels); `own`, if not
  /// no_cell, is v's current pixel, a candidate too.
  template <class ConcurrencyTag>
  std::uint32_t choose(std::size_t v, int pass, const std::uint32_t* cells, const std::vector<std::uint32_t>& source,
                       std::uint32_t own, Choice_scratch& scratch, float& error) const {
    auto& grid = scratch.grid;
    auto& packed = scratch.packed;
    auto& candidates = scratch.candidates;
    auto& errors = scratch.errors;
    auto& stamp = scratch.stamp;
    const double u = texture_uniform(seed, std::uint64_t(pass), v);
    if (std::all_of(cells, cells + size * size, [](std::uint32_t c) { return c == no_cell; })) {
      ++scratch.random_choices;
      error = 0;
      return exemplar.random_pixel(u);
    }
    if (!similar) {
      grid_cells(exemplar, cells, size, source, grid);
      exemplar.all_window_errors<ConcurrencyTag>(grid, errors);
      scratch.compared += errors.size();
      return std::uint32_t(draw_window(errors.data(), errors.size(), sigma, u, scratch.weights, error));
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
    const auto near = near_cells(size);
    const bool near_empty = std::all_of(near.begin(), near.end(), [&](int c) { return cells[c] == no_cell; });
    for (int j = -r; j <= r; ++j)
      for (int i = -r; i <= r; ++i) {
        if (!near_empty && (std::abs(i) > 1 || std::abs(j) > 1)) continue;
        const std::uint32_t cell = cells[(j + r) * size + i + r];
        if (cell == no_cell) continue;
        const std::uint32_t implied = exemplar.offset_pixel(source[cell], -i, j);
        add(implied);
        for (int m = 0; m != similar_count; ++m) add(similar->of(implied)[m]);
      }
    pack_grid(exemplar, cells, size, source, packed);
    errors.resize(candidates.size());
    for (std::size_t k = 0; k != candidates.size(); ++k) errors[k] = exemplar.window_error(packed, candidates[k]);
    // Where none of them fits (in the first pass, whose grids hold only the cells seen so far), the windows
    // nearest the grid too (its empty cells estimated from the others, Window_pca::project): k-coherence
    // alone can only continue the patches around it, and one misfit is copied on by the vertices after it.
    if (pass == 0 && searched_count > 0 && *std::min_element(errors.begin(), errors.end()) > search_threshold) {
      grid_cells(exemplar, cells, size, source, grid);
      std::size_t next = 0;  // grid holds the assigned cells in order
      const auto point = pca->project([&](int c) { return cells[c] == no_cell ? nullptr : &grid[next++].color; });
      ++scratch.searches;
      auto& found = scratch.found;
      found.clear();
      pca->nearest(point, std::size_t(searched_count), std::size_t(searched_count), search_approximation, [&](std::uint32_t p) { return stamp[p] != mark; }, found);
      for (const std::uint32_t p : found) stamp[p] = mark, candidates.push_back(p), errors.push_back(exemplar.window_error(packed, p));
    }
    scratch.compared += candidates.size();
    return candidates[draw_window(errors.data(), errors.size(), sigma, u, scratch.weights, error)];
  }
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_TEXTURE_CHOICE_H
