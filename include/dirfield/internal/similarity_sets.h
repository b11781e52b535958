// Internal: k-coherence similarity sets (Tong et al. 2002): for every exemplar pixel, the pixels whose
// windows look most like its own. Windows (3 N^2 values) are reduced by PCA to `reduced_dimension`
// coordinates and searched, approximately, in a CGAL kd-tree over the reduced points.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_SIMILARITY_SETS_H
#define DIRFIELD_INTERNAL_SIMILARITY_SETS_H

#include <dirfield/internal/Exemplar_torus.h>
#include <dirfield/internal/parallel.h>

#include <CGAL/Kd_tree.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace dirfield {
namespace internal {

constexpr int reduced_dimension = 16;
/// The kd-tree search's epsilon: each window found is within (1 + epsilon) times the distance of the true
/// k-th nearest; in 16 dimensions an exact search visits nearly every window (3 times slower on 64 x 64).
constexpr double approximation = 1;

/// A pixel's window in PCA coordinates.
struct Reduced_window {
  std::array<double, reduced_dimension> coordinates;
  std::uint32_t pixel;
};

struct Reduced_window_coordinates {
  using result_type = const double*;
  const double* operator()(const Reduced_window& w) const { return w.coordinates.data(); }
  const double* operator()(const Reduced_window& w, int) const { return w.coordinates.data() + reduced_dimension; }
};

/// similar[p * k + m], m < k: the m-th most similar pixel to p, leaving out p and the pixels within one
/// pixel of it (their windows overlap it almost entirely; the k-coherence candidates hold them anyway).
template <class ConcurrencyTag>
std::vector<std::uint32_t> similarity_sets(const Exemplar_torus& exemplar, int radius, int k) {
  const std::size_t pixels = exemplar.pixels(), dimension = std::size_t(3 * (2 * radius + 1) * (2 * radius + 1));
  const auto rows = Eigen::Index(dimension), columns = Eigen::Index(pixels);
  Eigen::MatrixXf windows(rows, columns);
  for_each_index<ConcurrencyTag>(pixels, [&](std::size_t p) { exemplar.window(std::uint32_t(p), radius, windows.col(Eigen::Index(p)).data()); });
  const Eigen::VectorXd mean = windows.cast<double>().rowwise().mean();
  // The covariance from at most 20,000 windows, spread evenly: plenty for the leading directions.
  const std::size_t used = std::min<std::size_t>(pixels, 20000);
  Eigen::MatrixXd centered(rows, Eigen::Index(used));
  for (std::size_t u = 0; u != used; ++u)
    centered.col(Eigen::Index(u)) = windows.col(Eigen::Index(u * pixels / used)).cast<double>() - mean;
  const Eigen::MatrixXd covariance = centered * centered.transpose() / double(used);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance);
  const int kept = std::min<int>(reduced_dimension, int(dimension));
  const Eigen::MatrixXd basis = solver.eigenvectors().rightCols(kept);  // eigenvalues ascend

  std::vector<Reduced_window> reduced(pixels);
  for_each_index<ConcurrencyTag>(pixels, [&](std::size_t p) {
    const Eigen::VectorXd c = basis.transpose() * (windows.col(Eigen::Index(p)).cast<double>() - mean);
    reduced[p].coordinates.fill(0);
    for (int d = 0; d != kept; ++d) reduced[p].coordinates[std::size_t(d)] = c[d];
    reduced[p].pixel = std::uint32_t(p);
  });

  using Traits = CGAL::Search_traits<double, Reduced_window, const double*, Reduced_window_coordinates,
                                     CGAL::Dimension_tag<reduced_dimension>>;
  using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
  typename Search::Tree tree(reduced.begin(), reduced.end());
  tree.build();  // before the parallel queries: CGAL builds lazily otherwise
  const int width = exemplar.width(), height = exemplar.height();
  const auto apart = [&](std::uint32_t a, std::uint32_t b) {
    int dx = std::abs(int(a % std::uint32_t(width)) - int(b % std::uint32_t(width)));
    int dy = std::abs(int(a / std::uint32_t(width)) - int(b / std::uint32_t(width)));
    dx = std::min(dx, width - dx), dy = std::min(dy, height - dy);
    return std::max(dx, dy) > 1;
  };
  const std::size_t asked = std::min<std::size_t>(pixels, std::size_t(k) + 9);
  std::vector<std::uint32_t> similar(pixels * std::size_t(k));
  for_each_index<ConcurrencyTag>(pixels, [&](std::size_t p) {
    std::size_t found = 0;
    const Search search(tree, reduced[p], unsigned(asked), approximation);
    for (auto it = search.begin(); it != search.end() && found != std::size_t(k); ++it)
      if (apart(it->first.pixel, std::uint32_t(p))) similar[p * std::size_t(k) + found++] = it->first.pixel;
    // A tiny exemplar may leave too few: repeat the pixel itself.
    for (; found != std::size_t(k); ++found) similar[p * std::size_t(k) + found] = std::uint32_t(p);
  });
  return similar;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_SIMILARITY_SETS_H
