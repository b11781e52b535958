// dirfield: a map from one surface onto another with the same sources and sinks, the paper's "bijective
// mapping from one surface to the other" (the bunny onto a sphere).
//
//   dirfield::Streamline_fan fan_a(sample_a, project_a, dirfield::parameters::discontinuities(ds_a));
//   dirfield::Streamline_fan fan_b(sample_b, project_b, dirfield::parameters::discontinuities(ds_b));
//   dirfield::Surface_map a_to_b(fan_a, fan_b), b_to_a(fan_b, fan_a);   // the inverse: the fans swapped
//   dirfield::Map_image m = a_to_b(p);                                  // p near A; m.image on B
//   dirfield::Mapped_points all = dirfield::map_points(a_to_b, points, np);
//
// The discontinuities match by order within their kind: the i-th source of A goes with the i-th source of
// B, likewise the sinks (their reference directions fix where angles start on both). A point p of A gets
// its polar coordinates from A's fan (Streamline_fan.h): the source and sink its streamline joins, its
// angle theta at the source and its progress along the streamline between the two spheres (the fraction
// of its length, or the fan's progress scalar: prepare_map_surface.h uses the harmonic potential relabeled
// by the area below its levels, area_balanced_potential.h). On B,
// the fan streamline leaving the matched source at the matched angle is followed to the same progress and
// the point is projected onto B. Both fans must measure progress the same way. Inside a source's sphere p
// maps by (distance / radius, angle)
// into the matched sphere; inside a sink's sphere by (distance / radius, the angle where the mapped
// streamline enters the matched sink), so the map is continuous across every sphere's rim.
//
// A source's fan is cut into sectors by the sinks its streamlines reach (one sector, the whole circle,
// where there is a single sink). A and B must cut each source into the same cyclic sequence of sinks; the
// k-th sector of A maps onto the matched sector of B, angles scaled linearly, so the map is a bijection
// even where the sectors' sizes differ between the shapes. A source whose sequences differ is reported
// (`unmatched_sources`) and its points are unmapped, as are points the fan does not reach.
//
// Where sectors meet, their boundaries are separatrices that run into saddles, and the k-th boundary of A's
// source goes with the k-th of B's: the saddles are matched too (`saddles`). Around a saddle the polar
// coordinates hardly tell points apart (they vary with the square of the distance), so points of A within
// A's sampler radius of one map by its disc: the rim's image in p's direction, scaled toward B's saddle by
// p's distance over the radius. A disc is kept only where its rim's image winds once around B's saddle
// (elsewhere the disc would fold, and the fan's map stays).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_SURFACE_MAP_H
#define DIRFIELD_SURFACE_MAP_H

#include <dirfield/Neighborhood_graph.h>
#include <dirfield/Streamline_fan.h>
#include <dirfield/errors.h>
#include <dirfield/internal/fitting/Linear_fit.h>
#include <dirfield/internal/search/Point_tree.h>
#include <dirfield/internal/kernel.h>
#include <dirfield/internal/parallel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace dirfield {

/// A point's image under a Surface_map, with its coordinates on the first surface.
struct Map_image {
  std::optional<Surface_point> image;  ///< the image on the second surface, or nothing if the point is unmapped
  Fan_coordinates coordinates;         ///< the point's polar coordinates in the first surface's fan
};

namespace internal {

/// The indices of the sources ([0]) and of the sinks ([1]), in order.
inline std::array<std::vector<std::size_t>, 2> indices_by_kind(const std::vector<Discontinuity>& ds) {
  std::array<std::vector<std::size_t>, 2> by_kind;
  for (std::size_t i = 0; i != ds.size(); ++i) by_kind[ds[i].kind == Discontinuity::Kind::sink].push_back(i);
  return by_kind;
}

}  // namespace internal

/// Checks that the discontinuities of two surfaces can be matched: as many sources and as many sinks, and
/// at least one source. Cheap, so a program can check before it computes the fields.
/// \param a the first surface's discontinuities \param b the second surface's
/// \throws Invalid_input if they cannot be matched
inline void require_matching_discontinuities(const std::vector<Discontinuity>& a, const std::vector<Discontinuity>& b) {
  const auto ra = internal::indices_by_kind(a), rb = internal::indices_by_kind(b);
  if (ra[0].size() != rb[0].size() || ra[1].size() != rb[1].size())
    throw Invalid_input("Surface_map: the two surfaces need as many sources (" + std::to_string(ra[0].size()) +
                        " and " + std::to_string(rb[0].size()) + ") and sinks (" + std::to_string(ra[1].size()) +
                        " and " + std::to_string(rb[1].size()) + ")");
  if (ra[0].empty()) throw Invalid_input("Surface_map: the surfaces have no source");
}

/// A map from one surface (A) onto another (B) with the same sources and sinks, through their streamline
/// fans: a point of A goes to the point of B with the matched polar coordinates.
/// \tparam FanA the type of A's fan, a `Streamline_fan`
/// \tparam FanB the type of B's fan, a `Streamline_fan` (its field sampler and projection types may differ
///   from A's)
template <class FanA, class FanB>
class Surface_map {
 public:
  /// The map from A onto B, with the discontinuities matched by order within their kind, the sectors of
  /// each matched source paired, and the saddles between them matched.
  /// \param a A's fan; it must outlive the map \param b B's fan; it must outlive the map
  /// \throws Invalid_input if their discontinuities do not match (`require_matching_discontinuities`)
  Surface_map(const FanA& a, const FanB& b) : a_(&a), b_(&b) {
    const auto& da = a.discontinuities();
    require_matching_discontinuities(da, b.discontinuities());
    const auto ra = internal::indices_by_kind(da), rb = internal::indices_by_kind(b.discontinuities());
    match_.assign(da.size(), -1);
    for (int kind = 0; kind != 2; ++kind)
      for (std::size_t k = 0; k != ra[kind].size(); ++k) match_[ra[kind][k]] = int(rb[kind][k]);
    sectors_.resize(da.size());
    for (const std::size_t i : ra[0]) match_sectors(i, std::size_t(match_[i]));
    saddle_radius_ = a.sampler_radius();
    for (const std::size_t i : ra[0]) match_saddles(i, std::size_t(match_[i]));
    // A disc whose rim's image does not wind once around B's saddle would fold: those keep the fan's map.
    saddles_.erase(std::remove_if(saddles_.begin(), saddles_.end(), [&](const Saddle& x) { return !rim_winds_once(x); }),
                   saddles_.end());
  }

  /// \param i an index in A's discontinuities \pre `i` is below their number
  /// \returns the index in B's discontinuities of the one matched with `i`
  int matched(std::size_t i) const { return match_[i]; }
  /// \returns A's sources whose cyclic sequence of sinks B does not repeat (their points are unmapped)
  std::vector<std::size_t> unmatched_sources() const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i != sectors_.size(); ++i)
      if (a_->is_source(i) && !sectors_[i].matched) out.push_back(i);
    return out;
  }

  /// The coordinates on B that coordinates on A map to: the matched source and sink, the angle scaled
  /// within the matched sectors, the same progress.
  /// \param c coordinates in A's fan
  /// \returns the coordinates in B's fan; region `Fan_region::none` if `c` has no image
  Fan_coordinates map_coordinates(const Fan_coordinates& c) const {
    Fan_coordinates out;
    if (c.region == Fan_region::none || c.source < 0) return out;
    const auto theta = map_angle(std::size_t(c.source), c.theta);
    if (!theta) return out;
    out = c;
    out.source = match_[std::size_t(c.source)];
    out.sink = c.sink >= 0 ? match_[std::size_t(c.sink)] : -1;
    out.theta = *theta;
    if (c.region == Fan_region::sink) {
      const auto angle = b_->sink_angle_of(std::size_t(out.source), std::size_t(out.sink), out.theta);
      if (!angle) return Fan_coordinates{};
      out.sink_angle = *angle;
    }
    return out;
  }

  /// Maps a point of A onto B.
  /// \param p a point on (or near) A
  /// \returns its coordinates on A and its image on B (nothing where it is unmapped)
  Map_image operator()(const Point& p) const {
    Map_image m;
    m.coordinates = a_->locate(p);
    if (m.coordinates.region == Fan_region::way)
      if (const Saddle* s = saddle_near(p)) {
        m.image = image_near_saddle(p, m.coordinates, *s);
        return m;
      }
    m.image = image(m.coordinates);
    return m;
  }

  /// \returns the saddles on A where its matched sectors meet (see `Streamline_fan::saddle_at`), those
  ///   whose discs map one to one
  std::vector<Point> saddles() const {
    std::vector<Point> out;
    for (const Saddle& s : saddles_) out.push_back(s.a);
    return out;
  }
  /// \returns the radius of the saddles' discs (A's sampler radius): points of A within it of a saddle map
  ///   by the saddle's disc
  double saddle_radius() const { return saddle_radius_; }

 private:
  /// A saddle of A and its match on B (the saddle the matched separatrices run into).
  struct Saddle {
    Point a, b;
    Vector normal;  ///< A's normal at a
    int count = 1;            ///< the separatrices whose estimates were averaged
  };

  std::optional<Surface_point> image(const Fan_coordinates& c) const {
    const Fan_coordinates on_b = map_coordinates(c);
    if (on_b.region == Fan_region::none) return std::nullopt;
    return b_->point_at(on_b);
  }

  /// Each boundary between source i's sectors on A is a separatrix, and so is the matched one of B: their
  /// saddles are matched. Estimates within the saddle radius of each other (one saddle, reached from two
  /// sources) are averaged.
  void match_saddles(std::size_t i, std::size_t j) {
    const Sector_match& m = sectors_[i];
    if (!m.matched || m.a.size() < 2) return;
    for (std::size_t k = 0; k != m.a.size(); ++k) {
      const auto sa = a_->saddle_at(i, m.a[k].begin);
      const auto sb = b_->saddle_at(j, m.b[k].begin);
      if (!sa || !sb) continue;
      auto same = std::find_if(saddles_.begin(), saddles_.end(), [&](const Saddle& s) {
        return CGAL::squared_distance(s.a, sa->point) <= saddle_radius_ * saddle_radius_;
      });
      if (same == saddles_.end()) {
        saddles_.push_back({sa->point, sb->point, sa->normal});
        continue;
      }
      const double w = 1. / double(++same->count);  // the running mean
      same->a = same->a + (sa->point - same->a) * w;
      same->b = same->b + (sb->point - same->b) * w;
    }
  }

  /// Whether the images of the rim of saddle x's disc, at 64 angles, go once around B's saddle,
  /// counter-clockwise and in order (so that scaling them toward it fills the disc one-to-one).
  bool rim_winds_once(const Saddle& x) const {
    const auto on_b = b_->projection()(x.b);
    if (!on_b) return false;
    const internal::Frame fa(x.normal), fb(on_b->normal);
    constexpr int samples = 64;
    double turned = 0, previous = 0;
    for (int k = 0; k <= samples; ++k) {
      const double angle = 2 * M_PI * k / samples;
      const auto q = rim_image(x, fa.vector({std::cos(angle), std::sin(angle)}));
      if (!q) return false;
      const internal::Planar z = fb.coordinates(q->point - on_b->point);
      const double around = std::atan2(z.y, z.x);
      if (k > 0) {
        const double step = internal::ccw_angle(previous, around);
        if (step >= M_PI) return false;  // backward
        turned += step;
      }
      previous = around;
    }
    return std::abs(turned - 2 * M_PI) < 1e-6;
  }

  const Saddle* saddle_near(const Point& p) const {
    for (const Saddle& s : saddles_)
      if (CGAL::squared_distance(s.a, p) < saddle_radius_ * saddle_radius_) return &s;
    return nullptr;
  }

  /// Near a saddle the polar coordinates do not determine a point well: they are the saddle's for all
  /// the points around it, up to terms of the square of the distance, so the tracing's noise moves the
  /// images of points near a saddle far. There p maps by the saddle's disc,
  /// like a discontinuity's inside: the image of the rim point in p's direction, scaled toward B's saddle
  /// by p's distance over the radius. Continuous across the rim, and one-to-one where the rim's image
  /// winds once around B's saddle.
  std::optional<Surface_point> image_near_saddle(const Point& p, const Fan_coordinates& c, const Saddle& s) const {
    Vector offset = p - s.a;
    offset = offset - s.normal * (offset * s.normal);
    const double r = std::sqrt(offset.squared_length());
    if (!(r > 0)) return b_->projection()(s.b);
    const auto q = rim_image(s, offset / r);
    if (!q) return image(c);  // the fan's map of p itself
    return b_->projection()(s.b + (q->point - s.b) * (std::min(r, saddle_radius_) / saddle_radius_));
  }

  /// The image of the point of saddle s's rim in the tangent direction `unit`.
  std::optional<Surface_point> rim_image(const Saddle& s, const Vector& unit) const {
    const auto rim = a_->projection()(s.a + unit * saddle_radius_);
    return rim ? image(a_->locate(rim->point)) : std::nullopt;
  }

  struct Sector_match {
    bool matched = false;
    std::vector<Fan_sector> a, b;  ///< a[k] maps onto b[k]
  };

  /// Pairs source i's sectors on A with source j's on B: the cyclic shift of B's that repeats A's sinks,
  /// the one whose sector starts lie nearest A's where several do.
  void match_sectors(std::size_t i, std::size_t j) {
    Sector_match& m = sectors_[i];
    m.a = a_->sectors(i);
    const std::vector<Fan_sector> b = b_->sectors(j);
    const std::size_t n = m.a.size();
    if (n == 0 || b.size() != n) return;
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_shift = 0;
    for (std::size_t shift = 0; shift != n; ++shift) {
      bool same = true;
      double misfit = 0;
      for (std::size_t k = 0; k != n && same; ++k) {
        const Fan_sector& sb = b[(k + shift) % n];
        same = sb.sink >= 0 && match_[std::size_t(m.a[k].sink)] == sb.sink;
        const double d = internal::ccw_angle(m.a[k].begin, sb.begin);
        misfit += std::min(d, 2 * M_PI - d);
      }
      if (same && misfit < best) best = misfit, best_shift = shift;
    }
    if (best == std::numeric_limits<double>::infinity()) return;
    for (std::size_t k = 0; k != n; ++k) m.b.push_back(b[(k + best_shift) % n]);
    m.matched = true;
  }

  /// Source i's angle theta on A, on B: linear within the matched sectors.
  std::optional<double> map_angle(std::size_t i, double theta) const {
    const Sector_match& m = sectors_[i];
    if (!m.matched) return std::nullopt;
    if (m.a.size() == 1) return theta;  // the whole circle, and the reference directions match
    for (std::size_t k = 0; k != m.a.size(); ++k) {
      const double span = internal::ccw_angle(m.a[k].begin, m.a[k].end), into = internal::ccw_angle(m.a[k].begin, theta);
      if (into > span) continue;
      const double share = span > 0 ? into / span : 0;
      return internal::normalized_angle(m.b[k].begin + share * internal::ccw_angle(m.b[k].begin, m.b[k].end));
    }
    return std::nullopt;
  }

  const FanA* a_;
  const FanB* b_;
  std::vector<int> match_;
  std::vector<Sector_match> sectors_;
  std::vector<Saddle> saddles_;
  double saddle_radius_ = 0;
};

/// The images of a whole point set, in the order of its range.
struct Mapped_points {
  Point_array image;       ///< on the second surface (the point itself where unmapped)
  Vector_array normal;     ///< the second surface's normal there (zero where unmapped)
  std::vector<std::uint8_t> mapped;  ///< whether the point has an image
  std::vector<Fan_coordinates> coordinates;  ///< on the first surface
  std::size_t unmapped = 0;  ///< the number of points without an image
  bool cancelled = false;    ///< the callback stopped it (the points not reached are unmapped)
};

namespace internal {

/// The points of `points` (through `point_map` in `np`) mapped by `map_one(p, out, i)`, which fills entry i of
/// `out` for point p, in parallel; the same at any thread count. CGAL's `callback` in `np` is called with the
/// share of the points mapped, every few thousand points; when it returns false the rest stay unmapped.
template <class ConcurrencyTag, class PointRange, class NamedParameters, class MapOne>
Mapped_points map_in_chunks(const PointRange& points, const NamedParameters& np, const MapOne& map_one) {
  const Point_array p = copy_points(points, np);
  Mapped_points out;
  out.image = p;
  out.normal.assign(p.size(), Vector(0, 0, 0));
  out.mapped.assign(p.size(), 0);
  out.coordinates.resize(p.size());
  const std::function<bool(double)> callback = parameters::progress_callback(np);
  constexpr std::size_t chunk = 4096;  // the callback is asked between chunks, on this thread
  for (std::size_t first = 0; first < p.size() && !out.cancelled; first += chunk) {
    const std::size_t last = std::min(p.size(), first + chunk);
    for_each_block<ConcurrencyTag>(last - first, 64, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t i = first + begin; i != first + end; ++i) map_one(p[i], out, i);
    });
    out.cancelled = callback && !callback(double(last) / double(p.size()));
  }
  for (const auto mapped : out.mapped) out.unmapped += !mapped;
  return out;
}

}  // namespace internal

/// Maps every point of `points` by `map`, in parallel; the same at any thread count.
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam FanA the type of the map's first fan
/// \tparam FanB the type of the map's second fan
/// \tparam PointRange a model of \ref PointRange
/// \tparam NamedParameters a sequence of named parameters
/// \param map the map from A onto B
/// \param points points on (or near) A
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{point_map}
///     \cgalParamDescription{the points of the elements of `points` (any kernel)}
///     \cgalParamType{a readable \ref PointMap}
///     \cgalParamDefault{`CGAL::Identity_property_map` of the range's value type}
///   \cgalParamNEnd
///   \cgalParamNBegin{callback}
///     \cgalParamDescription{called on this thread after every 4,096 points with the share of the points
///       mapped; returning false leaves the rest unmapped (`Mapped_points::cancelled`)}
///     \cgalParamType{`std::function<bool(double)>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns per point, in the order of `points`, its image and the normal there, whether it is mapped, and
///   its coordinates on A
/// \throws Invalid_input if `points` is empty or has a non-finite coordinate
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class FanA, class FanB, class PointRange,
          class NamedParameters = parameters::Default_named_parameters>
Mapped_points map_points(const Surface_map<FanA, FanB>& map, const PointRange& points,
                         const NamedParameters& np = parameters::default_values()) {
  return internal::map_in_chunks<ConcurrencyTag>(points, np, [&](const Point& p, Mapped_points& out, std::size_t i) {
    const Map_image m = map(p);
    out.coordinates[i] = m.coordinates;
    if (!m.image) return;
    out.image[i] = m.image->point;
    out.normal[i] = m.image->normal;
    out.mapped[i] = 1;
  });
}

namespace internal {

template <class T>
struct Is_numeric_array : std::false_type {};
template <class T, std::size_t K>
struct Is_numeric_array<std::array<T, K>> : std::is_arithmetic<T> {};
/// The number of components of a value: 1 for a number, K for an array.
template <class T>
struct Components : std::integral_constant<std::size_t, 1> {};
template <class T, std::size_t K>
struct Components<std::array<T, K>> : std::integral_constant<std::size_t, K> {};

template <class T>
double component(const T& x, std::size_t c) {
  if constexpr (std::is_arithmetic_v<T>) return (void)c, double(x);
  else return double(x[c]);
}
/// Sets component c, rounded for integers.
template <class T>
void set_component(T& x, std::size_t c, double value) {
  if constexpr (std::is_arithmetic_v<T>) {
    (void)c;
    x = T(std::is_integral_v<T> ? std::round(value) : value);
  } else {
    using Element = typename T::value_type;
    x[c] = Element(std::is_integral_v<Element> ? std::round(value) : value);
  }
}

}  // namespace internal

/// How `transfer_attribute` reads the second surface's values at an image.
enum class Transfer { nearest, average };

/// The values of the second surface's points at the images of the first's: `values[k]` belongs to the
/// graph's input point k. `Transfer::average` (default; numbers and std::array of numbers) takes, per
/// component, the weighted least-squares linear fit at the image in its tangent plane (weights exp(-d^2 / h^2)
/// of the samples within the graph's radius h: the field's own), clamped to the range of the values fitted
/// (their weighted mean where they do not span the plane; the nearest sample's where none is that close);
/// `Transfer::nearest` (any copyable type) takes the nearest sample's.
/// Unmapped points get `fallback`.
/// \tparam Value a number, a `std::array` of numbers, or (with `Transfer::nearest`) any copyable type
/// \param mapped the images of the first surface's points (`map_points`)
/// \param graph the second surface's graph
/// \param values one per point of the second surface, in the order of the range `graph` was built from
/// \param fallback the value of the unmapped points
/// \param mode how the values are read at an image
/// \returns one value per point of `mapped`, in its order
/// \throws Invalid_input if `values` is not one per graph vertex, or `Transfer::average` is asked of values
///   that are not numbers or arrays of numbers
template <class Value>
std::vector<Value> transfer_attribute(const Mapped_points& mapped, const Neighborhood_graph& graph,
                                      const std::vector<Value>& values, const Value& fallback,
                                      Transfer mode = Transfer::average) {
  constexpr bool numeric = std::is_arithmetic_v<Value> || internal::Is_numeric_array<Value>::value;
  if (values.size() != graph.number_of_vertices())
    throw Invalid_input("transfer_attribute: one value per point of the second surface is needed");
  if (mode == Transfer::average && !numeric)
    throw Invalid_input("transfer_attribute: Transfer::average needs numbers or arrays of numbers");
  const internal::Point_tree tree(graph.points(), CGAL::Sequential_tag());
  std::vector<Value> out(mapped.image.size(), fallback);
  const double h = graph.radius();
  internal::for_each_block<CGAL::Parallel_if_available_tag>(out.size(), 256, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<std::pair<std::uint32_t, double>> nearest;
    std::vector<std::uint32_t> near;
    for (std::size_t i = begin; i != end; ++i) {
      if (!mapped.mapped[i]) continue;
      const Point& q = mapped.image[i];
      nearest.clear();
      tree.nearest(q, 1, nearest);
      const Value& closest = values[graph.input_index(nearest.front().first)];
      if constexpr (numeric) {
        if (mode == Transfer::nearest) {
          out[i] = closest;
          continue;
        }
        near.clear();
        tree.points_in_ball(q, h, near);
        constexpr std::size_t K = internal::Components<Value>::value;
        const internal::Frame frame(mapped.normal[i]);
        std::array<internal::Linear_fit, K> fits;
        std::array<double, K> sum{}, low, high;
        low.fill(std::numeric_limits<double>::infinity());
        high.fill(-std::numeric_limits<double>::infinity());
        double total = 0;
        for (const auto v : near) {
          const double d2 = CGAL::squared_distance(graph.point(v), q);
          if (d2 > h * h) continue;
          const double w = std::exp(-d2 / (h * h));
          const internal::Planar offset = frame.coordinates(graph.point(v) - q) * (1 / h);
          for (std::size_t c = 0; c != K; ++c) {
            const double x = internal::component(values[graph.input_index(v)], c);
            fits[c].add(offset, internal::Planar{x, 0}, w);
            sum[c] += w * x;
            low[c] = std::min(low[c], x);
            high[c] = std::max(high[c], x);
          }
          total += w;
        }
        if (!(total > 0)) {
          out[i] = closest;
          continue;
        }
        for (std::size_t c = 0; c != K; ++c) {
          const auto fitted = fits[c].value_at_origin();
          internal::set_component(out[i], c, fitted ? std::clamp(fitted->x, low[c], high[c]) : sum[c] / total);
        }
      } else {
        out[i] = closest;
      }
    }
  });
  return out;
}

}  // namespace dirfield

#endif  // DIRFIELD_SURFACE_MAP_H
