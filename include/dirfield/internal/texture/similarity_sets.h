// Internal: the exemplar's windows (3 N^2 values) reduced by PCA to `reduced_dimension` coordinates, in a
// CGAL kd-tree searched approximately; from it the k-coherence similarity sets (Tong et al. 2002): for every
// exemplar pixel, the pixels whose windows look most like its own; and the windows nearest a grid.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_SIMILARITY_SETS_H
#define DIRFIELD_INTERNAL_SIMILARITY_SETS_H

#include <dirfield/internal/texture/Exemplar_torus.h>
#include <dirfield/internal/search/equal_items.h>
#include <dirfield/internal/parallel.h>

#include <CGAL/Kd_tree.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace dirfield {
namespace internal {

constexpr int reduced_dimension = 16;
/// The kd-tree searches' epsilon: each window found is within (1 + epsilon) times the distance of the true
/// k-th nearest; in 16 dimensions an exact search visits nearly every window. The search of the whole
/// exemplar for a grid takes 1; the similarity sets take 2, which is faster still and finds windows only
/// slightly farther than the true nearest, with no worse textures.
constexpr double search_approximation = 1;
constexpr double set_approximation = 2;

/// A pixel's window in PCA coordinates. (In float: they come from a product in float, and double would
/// double the memory the searches read without finding other windows.)
struct Reduced_window {
  std::array<float, reduced_dimension> coordinates;
  std::uint32_t pixel;
};

struct Reduced_window_coordinates {
  using result_type = const float*;
  const float* operator()(const Reduced_window& w) const { return w.coordinates.data(); }
  const float* operator()(const Reduced_window& w, int) const { return w.coordinates.data() + reduced_dimension; }
};

/// At most this many pixels of a window that repeats exactly (stripes, flat areas) go into the kd-tree:
/// CGAL's sliding midpoint cannot split equal points and peels them off one by one, so building and
/// searching the tree would grow with the square of the repeats. The searches then find the first of them
/// only, as a tree of every pixel would keep finding the same few.
constexpr std::size_t max_repeats_in_tree = 128;

/// The exemplar's windows in PCA coordinates (the window space's leading `reduced_dimension` directions),
/// in a kd-tree (each window's first `max_repeats_in_tree` pixels).
class Window_pca {
 public:
  template <class ConcurrencyTag>
  Window_pca(const Exemplar_torus& exemplar, int radius, ConcurrencyTag)
      : dimension_(std::size_t(3 * (2 * radius + 1) * (2 * radius + 1))), reduced_(exemplar.pixels()) {
    const std::size_t pixels = exemplar.pixels();
    const auto rows = Eigen::Index(dimension_), columns = Eigen::Index(pixels);
    Eigen::MatrixXf windows(rows, columns);
    for_each_index<ConcurrencyTag>(pixels, [&](std::size_t p) { exemplar.window(std::uint32_t(p), radius, windows.col(Eigen::Index(p)).data()); });
    // Column by column, contiguous (a rowwise mean strides across the columns), in the same order.
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(rows);
    for (Eigen::Index p = 0; p != columns; ++p) sum += windows.col(p).cast<double>();
    mean_ = sum / double(columns);
    windows.colwise() -= mean_.cast<float>();
    // The covariance from at most 20,000 windows, spread evenly: plenty for the leading directions. (In
    // float, as whole-matrix products: colors in [0, 1], centered, lose nothing the leading directions need.)
    const std::size_t used = std::min<std::size_t>(pixels, 20000);
    Eigen::MatrixXf sample;  // the windows used, where not all
    if (used != pixels) {
      sample.resize(rows, Eigen::Index(used));
      for (std::size_t u = 0; u != used; ++u) sample.col(Eigen::Index(u)) = windows.col(Eigen::Index(u * pixels / used));
    }
    Eigen::MatrixXf covariance = Eigen::MatrixXf::Zero(rows, rows);
    covariance.selfadjointView<Eigen::Lower>().rankUpdate(used == pixels ? windows : sample, 1.f / float(used));
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance.cast<double>().selfadjointView<Eigen::Lower>());
    const int kept = std::min<int>(reduced_dimension, int(dimension_));
    basis_ = solver.eigenvectors().rightCols(kept);  // eigenvalues ascend
    variance_ = solver.eigenvalues().tail(kept);
    const Eigen::Index dropped = rows - kept;
    noise_ = dropped > 0 ? std::max(solver.eigenvalues().head(dropped).sum(), 0.) / double(dropped) : 1e-12;
    const Eigen::MatrixXf coordinates = basis_.cast<float>().transpose() * windows;
    for (std::size_t p = 0; p != pixels; ++p) reduced_[p] = reduced(coordinates.col(Eigen::Index(p)), std::uint32_t(p));
    const std::vector<std::uint32_t> window_of = equal_windows<ConcurrencyTag>(windows);
    std::vector<std::uint32_t> copies(pixels, 0);
    for (std::size_t p = 0; p != pixels; ++p)
      if (++copies[window_of[p]] <= max_repeats_in_tree) tree_.insert(reduced_[p]);
    build_kd_tree<ConcurrencyTag>(tree_);  // before the parallel queries
  }

  std::size_t pixels() const { return reduced_.size(); }
  /// The windows in the kd-tree: every pixel's but for repeats beyond `max_repeats_in_tree`.
  std::size_t tree_size() const { return tree_.size(); }
  /// Pixel p's window.
  const Reduced_window& window(std::uint32_t p) const { return reduced_[p]; }

  /// A grid whose cell c (row-major, as in `Exemplar_torus::window`) holds the color color_of(c) points to
  /// (called for c = 0, 1, ... in turn), or none where that is null. With empty cells this is the most
  /// likely window given the assigned ones (least squares over them, each coordinate's variance the
  /// eigenvalue's, the rest of the variance taken as noise). Filling the empty cells with the mean window's
  /// colors instead would draw a half-filled grid toward flat windows, and textures with contrast would
  /// match worse.
  template <class Color_of>
  Reduced_window project(Color_of color_of) const {
    const Eigen::Index kept = basis_.cols();
    Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(kept, kept);
    Eigen::VectorXd right = Eigen::VectorXd::Zero(kept);
    for (std::size_t c = 0; c != dimension_ / 3; ++c)
      if (const Texel* color = color_of(int(c)))
        for (std::size_t channel = 0; channel != 3; ++channel) {
          const Eigen::Index k = Eigen::Index(3 * c + channel);
          normal.noalias() += basis_.row(k).transpose() * basis_.row(k);
          right += basis_.row(k).transpose() * (double((*color)[channel]) - mean_[k]);
        }
    for (Eigen::Index d = 0; d != kept; ++d) normal(d, d) += noise_ / std::max(variance_[d], 1e-12);
    return reduced(normal.ldlt().solve(right), std::uint32_t(-1));
  }

  /// Up to `count` pixels whose windows lie nearest `point` (each within 1 + `epsilon` times the
  /// distance of the true count-th nearest) and pass `keep(pixel)`, nearest first, appended to `out`. At most
  /// `count + extra` are looked at.
  template <class Keep>
  void nearest(const Reduced_window& point, std::size_t count, std::size_t extra, double epsilon, const Keep& keep,
               std::vector<std::uint32_t>& out) const {
    const Search search(tree_, point, unsigned(std::min(tree_.size(), count + extra)), epsilon);
    std::size_t found = 0;
    for (auto it = search.begin(); it != search.end() && found != count; ++it)
      if (keep(it->first.pixel)) out.push_back(it->first.pixel), ++found;
  }

 private:
  using Traits = CGAL::Search_traits<float, Reduced_window, const float*, Reduced_window_coordinates,
                                     CGAL::Dimension_tag<reduced_dimension>>;
  using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;

  /// PCA coordinates (up to `reduced_dimension`; zero beyond) as a kd-tree point.
  template <class Coordinates>
  static Reduced_window reduced(const Coordinates& coordinates, std::uint32_t pixel) {
    Reduced_window out;
    out.coordinates.fill(0);
    for (Eigen::Index d = 0; d != coordinates.size(); ++d) out.coordinates[std::size_t(d)] = float(coordinates[d]);
    out.pixel = pixel;
    return out;
  }

  /// Per pixel, the first pixel with an equal window (the same column of `windows`, bit for bit).
  template <class ConcurrencyTag>
  static std::vector<std::uint32_t> equal_windows(const Eigen::MatrixXf& windows) {
    const std::size_t pixels = std::size_t(windows.cols()), length = std::size_t(windows.rows());
    const auto column = [&](std::size_t p) { return windows.data() + p * length; };
    std::vector<std::uint64_t> hash(pixels);
    for_each_index<ConcurrencyTag>(pixels, [&](std::size_t p) { hash[p] = hash_words<std::uint32_t>(column(p), length); });
    return first_equal_items(pixels, [&](std::uint32_t p) { return hash[p]; },
                             [&](std::uint32_t a, std::uint32_t b) { return std::memcmp(column(a), column(b), length * sizeof(float)) == 0; });
  }

  std::size_t dimension_;
  Eigen::VectorXd mean_;
  Eigen::MatrixXd basis_;
  Eigen::VectorXd variance_;  // of each coordinate: its eigenvalue
  double noise_;              // the mean variance of the directions left out
  std::vector<Reduced_window> reduced_;
  typename Search::Tree tree_;
};

/// k-coherence similarity sets: of(p)[m], m < k, is the m-th most similar pixel to p, leaving out p and the
/// pixels within one pixel of it (their windows overlap it almost entirely; the k-coherence candidates hold
/// them anyway).
struct Similarity_sets {
  std::size_t k = 0;
  std::vector<std::uint32_t> similar;
  const std::uint32_t* of(std::uint32_t p) const { return similar.data() + std::size_t(p) * k; }
};

template <class ConcurrencyTag>
Similarity_sets similarity_sets(const Exemplar_torus& exemplar, const Window_pca& pca, std::size_t k) {
  const std::size_t pixels = exemplar.pixels();
  const int width = exemplar.width(), height = exemplar.height();
  const auto apart = [&](std::uint32_t a, std::uint32_t b) {
    int dx = std::abs(int(a % std::uint32_t(width)) - int(b % std::uint32_t(width)));
    int dy = std::abs(int(a / std::uint32_t(width)) - int(b / std::uint32_t(width)));
    dx = std::min(dx, width - dx), dy = std::min(dy, height - dy);
    return std::max(dx, dy) > 1;
  };
  Similarity_sets sets{k, std::vector<std::uint32_t>(pixels * k)};
  for_each_index<ConcurrencyTag>(pixels, [&](std::size_t p) {
    std::vector<std::uint32_t> found;
    found.reserve(k);
    pca.nearest(pca.window(std::uint32_t(p)), k, 9, set_approximation, [&](std::uint32_t q) { return apart(q, std::uint32_t(p)); }, found);
    // A tiny exemplar may leave too few: repeat the pixel itself.
    found.resize(k, std::uint32_t(p));
    std::copy(found.begin(), found.end(), sets.similar.begin() + std::ptrdiff_t(p * k));
  });
  return sets;
}

/// The mean, over the exemplar's pixels, of the error between a pixel's window (without its center, as a
/// grid has it) and its most similar pixel's (sets.k >= 1): how closely the exemplar's windows match one
/// another.
inline double typical_match_error(const Exemplar_torus& exemplar, int radius, const Similarity_sets& sets) {
  Packed_grid window;
  const int size = 2 * radius + 1, center = radius * (size + 1);
  double sum = 0;
  for (std::uint32_t p = 0; p != exemplar.pixels(); ++p) {
    exemplar.pack(size, [&](int c) {
      return c == center ? Exemplar_torus::no_pixel : exemplar.offset_pixel(p, c % size - radius, radius - c / size);
    }, window);
    sum += double(exemplar.window_error(window, sets.of(p)[0]));
  }
  return sum / double(exemplar.pixels());
}

/// The exemplar's color variance, averaged over the channels: half the expected error between two
/// unrelated windows.
inline double color_variance(const Exemplar_torus& exemplar) {
  std::array<double, 3> sum{}, squares{};
  for (std::uint32_t p = 0; p != exemplar.pixels(); ++p) {
    const auto c = exemplar.color(p);
    for (std::size_t k = 0; k != 3; ++k) sum[k] += double(c[k]), squares[k] += double(c[k]) * double(c[k]);
  }
  double variance = 0;
  const double n = double(exemplar.pixels());
  for (std::size_t k = 0; k != 3; ++k) variance += std::max(squares[k] / n - (sum[k] / n) * (sum[k] / n), 0.);
  return variance / 3;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_SIMILARITY_SETS_H
