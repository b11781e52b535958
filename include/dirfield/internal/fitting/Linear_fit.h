// Internal: a weighted least-squares linear fit over tangent-plane offsets, the first-order correction of a
// weighted mean (whose value is the data's at the weighted centroid of the samples, not at the query point).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_LINEAR_FIT_H
#define DIRFIELD_INTERNAL_LINEAR_FIT_H

#include <dirfield/internal/fitting/tangent.h>

#include <optional>

namespace dirfield {
namespace internal {

/// The weighted least-squares fit z ~ a + G (u, v) of planar values z (directions; or a scalar in x) over
/// the samples' tangent-plane offsets (u, v) from the query point, in units of the support; a is the value
/// at the query point.
struct Linear_fit {
  double m[3][3] = {}, r[3][2] = {};
  void add(const Planar& offset, const Planar& z, double w) {
    const double basis[3] = {1, offset.x, offset.y};
    for (int a = 0; a != 3; ++a) {
      for (int b = 0; b != 3; ++b) m[a][b] += w * basis[a] * basis[b];
      r[a][0] += w * basis[a] * z.x;
      r[a][1] += w * basis[a] * z.y;
    }
  }
  /// Nothing where the samples do not span the plane around x well enough for a slope.
  std::optional<Planar> value_at_origin() const {
    const auto det3 = [](const double (&a)[3][3]) {
      return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
             a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    };
    const double det = det3(m);
    // The offsets are in units of the support, so a well-spread neighborhood has det ~ total^3 / 100.
    if (!(det > 1e-4 * m[0][0] * m[0][0] * m[0][0])) return std::nullopt;
    Planar out;
    for (int c = 0; c != 2; ++c) {  // Cramer's rule for the constant term
      double a[3][3];
      for (int i = 0; i != 3; ++i)
        for (int j = 0; j != 3; ++j) a[i][j] = j == 0 ? r[i][c] : m[i][j];
      (c == 0 ? out.x : out.y) = det3(a) / det;
    }
    return out;
  }
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_LINEAR_FIT_H
