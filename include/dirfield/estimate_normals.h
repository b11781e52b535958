// dirfield: oriented normals for a point set.
//
// `estimate_normals` computes a unit normal per point with CGAL's jet fitting (`CGAL::Monge_via_jet_fitting`
// over each point and its k nearest neighbors, as `CGAL::jet_estimate_normals` does, but giving +z where
// they do not span a plane: internal/fitting/jet_fit.h), or CGAL's PCA, and orients them all at once
// (internal/normals/orient_normals.h): a consistency energy over all neighbor pairs, whose kernel tells the two
// facing sides of a thin part from one sheet, maximized by a hierarchy of clusters; each connected part
// outward by the volume it encloses; and regions of closed parts that their winding number shows inside
// out turned. CGAL's spanning-tree propagation (`CGAL::mst_orient_normals`) stays available.
//
// `prepare_normals` applies the `input_normals` policy: use the normals the input has (an error names the
// first zero or non-finite one), estimate them all, or re-estimate only the bad ones.
//
// Both work on private copies in spatial order: the user's range is never reordered (CGAL's
// `mst_orient_normals` reorders the range it is given, so it gets an index range).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_ESTIMATE_NORMALS_H
#define DIRFIELD_ESTIMATE_NORMALS_H

#include <dirfield/errors.h>
#include <dirfield/internal/search/Point_tree.h>
#include <dirfield/internal/fitting/jet_fit.h>
#include <dirfield/internal/kernel.h>
#include <dirfield/internal/normals/orient_normals.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/internal/search/spatial_order.h>
#include <dirfield/parameters.h>

#include <CGAL/mst_orient_normals.h>
#include <CGAL/pca_estimate_normals.h>
#include <CGAL/tags.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace dirfield {

/// What to do with the normals a point set comes with (named parameter `input_normals`).
enum class Input_normals {
  use,      ///< use them; a zero or non-finite normal is an error
  estimate, ///< ignore them and estimate all normals
  repair    ///< use them, and re-estimate the zero or non-finite ones
};

/// How normals are fitted (named parameter `normal_estimator`).
enum class Normal_estimator {
  jet,  ///< CGAL's jet fitting (`Monge_via_jet_fitting`, as `jet_estimate_normals`), degree `degree_fitting`: the default
  pca   ///< CGAL's principal component analysis (`pca_estimate_normals`): a plane fit
};

/// How normals are oriented (named parameter `normal_orientation`).
enum class Normal_orientation {
  /// All signs at once: a consistency energy over all neighbor pairs (the dipole kernel of the winding
  /// number) maximized by a hierarchy of clusters, each part outward by the volume it encloses, and
  /// inside-out regions of closed parts turned by their winding number. The default.
  global,
  /// CGAL's minimum spanning tree propagation (`mst_orient_normals`) from the highest point, its normal up;
  /// each part the tree does not reach from its own highest point.
  mst
};

/// What normal estimation did.
struct Normal_estimation_result {
  std::size_t estimated = 0;           ///< normals computed by fitting
  std::size_t fallbacks = 0;           ///< degenerate neighborhoods (equal or collinear points) given +z
  std::size_t components = 0;          ///< parts of the k-nearest graph, each oriented on its own
  std::size_t closed_components = 0;   ///< `global`: the parts found closed (their winding number near 1/2)
  std::size_t turned_inside_out = 0;   ///< `global`: regions of closed parts turned by their winding number
  std::size_t oriented_by_mst = 0;     ///< `mst`: oriented by the spanning tree from the highest point
  std::size_t points_in_extra_components = 0;  ///< `mst`: the points in the parts it did not reach
  std::size_t repaired = 0;            ///< with `Input_normals::repair`: given normals that were replaced
};

/// The default number of neighbors for jet fitting and orientation.
constexpr unsigned default_normal_neighbors = 18;

namespace internal {

struct Normal_options {
  Normal_estimator estimator = Normal_estimator::jet;
  unsigned neighbors = default_normal_neighbors;
  int degree = 2;
  Normal_orientation orientation = Normal_orientation::global;

  template <class NP>
  static Normal_options from(const NP& np) {
    using parameters::value_or;
    const int degree = int(value_or(np, CGAL::internal_np::degree_fitting, 2));
    if (degree < 1 || degree > 4)
      throw Invalid_input("estimate_normals: degree_fitting must be 1, 2, 3 or 4, not " + std::to_string(degree));
    return {value_or(np, internal_np::normal_estimator, Normal_estimator::jet),
            unsigned(value_or(np, internal_np::normal_neighbors, default_normal_neighbors)), degree,
            value_or(np, internal_np::normal_orientation, Normal_orientation::global)};
  }
};

// Property maps keyed by a 32-bit index into the working arrays.
using Index_point_map = boost::iterator_property_map<const Point*, boost::typed_identity_property_map<std::uint32_t>,
                                                     Point, const Point&>;
using Index_vector_map = boost::iterator_property_map<Vector*, boost::typed_identity_property_map<std::uint32_t>,
                                                      Vector, Vector&>;

/// The k nearest other points of each of `points` (stored in spatial order, for locality), and the mean
/// distance to them.
template <class ConcurrencyTag>
void nearest_neighbors(const Point_array& points, unsigned k, Neighbor_table& table, std::vector<double>& spacing) {
  const Point_tree tree(points, ConcurrencyTag());
  table.k = k;
  table.ids.assign(points.size() * k, 0);
  spacing.assign(points.size(), 0);
  for_each_block<ConcurrencyTag>(points.size(), 1024, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<std::pair<std::uint32_t, double>> near;
    for (std::size_t i = begin; i != end; ++i) {
      near.clear();
      tree.nearest(points[i], k + 1, near);
      std::uint32_t* row = table.ids.data() + i * k;
      unsigned filled = 0;
      double sum = 0;
      for (const auto& neighbor : near)
        if (neighbor.first != i && filled < k) {
          row[filled++] = neighbor.first;
          sum += std::sqrt(neighbor.second);
        }
      std::fill(row + filled, row + k, std::uint32_t(i));  // fewer found (repeated points): the point itself
      spacing[i] = filled ? sum / filled : 0;
    }
  });
}

/// The normal of the jet of `degree` fitted to each point and its neighbors in `table`, nearest first
/// (zero where they do not span a plane), and the point projected onto its jet in `surface` (the point
/// itself where there is no jet).
template <class ConcurrencyTag>
void jet_normals(const Point_array& points, const Neighbor_table& table, unsigned degree, Vector_array& normals,
                 Point_array& surface) {
  surface = points;
  for_each_block<ConcurrencyTag>(points.size(), 1024, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<Point> patch;
    for (std::size_t i = begin; i != end; ++i) {
      patch.assign(1, points[i]);  // first: the fit's origin
      for (const std::uint32_t* j = table.begin(i); j != table.end(i); ++j)
        if (*j != i) patch.push_back(points[*j]);
      if (const auto form = fit_jet(patch, degree, 1)) {
        normals[i] = form->normal_direction();
        surface[i] = form->origin();
      }
    }
  });
}

/// Each point projected along its normal onto the plane through the centroid of its neighbors in `table`.
template <class ConcurrencyTag>
void plane_projections(const Point_array& points, const Neighbor_table& table, const Vector_array& normals,
                       Point_array& surface) {
  surface.resize(points.size());
  for_each_index<ConcurrencyTag>(points.size(), [&](std::size_t i) {
    Vector centroid = points[i] - CGAL::ORIGIN;
    for (const std::uint32_t* j = table.begin(i); j != table.end(i); ++j) centroid = centroid + (points[*j] - CGAL::ORIGIN);
    centroid = centroid / double(table.k + 1);
    const Vector& n = normals[i];
    const double length2 = n.squared_length();
    surface[i] = length2 > 0 ? points[i] - ((points[i] - CGAL::ORIGIN - centroid) * n / length2) * n : points[i];
  });
}

/// Whether the scan's noise along the normals reaches half its spacing: the median distance of the points
/// to their fitted surfaces (`surface`: the points projected onto them) against the median spacing.
inline bool noisier_than_spacing(const Point_array& points, const Point_array& surface, const std::vector<double>& spacing) {
  std::vector<double> offset(points.size()), gaps = spacing;
  for (std::size_t i = 0; i != points.size(); ++i) offset[i] = std::sqrt((surface[i] - points[i]).squared_length());
  const auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  return median(offset) > 0.1 * median(gaps);
}

/// Makes `normals` unit, the fallback +z where a fit gave none; returns the fallbacks. Throws
/// `Invalid_input` when no point had a tangent plane.
inline std::size_t unit_normals(Vector_array& normals) {
  std::size_t fallbacks = 0;
  for (Vector& normal : normals) {
    const double length2 = normal.squared_length();
    if (!(length2 > 0) || !std::isfinite(length2)) {
      normal = Vector(0, 0, 1);
      ++fallbacks;
    } else {
      normal = normal / std::sqrt(length2);
    }
  }
  if (fallbacks == normals.size())
    throw Invalid_input("no point has a tangent plane: the " + std::to_string(normals.size()) +
                        " points are all equal or on one line");
  return fallbacks;
}

/// CGAL's spanning-tree orientation from the highest point, then from the highest point of each part it
/// did not reach; `points` and `normals` in spatial order.
inline void orient_by_mst(const Point_array& points, unsigned k, Vector_array& normals, Normal_estimation_result& result) {
  Index_array ids(points.size());
  std::iota(ids.begin(), ids.end(), std::uint32_t(0));
  const Index_point_map point_map(points.data());
  const Index_vector_map normal_map(normals.data());
  const auto np = CGAL::parameters::point_map(point_map).normal_map(normal_map).geom_traits(Work_kernel());
  auto first_unoriented = CGAL::mst_orient_normals(ids, k, np);
  result.oriented_by_mst = std::size_t(first_unoriented - ids.begin());
  result.components = 1;
  // Each call orients at least its range's highest point, so this loop ends.
  Index_array rest(first_unoriented, ids.end());
  while (!rest.empty()) {
    const std::size_t before = rest.size();
    rest.erase(rest.begin(), CGAL::mst_orient_normals(rest, std::min<unsigned>(k, unsigned(before)), np));
    ++result.components;
    result.points_in_extra_components += before - rest.size();
  }
}

/// Estimates and orients normals for `points` (working copies, user order) into `normals`.
template <class ConcurrencyTag>
Normal_estimation_result estimate_normals(const Point_array& points, const Normal_options& options,
                                          Vector_array& normals) {
  const std::size_t n = points.size();
  unsigned k = options.neighbors;
  int degree = options.degree;
  if (n < 3) throw Invalid_input("normal estimation needs at least 3 points, not " + std::to_string(n));
  // Jet fitting of degree d needs (d+1)(d+2)/2 points; a tiny input gets a plane fit instead.
  k = std::max(2u, std::min<unsigned>(k, unsigned(std::min<std::size_t>(n - 1, 1u << 20))));
  if ((degree + 1) * (degree + 2) / 2 > int(k) + 1) degree = 1;

  // Everything in spatial order, for locality; written back in the user's order at the end.
  Point_array sorted;
  const Index_array ids = hilbert_order<ConcurrencyTag>(points, &sorted);
  Vector_array work(n, Vector(0, 0, 0));
  Neighbor_table table;
  std::vector<double> spacing;
  nearest_neighbors<ConcurrencyTag>(sorted, k, table, spacing);
  Point_array surface;  // the points moved onto their fitted surfaces: noise off the pairs' displacements
  if (options.estimator == Normal_estimator::pca) {
    Index_array all(n);
    std::iota(all.begin(), all.end(), std::uint32_t(0));
    const auto np = CGAL::parameters::point_map(Index_point_map(sorted.data()))
                        .normal_map(Index_vector_map(work.data())).geom_traits(Work_kernel());
    CGAL::pca_estimate_normals<ConcurrencyTag>(all, k, np);
    plane_projections<ConcurrencyTag>(sorted, table, work, surface);
  } else {
    jet_normals<ConcurrencyTag>(sorted, table, unsigned(degree), work, surface);
  }
  const bool noisy = noisier_than_spacing(sorted, surface, spacing);

  Normal_estimation_result result;
  result.estimated = n;
  result.fallbacks = unit_normals(work);

  if (options.orientation == Normal_orientation::mst) {
    orient_by_mst(sorted, k, work, result);
  } else {
    const Orientation_report report = orient_globally<ConcurrencyTag>(sorted, table, spacing, noisy, work);
    result.components = report.parts;
    result.closed_components = report.closed_parts;
    result.turned_inside_out = report.inside_out;
  }
  normals.resize(n);
  for (std::size_t s = 0; s != n; ++s) normals[ids[s]] = work[s];
  return result;
}

inline bool is_valid_normal(const Vector& v) { return is_finite(v) && v.squared_length() > 0; }

/// The index of the first zero or non-finite normal, or `normals.size()`.
inline std::size_t first_invalid_normal(const Vector_array& normals) {
  return std::size_t(std::find_if_not(normals.begin(), normals.end(), is_valid_normal) - normals.begin());
}

/// Re-estimates the invalid entries of `normals`, orienting each like the sum of the valid given normals
/// among its k nearest points (or, with none, as `estimate_normals` oriented it).
template <class ConcurrencyTag>
Normal_estimation_result repair_normals(const Point_array& points, const Normal_options& options,
                                        Vector_array& normals) {
  Vector_array estimated;
  Normal_estimation_result result = estimate_normals<ConcurrencyTag>(points, options, estimated);
  const unsigned k = options.neighbors;
  const Point_tree tree(points, ConcurrencyTag());
  std::vector<std::pair<std::uint32_t, double>> near;
  std::vector<std::size_t> invalid;
  for (std::size_t i = 0; i != normals.size(); ++i)
    if (!is_valid_normal(normals[i])) invalid.push_back(i);
  for (std::size_t i : invalid) {
    near.clear();
    tree.nearest(points[i], k + 1, near);
    Vector sum(0, 0, 0);
    for (const auto& neighbor : near)
      if (is_valid_normal(normals[neighbor.first])) sum = sum + normals[neighbor.first];
    normals[i] = sum * estimated[i] < 0 ? -estimated[i] : estimated[i];
  }
  result.repaired = invalid.size();
  return result;
}

template <class PointRange, class NP>
void write_normals(PointRange& points, const NP& np, const Vector_array& normals) {
  using Helper = Np_helper<PointRange, NP>;
  static_assert(Helper::has_normal_map(), "dirfield: this function needs a normal_map named parameter");
  auto normal_map = Helper::get_normal_map(points, np);
  using User_vector = typename boost::property_traits<decltype(normal_map)>::value_type;
  std::size_t i = 0;
  for (auto&& element : points) put(normal_map, element, from_work_vector<User_vector>(normals[i++]));
}

template <class PointRange, class NP>
Vector_array read_normals(const PointRange& points, const NP& np) {
  using Helper = Np_helper<PointRange, NP>;
  static_assert(Helper::has_normal_map(), "dirfield: this function needs a normal_map named parameter");
  auto normal_map = Helper::get_normal_map(points, np);
  Vector_array normals;
  normals.reserve(points.size());
  for (const auto& element : points) normals.push_back(to_work_vector(get(normal_map, element)));
  return normals;
}

}  // namespace internal

/// Estimates an oriented unit normal for every point and writes it through the normal map. A point whose
/// neighbors do not span a plane (equal or collinear points) gets +z, counted in the result's `fallbacks`.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam PointRange a model of \ref PointRange
/// \tparam NamedParameters a sequence of named parameters
/// \param points the input points; their normals are written
/// \param np a sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{point_map}
///     \cgalParamDescription{the points of the elements of `points`}
///     \cgalParamType{a readable \ref PointMap}
///     \cgalParamDefault{`CGAL::Identity_property_map` of the range's value type}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_map}
///     \cgalParamDescription{where the normals are written (required: a missing one fails to compile)}
///     \cgalParamType{a writable \ref NormalMap}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_estimator}
///     \cgalParamDescription{how the normals are fitted: CGAL's jet fitting or its principal component
///       analysis (a plane)}
///     \cgalParamType{`Normal_estimator`}
///     \cgalParamDefault{`Normal_estimator::jet`}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_neighbors}
///     \cgalParamDescription{k, the nearest points each fit and the orientation use (at most the number
///       of points minus one, at least 2)}
///     \cgalParamType{`unsigned int`}
///     \cgalParamDefault{`default_normal_neighbors` (18)}
///   \cgalParamNEnd
///   \cgalParamNBegin{degree_fitting}
///     \cgalParamDescription{the jet's degree (`Normal_estimator::jet` only); a plane where the k + 1
///       points are fewer than the degree's (d + 1)(d + 2) / 2 coefficients}
///     \cgalParamType{`int`, 1 to 4}
///     \cgalParamDefault{2}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_orientation}
///     \cgalParamDescription{how the normals are oriented: all signs at once, or CGAL's spanning-tree
///       propagation}
///     \cgalParamType{`Normal_orientation`}
///     \cgalParamDefault{`Normal_orientation::global`}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns what the estimation did: the normals fitted, the fallbacks, the parts oriented on their own
/// \throws Invalid_input if `points` is empty, has a non-finite coordinate or fewer than 3 points, no
///   point has a tangent plane (all equal, or all on one line), or `degree_fitting` is not 1 to 4
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class PointRange,
          class NamedParameters = parameters::Default_named_parameters>
Normal_estimation_result estimate_normals(PointRange& points, const NamedParameters& np = parameters::default_values()) {
  const Point_array work = internal::copy_points(points, np);
  Vector_array normals;
  const Normal_estimation_result result =
      internal::estimate_normals<ConcurrencyTag>(work, internal::Normal_options::from(np), normals);
  internal::write_normals(points, np, normals);
  return result;
}

/// Makes sure every point has a valid normal, following the `input_normals` policy: with `use`, checks the
/// given normals; with `estimate`, calls `estimate_normals`; with `repair`, re-estimates only the zero or
/// non-finite normals, each oriented like the valid given normals among its nearest points. Valid given
/// normals are normalized in place.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam PointRange a model of \ref PointRange
/// \tparam NamedParameters a sequence of named parameters
/// \param points the input points with their normals; the normals are written back
/// \param np a sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{normal_map}
///     \cgalParamDescription{the given normals, and where the prepared ones are written (required: a
///       missing one fails to compile)}
///     \cgalParamType{a readable and writable \ref NormalMap}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
///   \cgalParamNBegin{input_normals}
///     \cgalParamDescription{the policy}
///     \cgalParamType{`Input_normals`}
///     \cgalParamDefault{`Input_normals::use`}
///   \cgalParamNEnd
///   \cgalParamNBegin{point_map}
///     \cgalParamDescription{the points (read with `Input_normals::estimate`, and with
///       `Input_normals::repair` where a normal is bad)}
///     \cgalParamType{a readable \ref PointMap}
///     \cgalParamDefault{`CGAL::Identity_property_map` of the range's value type}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_estimator}
///     \cgalParamDescription{as in `estimate_normals`, where normals are estimated}
///     \cgalParamType{`Normal_estimator`}
///     \cgalParamDefault{`Normal_estimator::jet`}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_neighbors}
///     \cgalParamDescription{as in `estimate_normals`, where normals are estimated; also the nearest points
///       a repaired normal takes its orientation from}
///     \cgalParamType{`unsigned int`}
///     \cgalParamDefault{`default_normal_neighbors` (18)}
///   \cgalParamNEnd
///   \cgalParamNBegin{degree_fitting}
///     \cgalParamDescription{as in `estimate_normals`, where normals are estimated}
///     \cgalParamType{`int`, 1 to 4}
///     \cgalParamDefault{2}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_orientation}
///     \cgalParamDescription{as in `estimate_normals`, where normals are estimated}
///     \cgalParamType{`Normal_orientation`}
///     \cgalParamDefault{`Normal_orientation::global`}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns what estimating or repairing did (all counts zero with `Input_normals::use`)
/// \throws Invalid_input with `Input_normals::use`, naming the first zero or non-finite normal; otherwise
///   what `estimate_normals` throws
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class PointRange,
          class NamedParameters = parameters::Default_named_parameters>
Normal_estimation_result prepare_normals(PointRange& points, const NamedParameters& np = parameters::default_values()) {
  using parameters::value_or;
  const Input_normals policy = value_or(np, internal_np::input_normals, Input_normals::use);
  if (policy == Input_normals::estimate) return estimate_normals<ConcurrencyTag>(points, np);

  Vector_array normals = internal::read_normals(points, np);
  Normal_estimation_result result;
  const std::size_t bad = internal::first_invalid_normal(normals);
  if (bad != normals.size()) {
    if (policy == Input_normals::use)
      throw Invalid_input("normal " + std::to_string(bad) + " is zero or not finite");
    result = internal::repair_normals<ConcurrencyTag>(internal::copy_points(points, np),
                                                      internal::Normal_options::from(np), normals);
  }
  for (Vector& normal : normals) normal = normal / std::sqrt(normal.squared_length());
  internal::write_normals(points, np, normals);
  return result;
}

}  // namespace dirfield

#endif  // DIRFIELD_ESTIMATE_NORMALS_H
