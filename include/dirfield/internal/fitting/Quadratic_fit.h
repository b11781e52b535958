// Internal: a weighted least-squares quadratic fit of a scalar over tangent-plane offsets, the value and the
// gradient at the origin to second order (Scalar_sampler's value, harmonic guidance's gradient).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_QUADRATIC_FIT_H
#define DIRFIELD_INTERNAL_QUADRATIC_FIT_H

#include <dirfield/internal/fitting/tangent.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstddef>
#include <optional>

namespace dirfield {
namespace internal {

/// The weighted least-squares fit u ~ c0 + c1 x + c2 y + c3 x^2 + c4 x y + c5 y^2 over offsets (x, y), best
/// given in units of the support so that the system is well scaled.
class Quadratic_fit {
 public:
  /// Fewer samples than this give only the linear terms.
  static constexpr std::size_t quadratic_samples = 12;

  void add(const Planar& offset, double value, double weight) {
    Eigen::Matrix<double, 6, 1> basis;
    basis << 1, offset.x, offset.y, offset.x * offset.x, offset.x * offset.y, offset.y * offset.y;
    m_ += weight * basis * basis.transpose();
    r_ += weight * value * basis;
    ++samples_;
  }
  std::size_t samples() const { return samples_; }

  /// The coefficients c0 .. c5 (c3 .. c5 zero with fewer than quadratic_samples samples), or nothing where the
  /// samples do not determine them well (reciprocal condition number under 1e-8) or they are not finite.
  std::optional<Eigen::Matrix<double, 6, 1>> coefficients() const {
    const int terms = samples_ >= quadratic_samples ? 6 : 3;
    const Eigen::LDLT<Eigen::MatrixXd> solve(m_.topLeftCorner(terms, terms));
    if (solve.info() != Eigen::Success || !solve.isPositive() || !(solve.rcond() > 1e-8)) return std::nullopt;
    Eigen::Matrix<double, 6, 1> c = Eigen::Matrix<double, 6, 1>::Zero();
    c.head(terms) = solve.solve(r_.head(terms));
    if (!c.allFinite()) return std::nullopt;
    return c;
  }

 private:
  Eigen::Matrix<double, 6, 6> m_ = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> r_ = Eigen::Matrix<double, 6, 1>::Zero();
  std::size_t samples_ = 0;
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_QUADRATIC_FIT_H
