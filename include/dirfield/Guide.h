// dirfield: a guide field, "the discrepancy to user defined or surface features" of the paper.
//
// A guide is a direction per vertex (graph order; zero where it has none), a confidence per vertex in [0, 1]
// and its own symmetry: 1 for a vector guide (harmonic guidance), 2 for a line guide (principal curvature
// directions, which have no sign). It is used three times:
//  - `initialize_directions(..., np.guide(g))` gives every point with no direction yet the guide's (the
//    wavefront then has nothing left to do). A line guide cannot orient a vector field (N = 1): there it only
//    acts in relaxation.
//  - `relax_directions(..., np.guide(g).guide_weight(w))` adds to every update the guide's direction with
//    weight w times the confidence times the point's total neighbor weight, so that w is a dial between
//    smoothness (w = 0) and following the guide (w large).
//  - `smoothest_field(..., np.guide(g).guide_weight(w))` adds the guide as a soft term with the same weight.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_GUIDE_H
#define DIRFIELD_GUIDE_H

#include <dirfield/internal/kernel.h>

namespace dirfield {

/// A guide field: a direction and a confidence per vertex, in graph order, with its own symmetry. It fills
/// undirected points in `initialize_directions` and pulls the field toward it in `relax_directions`.
struct Guide {
  Vector_array direction;          ///< per vertex: a unit tangent vector, or zero
  Large_vector<float> confidence;  ///< per vertex in [0, 1]; empty means 1 everywhere
  int symmetry = 1;                          ///< 1: a vector guide; 2: a line guide

  Guide() = default;
  // Move-only: as a named parameter a guide is then held by reference, never copied along the chain.
  /// Moves a guide.
  Guide(Guide&&) = default;
  /// Move-assigns a guide. \returns `*this`
  Guide& operator=(Guide&&) = default;
  Guide(const Guide&) = delete;
  Guide& operator=(const Guide&) = delete;

  /// \param v a vertex \pre `v < direction.size()`, and `confidence` is empty or as long as `direction`
  /// \returns the confidence of `v`, in [0, 1] (1 if `confidence` is empty)
  double confidence_of(std::size_t v) const { return confidence.empty() ? 1. : double(confidence[v]); }
  /// \param v a vertex \pre `v < direction.size()`
  /// \returns whether the guide has a direction (a nonzero one) at `v`
  bool has_direction(std::size_t v) const { return direction[v] != CGAL::NULL_VECTOR; }
};

/// The default guide weight of relaxation.
constexpr double default_guide_weight = 1;

}  // namespace dirfield

#endif  // DIRFIELD_GUIDE_H
