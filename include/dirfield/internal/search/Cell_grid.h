// Internal: points binned in cubes, for many searches of one fixed radius (the radius graph's, the texture
// grids'): faster there than the kd-tree's ball queries, which descend the tree for every ball.
//
// The cubes' side is the radius, a little more so that rounding never puts two points within the radius two
// cubes apart; a ball's points are then in the 27 cubes around its center's. The points are stored in the
// order of their cube's number (x, then y, then z), so that the 3 cubes of a column along z that a ball
// touches are one run of that order: a ball query scans 9 runs. Cubes are found by a hash of their number
// (open addressing), so memory does not grow with the bounding box: 28 bytes per point (a copy of the points
// in that order, and their indices) and 32 bytes per occupied cube. The k nearest points are found ring of
// cubes by ring: exact once the k-th is no farther than the rings searched reach.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_CELL_GRID_H
#define DIRFIELD_INTERNAL_CELL_GRID_H

#include <dirfield/internal/kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

namespace dirfield {
namespace internal {

class Cell_grid {
 public:
  /// The runs of points (in cube order) that hold every point within the radius of any point of one cube.
  struct Runs {
    std::uint64_t cube = std::numeric_limits<std::uint64_t>::max();
    std::array<std::uint32_t, 9> begin{}, end{};
    int count = 0;
    std::size_t points() const {
      std::size_t sum = 0;
      for (int r = 0; r != count; ++r) sum += end[std::size_t(r)] - begin[std::size_t(r)];
      return sum;
    }
  };

  /// False where the bounding box spans more than 2^20 cubes along an axis (a radius tiny against the
  /// extent): use a kd-tree there.
  static bool usable(const Point_array& points, double radius) {
    const Box box = bounding_box(points);
    const double inverse = 1 / side(radius);
    for (int a = 0; a != 3; ++a)
      if (!((box.max[a] - box.min[a]) * inverse < double(max_cubes))) return false;
    return !points.empty();
  }

  /// Requires usable(points, radius). `radius` is the largest a ball query may have.
  Cell_grid(const Point_array& points, double radius)
      : box_(bounding_box(points)), radius_(radius), inverse_side_(1 / side(radius)) {
    for (int a = 0; a != 3; ++a) cubes_[a] = std::uint64_t((box_.max[a] - box_.min[a]) * inverse_side_) + 1;
    const std::size_t n = points.size();
    // The occupied cubes, numbered as first met (a slot's `begin` for now).
    std::vector<std::uint32_t> cube_of(n);
    std::vector<std::uint64_t> occupied;
    resize_table(16);
    for (std::size_t v = 0; v != n; ++v) {
      const std::uint64_t cube = cube_number(points[v]);
      Slot* s = &slot_for(cube);
      if (s->cube != cube) {
        if (2 * (occupied.size() + 1) > slots_.size()) {
          resize_table(2 * slots_.size());
          s = &slot_for(cube);
        }
        *s = Slot{cube, std::uint32_t(occupied.size()), 0};
        occupied.push_back(cube);
      }
      cube_of[v] = s->begin;
    }
    // A counting sort by cube number; the points of a cube keep their order.
    std::vector<std::uint32_t> by_number(occupied.size()), rank(occupied.size()), start(occupied.size() + 1, 0);
    for (std::uint32_t c = 0; c != by_number.size(); ++c) by_number[c] = c;
    std::sort(by_number.begin(), by_number.end(), [&](std::uint32_t a, std::uint32_t b) { return occupied[a] < occupied[b]; });
    for (std::uint32_t r = 0; r != by_number.size(); ++r) rank[by_number[r]] = r;
    for (std::size_t v = 0; v != n; ++v) ++start[rank[cube_of[v]] + 1];
    for (std::size_t r = 0; r != occupied.size(); ++r) start[r + 1] += start[r];
    for (std::size_t c = 0; c != occupied.size(); ++c) {
      Slot& s = slot_for(occupied[c]);
      s.begin = start[rank[c]];
      s.end = start[rank[c] + 1];
    }
    points_.resize(n);
    index_.resize(n);
    for (std::size_t v = 0; v != n; ++v) {
      const std::uint32_t k = start[rank[cube_of[v]]]++;
      points_[k] = points[v];
      index_[k] = std::uint32_t(v);
    }
  }

  /// Appends to `out` the indices of the points q with squared_distance(center, q) <= radius^2 (the test of
  /// CGAL's Fuzzy_sphere with epsilon 0), for a radius at most the grid's; `runs` caches the last cube's runs.
  void points_in_ball(const Point& center, double radius, Runs& runs, std::vector<std::uint32_t>& out) const {
    runs_around(center, runs);
    const double r2 = radius * radius;
    std::size_t kept = out.size();
    out.resize(kept + runs.points());
    for (int r = 0; r != runs.count; ++r)
      for (std::uint32_t k = runs.begin[std::size_t(r)]; k != runs.end[std::size_t(r)]; ++k) {
        out[kept] = index_[k];  // without a branch: whether a scanned point is kept is unpredictable
        kept += CGAL::squared_distance(center, points_[k]) <= r2;
      }
    out.resize(kept);
  }

  /// The squared distances from `center` to its k nearest points (itself too, if it is one), ascending,
  /// found in the cubes at most `max_rings` away from its own; false if those cannot be known to hold them
  /// (fewer than k points there, or the k-th farther than `max_rings` radii): ask a kd-tree then. Only
  /// points within `bound2` count (a known bound on the k-th's squared distance spares sorting the rest).
  bool nearest_squared_distances(const Point& center, std::size_t k, int max_rings, std::vector<double>& out,
                                 double bound2 = std::numeric_limits<double>::infinity()) const {
    out.clear();
    const std::array<std::int64_t, 3> c = cube_coordinates(center);
    for (std::int64_t ring = 0; ring <= max_rings; ++ring) {
      std::array<std::int64_t, 3> lo, hi;
      for (int a = 0; a != 3; ++a)
        lo[a] = std::max<std::int64_t>(0, c[a] - ring), hi[a] = std::min<std::int64_t>(std::int64_t(cubes_[a]) - 1, c[a] + ring);
      for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
        for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
          for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
            if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(z - c[2])}) != ring) continue;  // an inner ring's
            if (const Slot* s = find((std::uint64_t(i) * cubes_[1] + std::uint64_t(j)) * cubes_[2] + std::uint64_t(z)))
              for (std::uint32_t q = s->begin; q != s->end; ++q) {
                const double d2 = CGAL::squared_distance(center, points_[q]);
                if (d2 <= bound2) out.push_back(d2);
              }
          }
      // Every point within ring * radius of the center lies in these rings.
      const double reach = double(ring) * radius_;
      if (out.size() >= k && k > 0) {
        std::nth_element(out.begin(), out.begin() + std::ptrdiff_t(k - 1), out.end());
        if (out[k - 1] <= reach * reach) {
          out.resize(k);
          std::sort(out.begin(), out.end());
          return true;
        }
      }
    }
    return false;
  }

  double radius() const { return radius_; }

 private:
  // The runs for the ball of the radius around p; `runs` is a cache: kept if p is in its cube.
  void runs_around(const Point& p, Runs& runs) const {
    const std::uint64_t cube = cube_number(p);
    if (cube == runs.cube) return;
    runs.cube = cube;
    runs.count = 0;
    const std::uint64_t z = cube % cubes_[2], y = cube / cubes_[2] % cubes_[1], x = cube / (cubes_[2] * cubes_[1]);
    for (std::uint64_t i = x == 0 ? 0 : x - 1; i <= x + 1 && i < cubes_[0]; ++i)
      for (std::uint64_t j = y == 0 ? 0 : y - 1; j <= y + 1 && j < cubes_[1]; ++j) {
        std::uint32_t begin = std::numeric_limits<std::uint32_t>::max(), end = 0;
        for (std::uint64_t k = z == 0 ? 0 : z - 1; k <= z + 1 && k < cubes_[2]; ++k)
          if (const Slot* s = find((i * cubes_[1] + j) * cubes_[2] + k)) begin = std::min(begin, s->begin), end = s->end;
        if (end > 0) runs.begin[std::size_t(runs.count)] = begin, runs.end[std::size_t(runs.count++)] = end;
      }
  }

  static constexpr double max_cubes = double(1 << 20);
  static double side(double radius) { return radius * (1 + 1e-6); }

  struct Box {
    std::array<double, 3> min{}, max{};
  };
  static Box bounding_box(const Point_array& points) {
    Box b;
    b.min.fill(std::numeric_limits<double>::infinity());
    b.max.fill(-std::numeric_limits<double>::infinity());
    for (const Point& p : points)
      for (int a = 0; a != 3; ++a) b.min[a] = std::min(b.min[a], p[a]), b.max[a] = std::max(b.max[a], p[a]);
    return b;
  }

  struct Slot {
    std::uint64_t cube = std::numeric_limits<std::uint64_t>::max();  // empty
    std::uint32_t begin = 0, end = 0;
  };

  std::array<std::int64_t, 3> cube_coordinates(const Point& p) const {
    std::array<std::int64_t, 3> c;
    for (int a = 0; a != 3; ++a)
      c[a] = std::int64_t(std::min(cubes_[a] - 1, std::uint64_t(std::max(0., (p[a] - box_.min[a]) * inverse_side_))));
    return c;
  }
  std::uint64_t cube_number(const Point& p) const {
    const std::array<std::int64_t, 3> c = cube_coordinates(p);
    return (std::uint64_t(c[0]) * cubes_[1] + std::uint64_t(c[1])) * cubes_[2] + std::uint64_t(c[2]);
  }
  void resize_table(std::size_t size) {  // a power of 2
    std::vector<Slot> old(size, Slot{});
    old.swap(slots_);
    shift_ = 64;
    for (std::size_t s = size; s > 1; s /= 2) --shift_;
    for (const Slot& s : old)
      if (s.cube != Slot{}.cube) slot_for(s.cube) = s;
  }
  std::size_t home(std::uint64_t cube) const { return std::size_t((cube * 0x9e3779b97f4a7c15ull) >> shift_); }
  Slot& slot_for(std::uint64_t cube) {
    std::size_t s = home(cube);
    while (slots_[s].cube != cube && slots_[s].cube != Slot{}.cube) s = (s + 1) & (slots_.size() - 1);
    return slots_[s];
  }
  const Slot* find(std::uint64_t cube) const {
    for (std::size_t s = home(cube);; s = (s + 1) & (slots_.size() - 1)) {
      if (slots_[s].cube == cube) return &slots_[s];
      if (slots_[s].cube == Slot{}.cube) return nullptr;
    }
  }

  Box box_;
  double radius_, inverse_side_;
  std::array<std::uint64_t, 3> cubes_{};
  int shift_ = 60;
  std::vector<Slot> slots_;
  Point_array points_;
  Index_array index_;
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_CELL_GRID_H
