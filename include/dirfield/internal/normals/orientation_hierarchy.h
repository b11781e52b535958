// Internal: the consistency energy of normal orientations and its optimization by a hierarchy of clusters.
//
// Two points with unit normals u_i, u_j and displacement r = |r| r_hat are scored by the interaction of
// two dipoles, the kernel of the winding number's gradient (in units of their spacing h):
//     c_ij = h^3 (u_i . u_j - 3 (u_i . r_hat)(u_j . r_hat)) / |r|^3,
// positive when giving both normals the same sign is consistent. It is positive for any two points of a
// circle (or of a dihedral corner) with both normals outward, and for the two facing sides of a thin
// part, where the spanning tree's weight |u_i . u_j| takes the facing sides for one sheet and flips one.
// The orientation maximizes E(s) = sum over k-nearest pairs of c_ij s_i s_j, s_i = +-1, in two passes.
// Upward, Boruvka's agglomeration on aggregated evidence: each cluster joins the neighbor cluster it is
// most strongly coupled to, with the sign of that coupling, and the couplings between the new clusters
// are the sums of their members' (so two big clusters are joined by all of their shared border, not by one
// edge). Downward, from the coarsest clusters to the points, each cluster is flipped where that raises E
// (a multilevel local search: every flip raises E, so it ends).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_ORIENTATION_HIERARCHY_H
#define DIRFIELD_INTERNAL_ORIENTATION_HIERARCHY_H

#include <dirfield/internal/kernel.h>
#include <dirfield/internal/parallel.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace dirfield {
namespace internal {

/// The k nearest other points of every point, k per point (a shorter list is padded with the point itself).
struct Neighbor_table {
  unsigned k = 0;
  Index_array ids;  // n * k
  const std::uint32_t* begin(std::size_t i) const { return ids.data() + i * k; }
  const std::uint32_t* end(std::size_t i) const { return ids.data() + (i + 1) * k; }
};

/// The dipole consistency of unit normals `ui` at `pi` and `uj` at `pj`, with `h2` the squared length under
/// which distances are not told apart (repeated points).
inline double dipole_consistency(const Point& pi, const Vector& ui, const Point& pj, const Vector& uj, double h2) {
  const Vector r = pj - pi;
  const double r2 = r.squared_length() + h2;
  return (ui * uj * r2 - 3 * (ui * r) * (uj * r)) / (r2 * r2 * std::sqrt(r2));
}

/// The consistency of the two normals alone, for scans noisier than their spacing, where displacements
/// between neighbors are noise: u_i . u_j, weighted like the dipole score by the distance.
inline double alignment_consistency(const Point& pi, const Vector& ui, const Point& pj, const Vector& uj, double h2) {
  const double r2 = (pj - pi).squared_length() + h2;
  return ui * uj / (r2 * std::sqrt(r2));
}

/// A coupling graph between clusters: for each cluster, its neighbors with the summed consistency `J` and
/// the summed magnitude `A` of the pairs between them (J relative to the clusters' own inner signs).
struct Coupling_graph {
  std::vector<std::size_t> offsets;  // size clusters + 1
  std::vector<std::uint32_t> neighbor;
  std::vector<double> J, A;
  std::size_t clusters() const { return offsets.size() - 1; }
};

/// One level of the hierarchy: its clusters' couplings, and each cluster's parent at the next level with
/// its sign relative to it.
struct Orientation_level {
  Coupling_graph graph;
  std::vector<std::uint32_t> parent;
  std::vector<signed char> sign;
};

/// Union-find that keeps each element's sign relative to its root.
class Signed_union_find {
 public:
  explicit Signed_union_find(std::size_t n) : parent_(n), parity_(n, 0) { std::iota(parent_.begin(), parent_.end(), 0u); }
  /// The root of `a`, and in `parity` whether a's sign is opposite to the root's.
  std::uint32_t find(std::uint32_t a, bool& parity) {
    bool p = false;
    std::uint32_t r = a;
    while (parent_[r] != r) p ^= parity_[r], r = parent_[r];
    // Path compression, each node's parity made relative to the root.
    bool q = p;
    while (parent_[a] != r) {
      const std::uint32_t next = parent_[a];
      const bool next_q = q ^ parity_[a];
      parent_[a] = r;
      parity_[a] = q;
      a = next;
      q = next_q;
    }
    parity = p;
    return r;
  }
  /// Joins the sets of `a` and `b` so that their signs differ when `opposite`; false if already joined.
  bool unite(std::uint32_t a, std::uint32_t b, bool opposite) {
    bool pa, pb;
    const std::uint32_t ra = find(a, pa), rb = find(b, pb);
    if (ra == rb) return false;
    parent_[ra] = rb;
    parity_[ra] = pa ^ pb ^ opposite;
    return true;
  }

 private:
  std::vector<std::uint32_t> parent_;
  std::vector<char> parity_;
};

/// The point-level couplings over the symmetric k-nearest graph (a mutual pair counts twice).
template <class ConcurrencyTag>
Coupling_graph point_couplings(const Point_array& points, const Vector_array& normals, const Neighbor_table& table,
                               const std::vector<double>& spacing, bool noisy) {
  const std::size_t n = points.size();
  Coupling_graph g;
  g.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i != n; ++i)
    for (const std::uint32_t* j = table.begin(i); j != table.end(i); ++j)
      if (*j != i) ++g.offsets[i + 1], ++g.offsets[*j + 1];
  std::partial_sum(g.offsets.begin(), g.offsets.end(), g.offsets.begin());
  g.neighbor.resize(g.offsets.back());
  std::vector<std::size_t> fill(g.offsets.begin(), g.offsets.end() - 1);
  // Own lists first, then the reverse edges in order of their source: a fixed order at any thread count.
  for (std::size_t i = 0; i != n; ++i)
    for (const std::uint32_t* j = table.begin(i); j != table.end(i); ++j)
      if (*j != i) g.neighbor[fill[i]++] = *j;
  for (std::size_t i = 0; i != n; ++i)
    for (const std::uint32_t* j = table.begin(i); j != table.end(i); ++j)
      if (*j != i) g.neighbor[fill[*j]++] = std::uint32_t(i);
  g.J.resize(g.neighbor.size());
  g.A.resize(g.neighbor.size());
  for_each_index<ConcurrencyTag>(n, [&](std::size_t i) {
    for (std::size_t e = g.offsets[i]; e != g.offsets[i + 1]; ++e) {
      const std::uint32_t j = g.neighbor[e];
      // In units of the local spacing: dense and sparse regions weigh alike.
      const double h = 0.5 * (spacing[i] + spacing[j]);
      const double c = h * h * h *
                       (noisy ? alignment_consistency(points[i], normals[i], points[j], normals[j], 0.25 * h * h)
                              : dipole_consistency(points[i], normals[i], points[j], normals[j], 0.25 * h * h));
      g.J[e] = c;
      g.A[e] = std::abs(c);
    }
  });
  return g;
}

/// How strongly a coupling should decide: its sum, discounted by disagreement among its pairs.
inline double coupling_priority(double J, double A) { return A > 0 ? J * J / A : 0; }

/// Boruvka's step on `level`: every cluster joins its most strongly coupled neighbor (ties to the lower
/// index). Fills `level.parent`, `level.sign`; returns the number of clusters at the next level.
inline std::size_t join_clusters(Orientation_level& level) {
  const Coupling_graph& g = level.graph;
  const std::size_t n = g.clusters();
  Signed_union_find sets(n);
  for (std::uint32_t x = 0; x != n; ++x) {
    double best = -1;
    std::size_t pick = g.offsets[x + 1];
    for (std::size_t e = g.offsets[x]; e != g.offsets[x + 1]; ++e) {
      const double p = coupling_priority(g.J[e], g.A[e]);
      if (p > best) best = p, pick = e;
    }
    if (pick != g.offsets[x + 1]) sets.unite(x, g.neighbor[pick], g.J[pick] < 0);
  }
  level.parent.assign(n, 0);
  level.sign.assign(n, 1);
  std::vector<std::uint32_t> number(n, UINT32_MAX);
  std::uint32_t next = 0;
  for (std::uint32_t x = 0; x != n; ++x) {
    bool parity;
    const std::uint32_t root = sets.find(x, parity);
    if (number[root] == UINT32_MAX) number[root] = next++;
    level.parent[x] = number[root];
    level.sign[x] = parity ? -1 : 1;
  }
  return next;
}

/// The couplings between the clusters of the next level (`level.parent`, `level.sign` set).
template <class ConcurrencyTag>
Coupling_graph coarser_couplings(const Orientation_level& level, std::size_t clusters) {
  const Coupling_graph& g = level.graph;
  // Members of each coarse cluster, in order.
  std::vector<std::size_t> first(clusters + 1, 0);
  for (std::uint32_t p : level.parent) ++first[p + 1];
  std::partial_sum(first.begin(), first.end(), first.begin());
  std::vector<std::uint32_t> members(g.clusters());
  {
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    for (std::uint32_t x = 0; x != g.clusters(); ++x) members[fill[level.parent[x]]++] = x;
  }
  struct Scratch {
    std::vector<double> J, A;
    std::vector<char> seen;
    std::vector<std::uint32_t> touched;
  };
  Per_thread<ConcurrencyTag, Scratch> scratch([&] {
    return Scratch{std::vector<double>(clusters, 0), std::vector<double>(clusters, 0), std::vector<char>(clusters, 0), {}};
  });
  // Each coarse cluster's neighbors, sorted, written into its own slot.
  std::vector<std::vector<std::uint32_t>> neighbor(clusters);
  std::vector<std::vector<double>> J(clusters), A(clusters);
  for_each_index<ConcurrencyTag>(clusters, [&](std::size_t X) {
    Scratch& s = scratch.local();
    for (std::size_t m = first[X]; m != first[X + 1]; ++m) {
      const std::uint32_t x = members[m];
      for (std::size_t e = g.offsets[x]; e != g.offsets[x + 1]; ++e) {
        const std::uint32_t y = g.neighbor[e], Y = level.parent[y];
        if (Y == X) continue;
        if (!s.seen[Y]) s.seen[Y] = 1, s.touched.push_back(Y);
        s.J[Y] += g.J[e] * level.sign[x] * level.sign[y];
        s.A[Y] += g.A[e];
      }
    }
    std::sort(s.touched.begin(), s.touched.end());
    for (std::uint32_t Y : s.touched) {
      neighbor[X].push_back(Y);
      J[X].push_back(s.J[Y]);
      A[X].push_back(s.A[Y]);
      s.J[Y] = s.A[Y] = 0;
      s.seen[Y] = 0;
    }
    s.touched.clear();
  });
  Coupling_graph out;
  out.offsets.assign(clusters + 1, 0);
  for (std::size_t X = 0; X != clusters; ++X) out.offsets[X + 1] = out.offsets[X] + neighbor[X].size();
  out.neighbor.reserve(out.offsets.back());
  out.J.reserve(out.offsets.back());
  out.A.reserve(out.offsets.back());
  for (std::size_t X = 0; X != clusters; ++X) {
    out.neighbor.insert(out.neighbor.end(), neighbor[X].begin(), neighbor[X].end());
    out.J.insert(out.J.end(), J[X].begin(), J[X].end());
    out.A.insert(out.A.end(), A[X].begin(), A[X].end());
  }
  return out;
}

/// Flips clusters of one level while a flip raises the energy; `sign` holds their signs. Returns the flips.
inline std::size_t refine_level(const Coupling_graph& g, std::vector<signed char>& sign, int max_sweeps = 8) {
  std::size_t flips = 0;
  for (int sweep = 0; sweep != max_sweeps; ++sweep) {
    std::size_t changed = 0;
    for (std::uint32_t x = 0; x != g.clusters(); ++x) {
      double field = 0, magnitude = 0;
      for (std::size_t e = g.offsets[x]; e != g.offsets[x + 1]; ++e) {
        field += g.J[e] * sign[g.neighbor[e]];
        magnitude += g.A[e];
      }
      if (field * sign[x] < -1e-9 * magnitude) {
        sign[x] = static_cast<signed char>(-sign[x]);
        ++changed;
      }
    }
    flips += changed;
    if (changed == 0) break;
  }
  return flips;
}

/// The hierarchy of clusters, from the points (level 0) up to one cluster per connected part.
template <class ConcurrencyTag>
std::vector<Orientation_level> orientation_hierarchy(const Point_array& points, const Vector_array& normals,
                                                     const Neighbor_table& table, const std::vector<double>& spacing,
                                                     bool noisy) {
  std::vector<Orientation_level> levels(1);
  levels[0].graph = point_couplings<ConcurrencyTag>(points, normals, table, spacing, noisy);
  for (;;) {
    Orientation_level& level = levels.back();
    const std::size_t clusters = join_clusters(level);
    if (clusters == level.graph.clusters()) break;  // no cluster has a neighbor left
    Orientation_level coarser;
    coarser.graph = coarser_couplings<ConcurrencyTag>(level, clusters);
    levels.push_back(std::move(coarser));
  }
  return levels;
}

/// Signs s_i (+1 / -1) for the points maximizing the consistency energy over `levels`, up to one sign per
/// connected part.
inline std::vector<signed char> consistent_signs(const std::vector<Orientation_level>& levels) {
  // Downward: the coarsest clusters start positive; each level inherits its parents' signs, then refines.
  std::vector<signed char> sign(levels.back().graph.clusters(), 1);
  for (std::size_t l = levels.size(); l-- > 0;) {
    const Orientation_level& level = levels[l];
    if (l + 1 != levels.size()) {
      std::vector<signed char> finer(level.graph.clusters());
      for (std::size_t x = 0; x != finer.size(); ++x)
        finer[x] = static_cast<signed char>(level.sign[x] * sign[level.parent[x]]);
      sign.swap(finer);
    }
    refine_level(level.graph, sign);
  }
  return sign;
}

/// Each point's cluster at level `l` of `levels`.
inline std::vector<std::uint32_t> clusters_at(const std::vector<Orientation_level>& levels, std::size_t l) {
  std::vector<std::uint32_t> cluster(levels[0].graph.clusters());
  std::iota(cluster.begin(), cluster.end(), 0u);
  for (std::size_t k = 0; k != l; ++k)
    for (auto& c : cluster) c = levels[k].parent[c];
  return cluster;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_ORIENTATION_HIERARCHY_H
