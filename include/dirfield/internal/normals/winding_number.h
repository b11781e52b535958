// Internal: the generalized winding number of oriented points (Barill, Dickson, Schmidt, Levin, Jacobson,
// "Fast winding numbers for soups and clouds", 2018), by a Barnes-Hut tree.
//
// Point j with area a_j and unit normal n_j is a small oriented disc; at q
//     w(q) = sum_j a_j (p_j - q) . n_j / (4 pi |p_j - q|^3),
// which is 1 inside and 0 outside a closed surface sampled with outward normals. At a sample itself, with
// the sample left out, it is the principal value: 1/2 on a closed surface with outward normals (Gauss's
// jump relation), -1/2 with inward ones. Each pair's distance is softened by the source's `softening`
// (squared), so that near neighbors of noisy samples count with a bounded weight. A node of the tree far
// enough away (`far_ratio` times its radius) counts as one dipole at its area-weighted center.
//
// The tree is a forest: the points are given in an order that keeps each group (one cluster, or all
// points) contiguous, and each group gets its own tree, so that a query can be restricted to a group.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_WINDING_NUMBER_H
#define DIRFIELD_INTERNAL_WINDING_NUMBER_H

#include <dirfield/internal/kernel.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace dirfield {
namespace internal {

class Winding_number_forest {
 public:
  /// `order` lists the points group by group; group g is order[group_begin[g]] .. order[group_begin[g+1]].
  /// `moment[i]` is a_i n_i; `softening[i]` a squared length. All must outlive the forest.
  Winding_number_forest(const Point_array& points, const Vector_array& moment, const std::vector<double>& softening,
                        std::vector<std::uint32_t> order, const std::vector<std::size_t>& group_begin)
      : points_(points), moment_(moment), softening_(softening), order_(std::move(order)) {
    roots_.reserve(group_begin.size());
    for (std::size_t g = 0; g + 1 < group_begin.size(); ++g)
      roots_.push_back(group_begin[g] == group_begin[g + 1] ? no_node : build(group_begin[g], group_begin[g + 1]));
    sorted_.resize(order_.size());
    for (std::size_t s = 0; s != order_.size(); ++s) sorted_[s] = {points_[order_[s]], moment_[order_[s]], softening_[order_[s]]};
  }

  std::size_t groups() const { return roots_.size(); }

  /// The winding number at `q` of group `group`'s points, `exclude` (a point index) left out.
  double at(const Point& q, std::size_t group, std::uint32_t exclude = UINT32_MAX) const {
    double w = 0;
    if (roots_[group] == no_node) return 0;
    std::uint32_t stack[128];
    int top = 0;
    stack[top++] = roots_[group];
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      const Vector d = node.center - q;
      const double d2 = d.squared_length();
      if (d2 > far_ratio2 * node.radius2 && node.radius2 < d2) {
        w += (d * node.moment) / (d2 * std::sqrt(d2));
      } else if (node.left == no_node) {
        for (std::uint32_t s = node.begin; s != node.end; ++s) {
          if (order_[s] == exclude) continue;
          const Source& source = sorted_[s];
          const Vector r = source.point - q;
          const double r2 = r.squared_length() + source.softening;
          w += (r * source.moment) / (r2 * std::sqrt(r2));
        }
      } else {
        stack[top++] = node.left;
        stack[top++] = node.right;
      }
    }
    return w / (4 * M_PI);
  }

 private:
  static constexpr std::uint32_t no_node = UINT32_MAX;
  static constexpr std::uint32_t leaf_size = 16;
  static constexpr double far_ratio2 = 2.5 * 2.5;

  struct Node {
    Point center;
    Vector moment;
    double radius2 = 0;
    std::uint32_t begin = 0, end = 0, left = no_node, right = no_node;
  };
  struct Source {
    Point point;
    Vector moment;
    double softening;
  };

  // The node over order_[begin, end), split at the middle (the order is spatial within a group).
  std::uint32_t build(std::size_t begin, std::size_t end) {
    const std::uint32_t id = std::uint32_t(nodes_.size());
    nodes_.emplace_back();
    Node node;
    node.begin = std::uint32_t(begin);
    node.end = std::uint32_t(end);
    if (end - begin > leaf_size) {
      const std::size_t middle = begin + (end - begin) / 2;
      node.left = build(begin, middle);
      node.right = build(middle, end);
    }
    // The center: weighted by the moments' lengths (the areas); the radius bounds every point.
    double weight = 0;
    Vector sum(0, 0, 0), moment(0, 0, 0);
    for (std::size_t s = begin; s != end; ++s) {
      const std::uint32_t i = order_[s];
      const double a = std::sqrt(moment_[i].squared_length());
      weight += a;
      sum = sum + a * (points_[i] - CGAL::ORIGIN);
      moment = moment + moment_[i];
    }
    node.center = weight > 0 ? CGAL::ORIGIN + sum / weight : points_[order_[begin]];
    node.moment = moment;
    for (std::size_t s = begin; s != end; ++s)
      node.radius2 = std::max(node.radius2, (points_[order_[s]] - node.center).squared_length());
    nodes_[id] = node;
    return id;
  }

  const Point_array& points_;
  const Vector_array& moment_;
  const std::vector<double>& softening_;
  std::vector<std::uint32_t> order_;
  std::vector<Source> sorted_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> roots_;
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_WINDING_NUMBER_H
