// Internal: CGAL's jet fitting, kept away from patches it cannot fit.
//
// `CGAL::Monge_via_jet_fitting` divides by the patch's mean extent in its PCA plane and hands the matrix to
// Eigen's SVD: for equal points that extent is zero, the matrix is NaN, and Eigen 3.4's JacobiSVD reads out
// of bounds. A patch whose points do not span a plane
// (equal, or on one line) has no jet anyway, so `fit_jet` returns nothing for it.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_JET_FIT_H
#define DIRFIELD_INTERNAL_JET_FIT_H

#include <dirfield/internal/kernel.h>

#include <CGAL/Monge_via_jet_fitting.h>

#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace dirfield {
namespace internal {

using Monge_fitting = CGAL::Monge_via_jet_fitting<Work_kernel>;
using Monge_form = Monge_fitting::Monge_form;

/// Whether the points span a plane: the second largest eigenvalue l2 of their covariance is not negligible
/// against the largest, l1. No eigen solver is needed: the sum of the covariance's principal 2x2 minors
/// (l1 l2 + l1 l3 + l2 l3) lies between l1 l2 and 3 l1 l2, and its trace between l1 and 3 l1.
inline bool spans_a_plane(const std::vector<Point>& patch) {
  const double n = double(patch.size());
  if (patch.size() < 3) return false;
  double mean[3] = {0, 0, 0};
  for (const Point& p : patch)
    for (int a = 0; a != 3; ++a) mean[a] += p[a] / n;
  std::array<double, 6> c{};  // xx xy xz yy yz zz
  for (const Point& p : patch) {
    const double d[3] = {p.x() - mean[0], p.y() - mean[1], p.z() - mean[2]};
    c[0] += d[0] * d[0], c[1] += d[0] * d[1], c[2] += d[0] * d[2];
    c[3] += d[1] * d[1], c[4] += d[1] * d[2], c[5] += d[2] * d[2];
  }
  const double trace = c[0] + c[3] + c[5];
  const double minors = (c[0] * c[3] - c[1] * c[1]) + (c[0] * c[5] - c[2] * c[2]) + (c[3] * c[5] - c[4] * c[4]);
  // So minors / trace^2 > 1e-10 means l2 / l1 > 3e-11, and l2 / l1 > 9e-10 passes.
  return std::isfinite(trace) && trace > 0 && minors > 1e-10 * trace * trace;
}

/// The jet of `degree` through `patch` (its first point is the fit's origin) with Monge coefficients up
/// to `monge_degree`, or nothing when the patch does not span a plane, has too few points for the degree,
/// or the fit is not finite.
inline std::optional<Monge_form> fit_jet(const std::vector<Point>& patch, unsigned degree, unsigned monge_degree) {
  if (patch.size() < (degree + 1) * (degree + 2) / 2 || !spans_a_plane(patch)) return std::nullopt;
  Monge_fitting fitter;
  Monge_form form = fitter(patch.begin(), patch.end(), degree, monge_degree);
  if (!is_finite(form.normal_direction()) || !is_finite(form.origin() - CGAL::ORIGIN)) return std::nullopt;
  for (const double c : form.coefficients())
    if (!std::isfinite(c)) return std::nullopt;
  return form;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_JET_FIT_H
