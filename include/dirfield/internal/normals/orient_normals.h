// Internal: a globally consistent orientation of unoriented normals, the default of estimate_normals.
//
// Three steps, in the points' spatial order:
//  1. the consistency energy of internal/normals/orientation_hierarchy.h, maximized by its cluster hierarchy: the
//     relative signs, up to one sign per connected part of the k-nearest graph;
//  2. each part's sign by the divergence theorem (its normals' flux of the position is three times the
//     volume it encloses, positive when they point out), or, for an open and nearly flat part, up;
//  3. the winding-number test on closed parts (internal/normals/winding_number.h): on a closed surface with outward
//     normals the principal-value winding number is 1/2 at every sample, -1/2 where a region is inside
//     out. The local energy can be misled where two sheets nearly touch (a tail against a leg), closer
//     than the sampling, and flip a whole limb; the winding number sees the limb inside out.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_ORIENT_NORMALS_H
#define DIRFIELD_INTERNAL_ORIENT_NORMALS_H

#include <dirfield/internal/kernel.h>
#include <dirfield/internal/normals/orientation_hierarchy.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/internal/normals/winding_number.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace dirfield {
namespace internal {

/// Gives each part (`part[i]`, `parts` of them) its outward sign by the divergence theorem: the flux of the
/// position through a closed surface, sum_i a_i (p_i - c) . n_i, is three times its volume, positive with
/// outward normals. Where a part barely encloses anything (|flux| under 5% of sum_i a_i |p_i - c|, an open
/// and nearly flat scan), its normals are made to point up on the whole (sum_i a_i n_i . z > 0).
inline void outward_parts(const Point_array& points, const std::vector<double>& area, const std::vector<std::uint32_t>& part,
                          std::size_t parts, Vector_array& normals) {
  const std::size_t n = points.size();
  std::vector<double> weight(parts, 0), flux(parts, 0), spread(parts, 0), up(parts, 0);
  std::vector<Vector> centroid(parts, Vector(0, 0, 0));
  for (std::size_t i = 0; i != n; ++i) {
    weight[part[i]] += area[i];
    centroid[part[i]] = centroid[part[i]] + area[i] * (points[i] - CGAL::ORIGIN);
  }
  for (std::size_t p = 0; p != parts; ++p)
    if (weight[p] > 0) centroid[p] = centroid[p] / weight[p];
  for (std::size_t i = 0; i != n; ++i) {
    const Vector r = points[i] - CGAL::ORIGIN - centroid[part[i]];
    flux[part[i]] += area[i] * (r * normals[i]);
    spread[part[i]] += area[i] * std::sqrt(r.squared_length());
    up[part[i]] += area[i] * normals[i].z();
  }
  for (std::size_t i = 0; i != n; ++i) {
    const std::size_t p = part[i];
    if (std::abs(flux[p]) >= 0.05 * spread[p] ? flux[p] < 0 : up[p] < 0) normals[i] = -normals[i];
  }
}

/// The mean principal-value winding number over at most `samples_per_cluster` samples of each cluster
/// (`cluster[i]` for each point, `clusters` of them), the points' areas and normals as they are now.
template <class ConcurrencyTag>
std::vector<double> mean_winding_numbers(const Point_array& points, const Vector_array& normals,
                                         const std::vector<double>& area, const std::vector<double>& softening,
                                         const std::vector<std::uint32_t>& cluster, std::size_t clusters,
                                         std::size_t samples_per_cluster) {
  const std::size_t n = points.size();
  Vector_array moment(n);
  for (std::size_t i = 0; i != n; ++i) moment[i] = area[i] * normals[i];
  std::vector<std::uint32_t> all(n);
  std::iota(all.begin(), all.end(), 0u);
  const Winding_number_forest whole(points, moment, softening, all, {0, n});
  // Each cluster's members, and from them evenly spread samples.
  std::vector<std::size_t> begin(clusters + 1, 0);
  for (std::uint32_t c : cluster) ++begin[c + 1];
  std::partial_sum(begin.begin(), begin.end(), begin.begin());
  std::vector<std::uint32_t> members(n);
  std::vector<std::size_t> fill(begin.begin(), begin.end() - 1);
  for (std::uint32_t i = 0; i != n; ++i) members[fill[cluster[i]]++] = i;
  std::vector<double> mean(clusters, 0);
  for_each_index<ConcurrencyTag>(clusters, [&](std::size_t X) {
    const std::size_t size = begin[X + 1] - begin[X];
    const std::size_t step = std::max<std::size_t>(1, (size + samples_per_cluster - 1) / samples_per_cluster);
    std::size_t count = 0;
    for (std::size_t s = begin[X]; s < begin[X + 1]; s += step, ++count) {
      const std::uint32_t i = members[s];
      mean[X] += whole.at(points[i], 0, i);
    }
    if (count) mean[X] /= double(count);
  });
  return mean;
}

/// Whether each part (a cluster of the coarsest level) is closed: most of its samples' winding numbers
/// are near +-1/2, as on a closed surface, where an open surface's stay nearer 0.
template <class ConcurrencyTag>
std::vector<char> closed_parts(const Point_array& points, const Vector_array& normals, const std::vector<double>& area,
                               const std::vector<double>& softening, const std::vector<std::uint32_t>& part,
                               std::size_t parts, std::size_t samples_per_part = 512) {
  // One cluster per sample: the mean is the sample's own value.
  const std::size_t n = points.size();
  std::vector<std::size_t> size(parts, 0);
  for (std::uint32_t p : part) ++size[p];
  std::vector<std::size_t> seen(parts, 0);
  std::vector<std::uint32_t> sample_of(n, 0), owner;  // samples numbered from 1; 0: not a sample
  std::vector<std::uint32_t> cluster(n, 0);
  std::uint32_t samples = 0;
  for (std::uint32_t i = 0; i != n; ++i) {
    const std::size_t step = std::max<std::size_t>(1, (size[part[i]] + samples_per_part - 1) / samples_per_part);
    if (seen[part[i]]++ % step == 0) {
      cluster[i] = ++samples;
      owner.push_back(part[i]);
    }
  }
  const std::vector<double> w = mean_winding_numbers<ConcurrencyTag>(points, normals, area, softening, cluster,
                                                                     samples + 1, 1);
  std::vector<std::size_t> near_half(parts, 0), count(parts, 0);
  for (std::uint32_t s = 1; s <= samples; ++s) {
    ++count[owner[s - 1]];
    near_half[owner[s - 1]] += std::abs(std::abs(w[s]) - 0.5) < 0.2;
  }
  std::vector<char> closed(parts, 0);
  for (std::size_t p = 0; p != parts; ++p) closed[p] = 4 * near_half[p] >= 3 * count[p];
  return closed;
}

/// The winding-number test on the clusters of the coarse levels of a closed part: its principal-value
/// winding number is 1/2 at every sample with outward normals and -1/2 with inward ones, so a cluster
/// whose samples average below 0 is inside out (a limb flipped by the local energy, which near-contact
/// sheets can mislead). Levels from the coarsest down to clusters of `min_points` points on average, each
/// cluster judged on at most `samples_per_cluster` samples with the flips of the coarser levels made.
/// Flips `normals` in place; returns the clusters flipped.
template <class ConcurrencyTag>
std::size_t winding_number_flips(const std::vector<Orientation_level>& levels, const Point_array& points,
                                 Vector_array& normals, const std::vector<double>& area,
                                 const std::vector<double>& softening, const std::vector<char>& closed,
                                 std::size_t min_points = 32, std::size_t samples_per_cluster = 64) {
  const std::size_t n = points.size();
  const std::vector<std::uint32_t> part = clusters_at(levels, levels.size() - 1);
  std::size_t flips = 0;
  for (std::size_t l = levels.size() - 1; l-- > 0;) {
    const std::size_t clusters = levels[l].graph.clusters();
    if (clusters * min_points > n) break;
    const std::vector<std::uint32_t> cluster = clusters_at(levels, l);
    const std::vector<double> w = mean_winding_numbers<ConcurrencyTag>(points, normals, area, softening, cluster,
                                                                       clusters, samples_per_cluster);
    std::vector<char> flip(clusters, 0);
    for (std::size_t i = 0; i != n; ++i) flip[cluster[i]] = closed[part[i]] && w[cluster[i]] < 0;
    for (std::size_t i = 0; i != n; ++i)
      if (flip[cluster[i]]) normals[i] = -normals[i];
    flips += std::size_t(std::count(flip.begin(), flip.end(), 1));
  }
  return flips;
}

/// What the global orientation found.
struct Orientation_report {
  std::size_t parts = 0;          ///< connected parts of the k-nearest graph, each given its own sign
  std::size_t closed_parts = 0;   ///< those the winding-number test judged closed
  std::size_t inside_out = 0;     ///< clusters of closed parts turned by the winding-number test
  std::size_t lone_points = 0;    ///< points turned to agree with their neighbors
};

/// Turns the points whose normal opposes those of all their neighbors but at most one in ten: a point
/// floating off the sheet it was fitted to looks, to the dipole score, like a second sheet facing it;
/// a point of a real second sheet has neighbors on its own sheet too.
inline std::size_t turn_lone_points(const Neighbor_table& table, Vector_array& normals) {
  std::vector<std::uint32_t> lone;
  for (std::uint32_t i = 0; i != normals.size(); ++i) {
    unsigned opposed = 0, others = 0;
    for (const std::uint32_t* j = table.begin(i); j != table.end(i); ++j)
      if (*j != i) ++others, opposed += normals[*j] * normals[i] < 0;
    if (others > 0 && 10 * opposed >= 9 * others) lone.push_back(i);
  }
  for (const std::uint32_t i : lone) normals[i] = -normals[i];
  return lone.size();
}

/// Orients `normals` (unit, unoriented) of `points`, both in spatial order, with `table` their k nearest
/// neighbors and `spacing` the mean distance to them; `noisy` when the noise along the normals is as large
/// as half the spacing (then displacements between neighbors are noise, and only the normals are compared).
template <class ConcurrencyTag>
Orientation_report orient_globally(const Point_array& points, const Neighbor_table& table,
                                   const std::vector<double>& spacing, bool noisy, Vector_array& normals) {
  const std::size_t n = points.size();
  std::vector<double> area(n), softening(n);
  for (std::size_t i = 0; i != n; ++i) {
    // The mean distance to k uniform neighbors in a disc is 2/3 of its radius: the disc of k + 1 points.
    area[i] = 2.25 * M_PI * spacing[i] * spacing[i] / (table.k + 1);
    softening[i] = 0.25 * spacing[i] * spacing[i];
  }
  const std::vector<Orientation_level> levels = orientation_hierarchy<ConcurrencyTag>(points, normals, table, spacing, noisy);
  const std::vector<signed char> sign = consistent_signs(levels);
  for (std::size_t i = 0; i != n; ++i) normals[i] = normals[i] * double(sign[i]);

  Orientation_report report;
  const std::vector<std::uint32_t> part = clusters_at(levels, levels.size() - 1);
  report.parts = levels.back().graph.clusters();
  outward_parts(points, area, part, report.parts, normals);
  const std::vector<char> closed = closed_parts<ConcurrencyTag>(points, normals, area, softening, part, report.parts);
  report.closed_parts = std::size_t(std::count(closed.begin(), closed.end(), 1));
  if (report.closed_parts > 0)
    report.inside_out = winding_number_flips<ConcurrencyTag>(levels, points, normals, area, softening, closed);
  report.lone_points = turn_lone_points(table, normals);
  return report;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_ORIENT_NORMALS_H
