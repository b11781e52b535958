// Internal: conjugate gradients preconditioned by a smoothed-aggregation multigrid V-cycle (Vanek, Mandel and
// Brezina 1996), for the Laplace systems of harmonic guidance and the harmonic angle. Those matrices are
// symmetric M-matrices (positive diagonal, nonpositive off-diagonal entries, rows summing to zero except next
// to a fixed value), the class on which aggregation multigrid converges at a rate nearly independent of the
// size, where sparse Cholesky's fill grows faster than the size and incomplete Cholesky's iterations grow
// with it.
//
// Aggregates. Two rows are strongly connected where a_ij^2 >= theta^2 a_ii a_jj (theta = 0.08: the umbrellas'
// cotangent weights spread over orders of magnitude, and the weakest links would only make the aggregates
// ragged). In row order (the graph's spatial order), a row whose strong neighbors are all free roots an
// aggregate with them; a row left over joins the aggregate of its strongest aggregated neighbor; what is left
// then stands alone. The tentative interpolation is the aggregates' indicator, smoothed by one damped Jacobi
// step, P = (I - omega D^-1 A) P_0, omega = (4/3) / rho(D^-1 A), rho estimated by a power iteration from a
// fixed start. The coarse matrix is the Galerkin product P^T A P. Levels are added until one has at most
// `coarsest_rows` rows (solved by sparse Cholesky) or shrinks by less than a fifth.
//
// The V-cycle smooths before and after the coarse correction by two Chebyshev steps for D^-1 A over the upper
// part of its spectrum, [rho / 20, 1.1 rho] (rho from the power iteration above): the error the coarse level
// cannot represent is damped more evenly than by damped Jacobi sweeps, at the same two products with A. The
// same polynomial on both sides makes it a symmetric preconditioner.
//
// Deterministic at any thread count: every parallel loop writes its own rows, and the dot products add fixed
// blocks in order (block_sum); the setup is sequential.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_SOLVERS_LAPLACE_MULTIGRID_H
#define DIRFIELD_INTERNAL_SOLVERS_LAPLACE_MULTIGRID_H

#include <dirfield/internal/parallel.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <stdexcept>
#include <utility>
#include <vector>

namespace dirfield {
namespace internal {

using Row_matrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

/// `for_each_index` over the rows [0, n), with Eigen's index type.
template <class ConcurrencyTag, class Body>
void for_each_row(Eigen::Index n, const Body& body) {
  for_each_index<ConcurrencyTag>(std::size_t(n), [&](std::size_t i) { body(Eigen::Index(i)); });
}

/// Row i of A times x.
inline double row_times(const Row_matrix& a, Eigen::Index i, const Eigen::VectorXd& x) {
  const auto* start = a.outerIndexPtr();
  const auto* column = a.innerIndexPtr();
  const double* value = a.valuePtr();
  double s = 0;
  for (auto k = start[i]; k != start[i + 1]; ++k) s += value[k] * x[column[k]];
  return s;
}

/// y = A x, in parallel.
template <class ConcurrencyTag>
void multiply(const Row_matrix& a, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  y.resize(a.rows());
  for_each_row<ConcurrencyTag>(a.rows(), [&](Eigen::Index i) { y[i] = row_times(a, i, x); });
}

/// x . y, added over fixed blocks in order.
template <class ConcurrencyTag>
double dot(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  return block_sum<ConcurrencyTag>(std::size_t(x.size()),
                                   [&](std::size_t i) { return x[Eigen::Index(i)] * y[Eigen::Index(i)]; });
}

/// The aggregates of `a` (see the file comment): per row, its aggregate; `count` their number.
inline std::vector<int> aggregates(const Row_matrix& a, int& count) {
  constexpr double theta = 0.08;
  const Eigen::Index n = a.rows();
  const Eigen::VectorXd d = a.diagonal();
  const auto strong = [&](Eigen::Index i, const Row_matrix::InnerIterator& it) {
    return it.col() != i && it.value() * it.value() >= theta * theta * d[i] * d[it.col()];
  };
  std::vector<int> aggregate(std::size_t(n), -1);
  count = 0;
  for (Eigen::Index i = 0; i != n; ++i) {  // roots whose strong neighbors are all free
    if (aggregate[std::size_t(i)] >= 0) continue;
    bool free = true;
    for (Row_matrix::InnerIterator it(a, i); it && free; ++it)
      free = !strong(i, it) || aggregate[std::size_t(it.col())] < 0;
    if (!free) continue;
    aggregate[std::size_t(i)] = count;
    for (Row_matrix::InnerIterator it(a, i); it; ++it)
      if (strong(i, it)) aggregate[std::size_t(it.col())] = count;
    ++count;
  }
  const std::vector<int> rooted = aggregate;
  for (Eigen::Index i = 0; i != n; ++i) {  // the rest joins the strongest aggregated neighbor
    if (rooted[std::size_t(i)] >= 0) continue;
    double best = 0;
    for (Row_matrix::InnerIterator it(a, i); it; ++it)
      if (strong(i, it) && rooted[std::size_t(it.col())] >= 0 && -it.value() > best) {
        best = -it.value();
        aggregate[std::size_t(i)] = rooted[std::size_t(it.col())];
      }
  }
  for (int& x : aggregate)
    if (x < 0) x = count++;  // no strong neighbor at all: alone
  return aggregate;
}

/// The spectral radius of D^-1 A, by 15 steps of power iteration from a fixed start.
template <class ConcurrencyTag>
double jacobi_radius(const Row_matrix& a, const Eigen::VectorXd& inverse_diagonal) {
  Eigen::VectorXd x(a.rows()), y;
  for (Eigen::Index i = 0; i != x.size(); ++i) x[i] = 1 + 0.5 * std::sin(double(i));
  double radius = 1;
  for (int step = 0; step != 15; ++step) {
    multiply<ConcurrencyTag>(a, x, y);
    y = y.cwiseProduct(inverse_diagonal);
    const double length = std::sqrt(dot<ConcurrencyTag>(y, y));
    if (!(length > 0)) break;
    radius = length / std::sqrt(dot<ConcurrencyTag>(x, x));
    x = y / length;
  }
  return radius;
}

/// The smoothed interpolation P = (I - omega D^-1 A) P_0 from the aggregates of `a`, `radius` the spectral
/// radius of D^-1 A.
inline Row_matrix smoothed_interpolation(const Row_matrix& a, const Eigen::VectorXd& inverse_diagonal, double radius) {
  int count = 0;
  const std::vector<int> aggregate = aggregates(a, count);
  const double omega = (4. / 3.) / radius;
  // Row by row: the aggregates of the row's neighbors, each once, in column order.
  std::vector<int> start = {0}, column;
  std::vector<double> value;
  std::vector<std::pair<int, double>> row;
  for (Eigen::Index i = 0; i != a.rows(); ++i) {
    row.assign(1, {aggregate[std::size_t(i)], 1.});
    for (Row_matrix::InnerIterator it(a, i); it; ++it)
      row.emplace_back(aggregate[std::size_t(it.col())], -omega * inverse_diagonal[i] * it.value());
    std::stable_sort(row.begin(), row.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t k = 0; k != row.size(); ++k) {
      if (k == 0 || row[k].first != row[k - 1].first) {
        column.push_back(row[k].first);
        value.push_back(0);
      }
      value.back() += row[k].second;
    }
    start.push_back(int(column.size()));
  }
  const Eigen::Index entries = Eigen::Index(value.size());
  return Eigen::Map<const Row_matrix>(a.rows(), count, entries, start.data(), column.data(), value.data());
}

/// The whole symmetric matrix, by rows, from its lower triangle by columns (compressed, each column's rows
/// ascending): row r is the lower triangle's row r left of the diagonal, then its column r.
inline Row_matrix symmetric_rows(const Eigen::SparseMatrix<double>& lower) {
  const Eigen::Index n = lower.cols();
  const auto* column_start = lower.outerIndexPtr();
  const auto* row_of = lower.innerIndexPtr();
  const double* value = lower.valuePtr();
  std::vector<Eigen::Index> start(std::size_t(n) + 1, 0);
  for (Eigen::Index c = 0; c != n; ++c) {
    start[std::size_t(c) + 1] += column_start[c + 1] - column_start[c];
    for (auto k = column_start[c]; k != column_start[c + 1]; ++k)
      if (row_of[k] != c) ++start[std::size_t(row_of[k]) + 1];
  }
  for (std::size_t r = 0; r != std::size_t(n); ++r) start[r + 1] += start[r];
  Row_matrix full(n, n);
  full.resizeNonZeros(start.back());
  std::vector<Eigen::Index> fill(start.begin(), start.end() - 1);
  auto* column = full.innerIndexPtr();
  double* entry = full.valuePtr();
  for (Eigen::Index c = 0; c != n; ++c)  // columns in order: each row's part left of the diagonal ascends
    for (auto k = column_start[c]; k != column_start[c + 1]; ++k)
      if (row_of[k] != c) {
        column[fill[std::size_t(row_of[k])]] = Row_matrix::StorageIndex(c);
        entry[fill[std::size_t(row_of[k])]++] = value[k];
      }
  for (Eigen::Index r = 0; r != n; ++r)
    for (auto k = column_start[r]; k != column_start[r + 1]; ++k) {
      column[fill[std::size_t(r)]] = row_of[k];
      entry[fill[std::size_t(r)]++] = value[k];
    }
  for (std::size_t r = 0; r != start.size(); ++r) full.outerIndexPtr()[r] = Row_matrix::StorageIndex(start[r]);
  return full;
}

/// Conjugate gradients preconditioned by the V-cycle, for one symmetric M-matrix.
template <class ConcurrencyTag>
class Laplace_multigrid {
 public:
  /// Builds the levels of `lower`, the lower triangle of the matrix (as `Laplace_system` holds it), which
  /// it empties once it has its own copy.
  explicit Laplace_multigrid(Eigen::SparseMatrix<double>&& lower, std::size_t coarsest_rows = 2000) {
    levels_.emplace_back();
    levels_[0].a = symmetric_rows(lower);
    lower = Eigen::SparseMatrix<double>();
    while (true) {
      Level& fine = levels_.back();
      fine.inverse_diagonal = fine.a.diagonal().cwiseInverse();
      if (std::size_t(fine.a.rows()) <= coarsest_rows) break;
      fine.radius = jacobi_radius<ConcurrencyTag>(fine.a, fine.inverse_diagonal);
      Row_matrix p = smoothed_interpolation(fine.a, fine.inverse_diagonal, fine.radius);
      if (double(p.cols()) > 0.8 * double(fine.a.rows())) break;
      fine.r = p.transpose();
      Row_matrix coarse = Row_matrix(fine.r * fine.a) * p;
      fine.p = std::move(p);
      levels_.emplace_back();
      levels_.back().a = std::move(coarse);
    }
    coarsest_.compute(Eigen::SparseMatrix<double>(levels_.back().a));
    if (coarsest_.info() != Eigen::Success)
      throw std::runtime_error("Laplace_multigrid: the coarsest level is singular");
  }

  std::size_t levels() const { return levels_.size(); }

  /// Solves A x = b from `x` until the residual is at most `tolerance` times |b| or `maximum_iterations`
  /// are done; returns the iterations taken.
  std::size_t solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance, std::size_t maximum_iterations) {
    const Row_matrix& a = levels_[0].a;
    const Eigen::Index n = a.rows();
    const double target = tolerance * tolerance * dot<ConcurrencyTag>(b, b);
    Eigen::VectorXd r(n), z, p, q;
    for_each_row<ConcurrencyTag>(n, [&](Eigen::Index i) { r[i] = b[i] - row_times(a, i, x); });
    if (!(dot<ConcurrencyTag>(r, r) > target)) return 0;
    precondition(r, z);
    p = z;
    double rz = dot<ConcurrencyTag>(r, z);
    std::size_t iteration = 0;
    while (iteration < maximum_iterations) {
      ++iteration;
      multiply<ConcurrencyTag>(a, p, q);
      const double alpha = rz / dot<ConcurrencyTag>(p, q);
      for_each_row<ConcurrencyTag>(n, [&](Eigen::Index i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
      });
      if (!(dot<ConcurrencyTag>(r, r) > target)) break;
      precondition(r, z);
      const double next = dot<ConcurrencyTag>(r, z);
      const double beta = next / rz;
      for_each_row<ConcurrencyTag>(n, [&](Eigen::Index i) { p[i] = z[i] + beta * p[i]; });
      rz = next;
    }
    return iteration;
  }

 private:
  struct Level {
    Row_matrix a;
    Row_matrix p, r;  ///< interpolation from the next level, and its transpose (restriction)
    Eigen::VectorXd inverse_diagonal;
    double radius = 1;  ///< the spectral radius of D^-1 A (not needed on the coarsest level)
    Eigen::VectorXd b, x, residual, step;  ///< the V-cycle's right-hand side and solution, and work space
  };

  /// z = one V-cycle on A z = r from z = 0.
  void precondition(const Eigen::VectorXd& r, Eigen::VectorXd& z) {
    levels_[0].b = r;
    cycle(0);
    z.swap(levels_[0].x);
  }

  /// Two Chebyshev steps for D^-1 A over [radius / 20, 1.1 radius] on level.x, from x = 0 if `from_zero`
  /// (see the file comment); the two products with A are the residual (none from zero) and the second step's.
  void smooth(Level& level, bool from_zero) {
    const Eigen::Index n = level.a.rows();
    const double upper = 1.1 * level.radius, lower = level.radius / 20;
    const double theta = 0.5 * (upper + lower), delta = 0.5 * (upper - lower), sigma = theta / delta;
    const double rho = 1 / sigma, next = 1 / (2 * sigma - rho);
    level.x.resize(n);
    level.residual.resize(n);
    level.step.resize(n);
    for_each_row<ConcurrencyTag>(n, [&](Eigen::Index i) {
      const double r = from_zero ? level.b[i] : level.b[i] - row_times(level.a, i, level.x);
      level.residual[i] = level.inverse_diagonal[i] * r;
      level.step[i] = level.residual[i] / theta;
    });
    for_each_row<ConcurrencyTag>(n, [&](Eigen::Index i) {
      level.x[i] = (from_zero ? 0. : level.x[i]) + level.step[i];
      level.residual[i] -= level.inverse_diagonal[i] * row_times(level.a, i, level.step);
    });
    for_each_row<ConcurrencyTag>(n, [&](Eigen::Index i) {
      level.step[i] = next * rho * level.step[i] + 2 * next / delta * level.residual[i];
      level.x[i] += level.step[i];
    });
  }

  void cycle(std::size_t l) {
    Level& level = levels_[l];
    const Eigen::Index n = level.a.rows();
    if (l + 1 == levels_.size()) {
      level.x = coarsest_.solve(level.b);
      return;
    }
    smooth(level, true);
    for_each_row<ConcurrencyTag>(n, [&](Eigen::Index i) {
      level.residual[i] = level.b[i] - row_times(level.a, i, level.x);
    });
    multiply<ConcurrencyTag>(level.r, level.residual, levels_[l + 1].b);
    cycle(l + 1);
    for_each_row<ConcurrencyTag>(n, [&](Eigen::Index i) {
      level.x[i] += row_times(level.p, i, levels_[l + 1].x);
    });
    smooth(level, false);
  }

  std::deque<Level> levels_;  // (a deque: adding a level moves none of the others' matrices)
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> coarsest_;
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_SOLVERS_LAPLACE_MULTIGRID_H
