// dirfield: the FieldSampler concept (its page below), and `Field_sampler`, its model: the direction field
// anywhere near the surface.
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
// weight: at a singularity) or where no sample lies within the radius. With `Field_interpolation::linear`
// (the default of `field_interpolation`) the result is instead, where it points the same way as the sum, the
// value at x of the weighted least-squares linear fit of the same directions over their tangent-plane
// offsets: the mean is the field at the samples' weighted centroid, the fit corrects it to x.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_FIELD_SAMPLER_H
#define DIRFIELD_FIELD_SAMPLER_H

#include <dirfield/Direction_field.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/errors.h>
#include <dirfield/internal/field/Edge_weights.h>
#include <dirfield/internal/fitting/Linear_fit.h>
#include <dirfield/internal/search/Sample_search.h>
#include <dirfield/internal/fitting/tangent.h>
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

  using Point = dirfield::Point;    ///< the library's 3D point type
  using Vector = dirfield::Vector;  ///< the library's 3D vector type

  /// A sampler of `field`, read from the samples of `graph`.
  ///
  /// \tparam NamedParameters a sequence of named parameters
  /// \param graph the graph the field lives on; it must outlive the sampler
  /// \param field the direction field, one normal and direction per vertex of `graph`; it must outlive the
  ///   sampler
  /// \param np an optional sequence of named parameters among the ones listed below
  ///
  /// \cgalNamedParamsBegin
  ///   \cgalParamNBegin{neighbor_radius}
  ///     \cgalParamDescription{the radius of the support: the samples within it of the query point are
  ///       averaged (where fewer than `minimum_samples` are, the `minimum_samples` nearest, if the nearest
  ///       lies within it), with Gaussian weights of that radius}
  ///     \cgalParamType{`double`, positive and finite}
  ///     \cgalParamDefault{`graph.radius()`}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{transport_directions}
  ///     \cgalParamDescription{how a sample's direction is brought into the query point's tangent plane: by
  ///       the smallest rotation between the normals (`true`) or by projection, as in the paper (`false`)}
  ///     \cgalParamType{`bool`}
  ///     \cgalParamDefault{`true`}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{normal_agreement_angle}
  ///     \cgalParamDescription{samples whose normals differ from the query point's normal by more than this
  ///       angle, in degrees, are left out (they lie on another sheet of the surface)}
  ///     \cgalParamType{`double`, in (0, 180]}
  ///     \cgalParamDefault{60}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{vanishing_fraction}
  ///     \cgalParamDescription{the result is zero where the length of the weighted sum of the unit
  ///       directions is below this fraction of the total weight (near a singularity)}
  ///     \cgalParamType{`double`, in [0, 1)}
  ///     \cgalParamDefault{0.05}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{field_interpolation}
  ///     \cgalParamDescription{the weighted mean of the paper's Eq. 2, or its first-order correction, the
  ///       weighted least-squares linear fit evaluated at the query point}
  ///     \cgalParamType{`Field_interpolation`}
  ///     \cgalParamDefault{`Field_interpolation::linear`}
  ///   \cgalParamNEnd
  /// \cgalNamedParamsEnd
  ///
  /// \throws Invalid_input if the radius is not positive and finite, `vanishing_fraction` is outside
  ///   [0, 1), `normal_agreement_angle` is outside (0, 180], or `field` has another number of vertices than
  ///   `graph`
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

  /// \returns the radius of the support (`neighbor_radius`, by default the graph's radius h)
  double radius() const { return radius_; }
  /// \returns the field's symmetry N (1, 2 or 4)
  int symmetry() const { return field_->symmetry(); }

  /// The field at a point of the surface.
  /// \param x a point on (or near) the surface
  /// \param n the unit surface normal at `x`
  /// \param along for N > 1, the direction of travel: of its N rotations, each sample's direction counts
  ///   as the one nearest `along` (zero: nearest the nearest sample's direction); ignored for N = 1
  /// \returns the unit field direction at `x`, tangent to the plane normal to `n`, or the zero vector
  ///   where the field vanishes or no sample lies within the radius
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

/// \page FieldSampler FieldSampler
///
/// A model of FieldSampler evaluates a direction field anywhere on the surface, between the samples. The
/// algorithms that trace streamlines take one: `trace_streamline`, `polar_parameterization`,
/// `iso_contours` and `Streamline_fan`.
///
/// \section FieldSampler_requirements Requirements
///
/// For `sample` a const object of a model, `x` a `dirfield::Point` on the surface, `n` the unit
/// `dirfield::Vector` normal to the surface there and `along` a `dirfield::Vector`:
///
/// | expression | type | meaning |
/// |---|---|---|
/// | `sample(x, n, along)` | `dirfield::Vector` | the unit field direction at `x`, in the plane normal to `n`, or the zero vector where the field vanishes (a singularity) or is not known; for N > 1, the one of the N directions nearest `along`, the direction of travel (`along` zero: any of them, the same for the same `x` and `n`) |
/// | `sample.symmetry()` | `int` | N: 1 for a vector field, 2 for a line field, 4 for a cross field |
/// | `sample.radius()` | `double` | the field's scale, positive: `trace_streamline` steps a quarter of it by default, `Streamline_fan` and `polar_parameterization` size their tolerances by it |
///
/// Calls are const and thread-safe (the algorithms trace streamlines in parallel), and the same arguments
/// always give the same result. `Streamline_fan` keeps a pointer to its sampler, which must outlive the fan.
///
/// \section FieldSampler_models Models
///
/// - `Field_sampler`: the samples' directions near `x`, weighted and normalized (the paper's Eq. 2, or a
///   weighted least-squares linear fit).

}  // namespace dirfield

#endif  // DIRFIELD_FIELD_SAMPLER_H
