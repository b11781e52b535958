// dirfield: the direction field anywhere near the surface (a model of FieldSampler, see trace_streamline.h).
//
//   dirfield::Field_sampler sample(graph, field, np);
//   Vector d = sample(x, n, along);     // x on the surface, n its unit normal
//
// The field at x is the paper's Eq. 2 evaluated there: the samples' directions within `neighbor_radius`
// (default: the graph's radius h) of x (where fewer than 6 are, the 6 nearest, with h their farthest
// distance), weighted by exp(-|p_i - x|^2 / h^2), each brought into x's tangent
// plane by the smallest rotation between the normals (or projected, `transport_directions(false)`), summed and
// normalized. For a line or cross field (N > 1) each sample's direction is first turned to the one of its N
// rotations nearest `along` (the direction of travel; where it is zero, nearest the nearest sample's). Samples
// whose normals disagree with n by more than `normal_agreement_angle` (default 60 degrees) are left out. The
// result is zero where the sum nearly cancels (less than `vanishing_fraction`, default 0.05, of the total
// weight: at a singularity) or where no sample lies within the radius.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_FIELD_SAMPLER_H
#define DIRFIELD_FIELD_SAMPLER_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/errors.h>
#include <dirfield/internal/Edge_weights.h>
#include <dirfield/internal/Linear_fit.h>
#include <dirfield/internal/Sample_search.h>
#include <dirfield/internal/tangent.h>
#include <dirfield/parameters.h>

#include <cmath>
#include <optional>
#include <vector>

namespace dirfield {

/// How `Field_sampler` evaluates the field between samples: the paper's weighted mean (Eq. 2), or its
/// first-order correction, a weighted least-squares linear fit (default).
enum class Field_interpolation { mean, linear };

/// The direction field anywhere near the surface (a model of FieldSampler): the samples' directions near a
/// point, brought into its tangent plane, weighted and normalized (the paper's Eq. 2, or a linear fit).
class Field_sampler {
 public:
  /// Where fewer samples lie within the radius, the support grows to this many nearest ones.
  static constexpr unsigned minimum_samples = 6;

  using Point = internal::Point;    ///< the library's 3D point type
  using Vector = internal::Vector;  ///< the library's 3D vector type

  /// The graph and the field must outlive the sampler.
  template <class NamedParameters = parameters::Default_named_parameters>
  Field_sampler(const Neighborhood_graph& graph, const Direction_field& field,
                const NamedParameters& np = parameters::default_values())
      : field_(&field), samples_(graph, field.normals(), "Field_sampler") {
    radius_ = parameters::value_or(np, CGAL::internal_np::neighbor_radius, graph.radius());
    transport_ = parameters::value_or(np, internal_np::transport_directions, true);
    min_cos_ = internal::normal_agreement_cos(np);
    vanishing_ = parameters::value_or(np, internal_np::vanishing_fraction, 0.05);
    linear_ = parameters::value_or(np, internal_np::field_interpolation, Field_interpolation::linear) == Field_interpolation::linear;
    if (!(radius_ > 0) || !std::isfinite(radius_)) throw Invalid_input("Field_sampler: the radius must be positive");
    if (!(vanishing_ >= 0 && vanishing_ < 1)) throw Invalid_input("Field_sampler: vanishing_fraction must be in [0, 1)");
  }

  /// The radius of the support (`neighbor_radius`, default the graph's radius h).
  double radius() const { return radius_; }
  /// The field's symmetry N.
  int symmetry() const { return field_->symmetry(); }

  /// The unit field direction at x (normal n), or zero.
  Vector operator()(const Point& x, const Vector& n, const Vector& along = CGAL::NULL_VECTOR) const {
    std::vector<std::uint32_t> found;
    const double support = samples_.gather(x, radius_, minimum_samples, found);
    const int N = field_->symmetry();
    const internal::Frame frame(n);
    internal::Planar reference = frame.coordinates(along);
    if (N > 1 && reference.squared_length() == 0) {  // no travel direction: the nearest sample's
      double nearest = support * support * 1.000001;
      for (const auto i : found) {
        const double d2 = CGAL::squared_distance(samples_.point(i), x);
        if (d2 < nearest && field_->is_directed(i) && field_->normal(i) * n >= min_cos_) {
          nearest = d2;
          reference = frame.coordinates(internal::bring(field_->direction(i), field_->normal(i), n, transport_));
        }
      }
    }
    internal::Planar sum;
    double total = 0;
    internal::Linear_fit fit;
    for (const auto i : found) {
      const double d2 = CGAL::squared_distance(samples_.point(i), x);
      if (!field_->is_directed(i) || field_->normal(i) * n < min_cos_) continue;
      internal::Planar z = frame.coordinates(internal::bring(field_->direction(i), field_->normal(i), n, transport_));
      const double length = std::sqrt(z.squared_length());
      if (!(length > 0)) continue;
      z = z * (1 / length);
      if (N > 1) z = nearest_rotation(z, reference, N);
      const double w = std::exp(-d2 / (support * support));
      sum += z * w;
      total += w;
      if (linear_) fit.add(frame.coordinates(samples_.point(i) - x) * (1 / support), z, w);
    }
    if (!(total > 0) || sum.squared_length() <= vanishing_ * vanishing_ * total * total) return CGAL::NULL_VECTOR;
    if (linear_) {
      const std::optional<internal::Planar> at_x = fit.value_at_origin();
      if (at_x && at_x->x * sum.x + at_x->y * sum.y > 0 && at_x->squared_length() > 0)
        return frame.vector(*at_x * (1 / std::sqrt(at_x->squared_length())));
    }
    return frame.vector(sum * (1 / std::sqrt(sum.squared_length())));
  }

 private:
  /// The rotation of z by a multiple of 2 pi / N nearest the reference (z itself if the reference is zero).
  static internal::Planar nearest_rotation(const internal::Planar& z, const internal::Planar& reference, int N) {
    internal::Planar best = z, current = z;
    double best_dot = z.x * reference.x + z.y * reference.y;
    const internal::Planar step{std::cos(2 * M_PI / N), std::sin(2 * M_PI / N)};
    for (int k = 1; k < N; ++k) {
      current = internal::complex_product(current, step);
      const double dot = current.x * reference.x + current.y * reference.y;
      if (dot > best_dot) best_dot = dot, best = current;
    }
    return best;
  }

  const Direction_field* field_;
  internal::Sample_search samples_;
  double radius_ = 0, min_cos_ = 0.5, vanishing_ = 0.05;
  bool transport_ = true, linear_ = true;
};

}  // namespace dirfield

#endif  // DIRFIELD_FIELD_SAMPLER_H
