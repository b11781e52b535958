// Internal: a weighted least-squares fit of K values over positions in a tangent plane,
// value(x) ~ mean(value) + G^T (x - mean(x)), accumulated sample by sample.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_PLANAR_FIT_H
#define DIRFIELD_INTERNAL_PLANAR_FIT_H

#include <dirfield/internal/fitting/tangent.h>

#include <array>
#include <cmath>

namespace dirfield {
namespace internal {

template <int K>
class Planar_fit {
 public:
  using Values = std::array<double, K>;

  void add(double weight, const Planar& x, const Values& v) {
    w_ += weight;
    sx_ += weight * x.x;
    sy_ += weight * x.y;
    sxx_ += weight * x.x * x.x;
    sxy_ += weight * x.x * x.y;
    syy_ += weight * x.y * x.y;
    for (int k = 0; k != K; ++k) {
      sv_[k] += weight * v[k];
      sxv_[k] += weight * x.x * v[k];
      syv_[k] += weight * x.y * v[k];
    }
    ++count_;
  }

  std::size_t count() const { return count_; }
  double weight() const { return w_; }
  Planar mean_position() const { return {sx_ / w_, sy_ / w_}; }
  Values mean_value() const {
    Values m;
    for (int k = 0; k != K; ++k) m[k] = sv_[k] / w_;
    return m;
  }
  /// The weighted covariance of the positions: (xx, xy, yy).
  std::array<double, 3> covariance() const {
    const Planar m = mean_position();
    return {sxx_ / w_ - m.x * m.x, sxy_ / w_ - m.x * m.y, syy_ / w_ - m.y * m.y};
  }
  /// The weighted covariance of the positions with value k.
  Planar cross_covariance(int k) const {
    const Planar m = mean_position();
    const double mv = sv_[k] / w_;
    return {sxv_[k] / w_ - m.x * mv, syv_[k] / w_ - m.y * mv};
  }
  /// The fitted gradient of value k; `determined` is false when the positions lie close to a line
  /// (det(C) below `tolerance` times trace(C)^2).
  Planar gradient(int k, bool& determined, double tolerance = 1e-4) const {
    const auto [cxx, cxy, cyy] = covariance();
    const double det = cxx * cyy - cxy * cxy, trace = cxx + cyy;
    determined = det > tolerance * trace * trace && det > 0;
    if (!determined) return {};
    const Planar c = cross_covariance(k);
    return {(cyy * c.x - cxy * c.y) / det, (cxx * c.y - cxy * c.x) / det};
  }

 private:
  double w_ = 0, sx_ = 0, sy_ = 0, sxx_ = 0, sxy_ = 0, syy_ = 0;
  Values sv_{}, sxv_{}, syv_{};
  std::size_t count_ = 0;
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_PLANAR_FIT_H
