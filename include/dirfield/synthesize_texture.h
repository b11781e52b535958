// dirfield: texture synthesis on a point set, oriented by its direction field (the paper's "Texture
// synthesis", after Turk 2001 and Wei and Levoy 2001).
//
//   dirfield::IO::Image exemplar = dirfield::IO::read_exemplar("pine.pat");  // a GIMP pattern, or a PNG
//   dirfield::Texture_result texture = dirfield::synthesize_texture(graph, field, exemplar,
//       dirfield::parameters::texel_spacing(0.002).random_seed(7));
//
// Every vertex of the graph gets the color of one exemplar pixel (`source`). A vertex's grid of N x N cells
// (`texture_neighborhood`, default 7), `texel_spacing` apart (default: `default_texel_spacings` average
// spacings of the points), lies in its tangent plane, its x axis (`axis`) along one of the field's
// N-symmetric directions (`texture_direction`, default 0: the representative, the field combed along the
// visiting order so that neighbors agree) and its y axis along n x axis. The neighbors are flattened onto
// that plane (the direction to each projected and scaled to the true distance); a cell takes the color of
// the closest within 2 spacings, or none, and the center takes none. The grid is compared with the
// exemplar's windows (a torus: it wraps at the edges; the texture's x axis is the image's rows, left to
// right, its y axis the columns upward, so a texture seen from outside is not mirrored) by the mean
// squared RGB difference E over the assigned cells, and the vertex draws a window with likelihood
// exp(-(E - E_min) / (2 sigma^2)) (`color_deviation` sigma, default 0.02 of the color range), taking its
// center pixel. Random draws come from (`random_seed`, pass, vertex): the same at any thread count.
//
// The first pass visits the vertices in order of their shortest-path distance from a seed in each
// connected component, as the paper does, with two differences, both because otherwise stripes do not
// form: the seed is a patch, the vertices within N/2 texels of a random vertex,
// copied from the window of a random pixel; and a cell counts only if its closest point is colored already
// (Wei and Levoy's causal neighborhood), not if merely some colored point lies within 2 spacings. The
// vertices that do not see one another choose in parallel (`internal::texture_levels`), each seeing what
// the order shows it: the colors are those of the sequential order.
//
// `texture_search`:
//  - `Texture_search::exhaustive`, the paper's: every window of the exemplar, one pass;
//  - `Texture_search::accelerated` (default): k-coherence candidates (Tong et al. 2002; each colored one of
//    the 8 cells around the center proposes the window its pixel implies, and the `coherence_candidates`
//    windows most like that one, found by a kd-tree over PCA-reduced windows); in the first pass, where
//    none of those fits (see `search_threshold_factor`), also the `pca_candidates` windows nearest the
//    grid in that tree (Wei and Levoy's search of the whole exemplar, approximate); then
//    `refinement_passes` (default 2) passes after Wei and Levoy's multi-pass method, in which every vertex
//    chooses again with all its neighbors colored by the previous pass (in parallel). With
//    `refinement_passes(0)` it makes one pass, as the exhaustive search does: a small fraction of the
//    exhaustive pass's time (the refinement passes add some), at a lower matching error
//    (benchmark/texture compares them).
// `texture_matching_error` measures a result independently of how it was made: per vertex, the best match,
// over every exemplar window, of its whole grid.
//
// Isotropic exemplars only need the field for the frame; anisotropic ones (stripes, grain) follow it.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_SYNTHESIZE_TEXTURE_H
#define DIRFIELD_SYNTHESIZE_TEXTURE_H

#include <dirfield/Direction_field.h>
#include <dirfield/IO/Image.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/errors.h>
#include <dirfield/internal/texture/Exemplar_torus.h>
#include <dirfield/internal/search/Point_tree.h>
#include <dirfield/internal/parallel.h>
#include <dirfield/internal/texture/similarity_sets.h>
#include <dirfield/internal/texture/texture_choice.h>
#include <dirfield/internal/texture/texture_grids.h>
#include <dirfield/parameters.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dirfield {

/// How `synthesize_texture` searches the exemplar.
enum class Texture_search { exhaustive, accelerated };

/// What `synthesize_texture` returns: per vertex, the color and the exemplar pixel it came from, with the
/// grid's axis and matching error, and statistics of the run.
struct Texture_result {
  std::vector<std::array<std::uint8_t, 3>> color;  ///< per vertex (graph order)
  std::vector<std::uint32_t> source;               ///< per vertex: the exemplar pixel, y * width + x
  Vector_array axis;                     ///< per vertex: the grid's x axis (unit, tangent)
  std::vector<float> matching_error;               ///< per vertex: E of its final choice, in its final grid
  int neighborhood = 0;                            ///< N
  double texel_spacing = 0;                        ///< the spacing of the grid cells used, in world units
  int passes = 0;                                  ///< 1 plus the refinement passes
  std::size_t seeds = 0;                           ///< components started at a random pixel
  std::size_t random_choices = 0;                  ///< vertices with no colored neighbor in reach (seeds too)
  std::size_t undirected = 0;                      ///< vertices without a direction: their axis is their neighbors'
  std::size_t windows_compared = 0;                ///< over all passes
  std::size_t searched = 0;                        ///< accelerated: first-pass vertices that searched the whole exemplar
  double setup_seconds = 0;     ///< wall-clock: order, axes, grids and (accelerated) the exemplar analysis
  double analysis_seconds = 0;  ///< wall-clock, in `setup_seconds`: PCA, kd-tree and similarity sets (accelerated)
  double search_seconds = 0;    ///< wall-clock: the passes
  bool cancelled = false;       ///< the callback stopped it: the last pass done (its unreached vertices: pixel 0)

  /// \returns the mean of `matching_error` over the vertices (0 if there are none)
  double mean_matching_error() const {
    double sum = 0;
    for (float e : matching_error) sum += double(e);
    return matching_error.empty() ? 0 : sum / double(matching_error.size());
  }
};

/// The default texel spacing, in average spacings of the points: about four points per cell. At one
/// spacing the cells outnumber the points and share them, and the grids blur the texture: thin stripes
/// then match the exemplar much worse.
constexpr double default_texel_spacings = 2;

/// The accelerated search's first pass searches the whole exemplar for a vertex whose k-coherence candidates
/// all match worse than `search_threshold_factor` times the exemplar's typical match error (how closely its
/// windows match one another) and worse than `search_variance_share` times its color variance (half the
/// error between unrelated windows). The search lowers the matching error where k-coherence alone can only
/// continue the patches around a vertex, and exemplars whose windows all match well search nowhere. The
/// variance bound is for exemplars whose windows repeat exactly (typical error 0), such as stripes: there
/// a misfit comes from the field (stripes parting where the field spreads), and searching it would break
/// the stripes' spacing. The search is not made at every vertex: the best fit of the half grid seen so far
/// is not that of the whole, and some exemplars match worse for it.
constexpr double search_threshold_factor = 4;
/// The second bound of that search, a share of the exemplar's color variance (see `search_threshold_factor`).
constexpr double search_variance_share = 0.5;

/// The largest exemplar `synthesize_texture` takes: its similarity sets hold 3 N^2 floats per pixel, and
/// the exhaustive search costs a pass over all pixels per point.
constexpr std::size_t maximum_exemplar_pixels = 1 << 20;

namespace internal {

/// The named parameters of `synthesize_texture`, read and checked against their ranges (the texel spacing
/// once its default is known), and the exemplar's size checked against `maximum_exemplar_pixels`.
struct Texture_options {
  int size;                 ///< N: `texture_neighborhood`
  int which;                ///< `texture_direction`
  Texture_search search;
  int passes;               ///< `refinement_passes`
  int similar_count;        ///< `coherence_candidates`
  int searched_count;       ///< `pca_candidates`
  double sigma;             ///< `color_deviation`
  double texel_spacing;     ///< 0: the default
  std::uint64_t seed;
};

template <class NamedParameters>
Texture_options texture_options(const Direction_field& field, const IO::Image& exemplar, const NamedParameters& np) {
  using parameters::value_or;
  Texture_options o;
  o.size = value_or(np, internal_np::texture_neighborhood, 7);
  if (o.size < 3 || o.size > 31 || o.size % 2 == 0)
    throw Invalid_input("texture_neighborhood must be odd, from 3 to 31, not " + std::to_string(o.size));
  o.which = value_or(np, internal_np::texture_direction, 0);
  if (o.which < 0 || o.which >= field.symmetry())
    throw Invalid_input("texture_direction must be from 0 to " + std::to_string(field.symmetry() - 1) + " for a field of symmetry " +
                        std::to_string(field.symmetry()) + ", not " + std::to_string(o.which));
  o.search = value_or(np, internal_np::texture_search, Texture_search::accelerated);
  o.passes = value_or(np, internal_np::refinement_passes, o.search == Texture_search::accelerated ? 2 : 0);
  if (o.passes < 0 || o.passes > 100) throw Invalid_input("refinement_passes must be from 0 to 100, not " + std::to_string(o.passes));
  o.similar_count = value_or(np, internal_np::coherence_candidates, 4);
  if (o.similar_count < 0 || o.similar_count > 64)
    throw Invalid_input("coherence_candidates must be from 0 to 64, not " + std::to_string(o.similar_count));
  o.searched_count = value_or(np, internal_np::pca_candidates, 4);
  if (o.searched_count < 0 || o.searched_count > 64)
    throw Invalid_input("pca_candidates must be from 0 to 64, not " + std::to_string(o.searched_count));
  o.sigma = value_or(np, internal_np::color_deviation, 0.02);
  if (!(o.sigma > 0 && o.sigma <= 1)) throw Invalid_input("color_deviation must be in (0, 1], not " + std::to_string(o.sigma));
  if (std::size_t(exemplar.width) * std::size_t(exemplar.height) > maximum_exemplar_pixels)
    throw Invalid_input("texture exemplar of " + std::to_string(exemplar.width) + " x " + std::to_string(exemplar.height) +
                        " pixels: at most " + std::to_string(maximum_exemplar_pixels) + " (crop or scale it)");
  o.texel_spacing = value_or(np, internal_np::texel_spacing, 0.);
  o.seed = value_or(np, CGAL::internal_np::random_seed, 0u);
  return o;
}

/// The callback's view of the passes: the first pass and each refinement pass count alike. Once the callback
/// has asked to stop it is not called again, and every later question is answered with stop.
class Texture_progress {
 public:
  Texture_progress(std::function<bool(double)> callback, std::size_t vertices, int passes)
      : callback_(std::move(callback)), vertices_(vertices), passes_(passes) {}

  /// Whether to go on, `done` vertices into pass `pass` (0: the first pass).
  bool keep_going(int pass, std::size_t done) {
    if (callback_ && !cancelled_ &&
        !callback_((pass + double(done) / double(std::max<std::size_t>(vertices_, 1))) / (passes_ + 1)))
      cancelled_ = true;
    return !cancelled_;
  }
  bool cancelled() const { return cancelled_; }

 private:
  std::function<bool(double)> callback_;
  std::size_t vertices_;
  int passes_;  ///< the refinement passes
  bool cancelled_ = false;
};

/// Wall-clock seconds since `t`.
inline double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// The accelerated search's analysis of the exemplar, made once for all passes: its windows reduced by PCA
/// in a kd-tree, their similarity sets, and the matching error above which the first pass searches the whole
/// exemplar (see `search_threshold_factor`). Nothing for the exhaustive search, which compares every window.
struct Exemplar_analysis {
  std::optional<Window_pca> pca;
  Similarity_sets similar;
  double search_threshold = 0;

  template <class ConcurrencyTag>
  void analyze(const Exemplar_torus& torus, const Texture_options& o) {
    if (o.search != Texture_search::accelerated) return;
    pca.emplace(torus, o.size / 2, ConcurrencyTag());
    // At least one similar pixel each: the typical match error reads the first.
    similar = similarity_sets<ConcurrencyTag>(torus, *pca, std::size_t(std::max(o.similar_count, 1)));
    search_threshold = std::max(search_threshold_factor * typical_match_error(torus, o.size / 2, similar),
                                search_variance_share * color_variance(torus));
  }

  /// The chooser every pass draws with: k-coherence where the exemplar is analyzed, else the exhaustive search.
  Texture_chooser chooser(const Exemplar_torus& torus, const Texture_options& o) const {
    return Texture_chooser{torus, pca ? &similar : nullptr, pca ? &*pca : nullptr, o.similar_count, o.searched_count,
                           search_threshold, o.size, o.sigma, o.seed};
  }
};

/// What the passes read: the graph and the field, the first pass's visiting order, every vertex's grid of
/// neighbors, and the chooser (which holds the exemplar, N and the seed).
struct Texture_pass_inputs {
  const Neighborhood_graph& graph;
  const Direction_field& field;
  const Texture_order& order;
  const Texture_grids& grids;
  const Texture_chooser& chooser;

  Choice_scratch make_scratch() const { return Choice_scratch(chooser.exemplar.pixels()); }
};

/// The first pass's choice for vertex v, from what the order shows it. A seed patch's center takes a random
/// pixel and the rest of its patch the pixels of that window, laid out in the center's grid (a single seed
/// point would give its first neighbors grids of one color, and the texture can lock into that color);
/// every other vertex chooses from the cells whose closest point is colored already. `Tag` is the
/// parallelism of the choice itself (the exhaustive search's comparisons).
template <class Tag>
void first_pass_choice(const Texture_pass_inputs& p, std::uint32_t v, Choice_scratch& local, Texture_result& result) {
  const Exemplar_torus& torus = p.chooser.exemplar;
  const int size = p.chooser.size;
  const std::uint32_t center = p.order.patch_center[v];
  if (center == v) {
    result.source[v] = torus.random_pixel(texture_uniform(p.chooser.seed, 0, v));
    ++local.random_choices;
  } else if (center != no_cell) {
    Planar f{0, 0};
    Flattening(p.graph.point(center), p.field.normal(center), result.axis[center], result.texel_spacing)(p.graph.point(v), f);
    result.source[v] = torus.offset_pixel(result.source[center], int(std::lround(f.x)), -int(std::lround(f.y)));
  } else {
    // What the first pass sees: the cells whose closest point is colored already. (Filling every cell
    // from the closest colored point would carry the front's colors 2 spacings ahead of it, and a
    // texture so extrapolated matches best by going on unchanged: stripes widened without end.)
    const std::uint32_t* all = p.grids.of(v);
    local.causal.resize(std::size_t(size * size));
    for (int c = 0; c != size * size; ++c) local.causal[std::size_t(c)] = sees(p.order, v, all[c]) ? all[c] : no_cell;
    result.source[v] = p.chooser.choose<Tag>(v, 0, local.causal.data(), result.source, no_cell, local, result.matching_error[v]);
  }
}

/// The first pass, in order, by levels (`texture_levels`): the vertices of a level choose in parallel, which
/// is faster than vertex by vertex with each search split over the threads. The callback is asked before a
/// level once another hundredth of the vertices is done; where it stops the pass, the vertices not reached
/// keep `no_cell`.
template <class ConcurrencyTag>
void first_texture_pass(const Texture_pass_inputs& p, Texture_progress& progress, Texture_result& result) {
  const std::size_t n = p.graph.number_of_vertices();
  result.source.assign(n, no_cell);
  result.matching_error.assign(n, 0.f);
  const Texture_levels levels = texture_levels(p.order, p.grids);
  Per_thread<ConcurrencyTag, Choice_scratch> scratch([&] { return p.make_scratch(); });
  // A level of few vertices runs on this thread, its choices (the exhaustive search's) parallel inside.
  constexpr std::size_t level_block = 4;
  const std::size_t report_every = std::max<std::size_t>(1, n / 100);
  for (std::size_t l = 0, done = 0, reported = 0; l + 1 < levels.start.size(); ++l) {
    if (done >= reported) {
      if (!progress.keep_going(0, done)) break;
      reported = done + report_every;
    }
    const std::size_t begin = levels.start[l], count = levels.start[l + 1] - begin;
    if (count < 2 * level_block) {
      for (std::size_t k = begin; k != begin + count; ++k)
        first_pass_choice<ConcurrencyTag>(p, levels.vertices[k], scratch.local(), result);
    } else {
      for_each_block<ConcurrencyTag>(count, level_block, [&](std::size_t, std::size_t first, std::size_t last) {
        Choice_scratch& local = scratch.local();
        for (std::size_t k = begin + first; k != begin + last; ++k)
          first_pass_choice<CGAL::Sequential_tag>(p, levels.vertices[k], local, result);
      });
    }
    done += count;
  }
  scratch.each([&](const Choice_scratch& local) {
    result.searched += local.searches, result.windows_compared += local.compared, result.random_choices += local.random_choices;
  });
}

/// The refinement passes (Wei and Levoy's multi-pass method): every vertex chooses again, in parallel, with
/// all its neighbors as the previous pass left them. The callback is asked before each pass.
template <class ConcurrencyTag>
void refine_texture(const Texture_pass_inputs& p, int passes, Texture_progress& progress, Texture_result& result) {
  const std::size_t n = p.graph.number_of_vertices();
  for (int pass = 1; pass <= passes && progress.keep_going(pass, 0); ++pass) {
    std::vector<std::uint32_t> next(n);
    Per_thread<ConcurrencyTag, Choice_scratch> scratch([&] { return p.make_scratch(); });
    for_each_block<ConcurrencyTag>(n, 256, [&](std::size_t, std::size_t begin, std::size_t end) {
      Choice_scratch& local = scratch.local();
      for (std::size_t v = begin; v != end; ++v)
        next[v] = p.chooser.choose<CGAL::Sequential_tag>(v, pass, p.grids.of(v), result.source, result.source[v], local,
                                                         result.matching_error[v]);
    });
    scratch.each([&](const Choice_scratch& local) { result.windows_compared += local.compared; });
    result.source.swap(next);
  }
}

/// Every vertex's color, its exemplar pixel's.
inline void texture_colors(const IO::Image& exemplar, Texture_result& result) {
  result.color.resize(result.source.size());
  for (std::size_t v = 0; v != result.source.size(); ++v) {
    const std::uint8_t* c = exemplar.pixel(int(result.source[v] % std::uint32_t(exemplar.width)),
                                           int(result.source[v] / std::uint32_t(exemplar.width)));
    result.color[v] = {c[0], c[1], c[2]};
  }
}

}  // namespace internal

/// Synthesizes a texture on the graph's vertices from an exemplar, oriented by the field (see the header
/// comment for the method).
///
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \tparam NamedParameters a sequence of named parameters
/// \param graph the graph \param field a field on `graph`: its directions orient the grids
/// \param exemplar the texture to copy, a torus (it wraps around at its edges)
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{texture_neighborhood}
///     \cgalParamDescription{N: each vertex's grid has N x N cells}
///     \cgalParamType{`int`, odd, 3 to 31}
///     \cgalParamDefault{7}
///   \cgalParamNEnd
///   \cgalParamNBegin{texel_spacing}
///     \cgalParamDescription{the spacing of the grid cells, in world units (0: the default)}
///     \cgalParamType{`double`, positive and finite}
///     \cgalParamDefault{`default_texel_spacings` (2) average spacings of the points}
///   \cgalParamNEnd
///   \cgalParamNBegin{texture_direction}
///     \cgalParamDescription{which of the field's N directions is the grids' x axis (0: the representative,
///       combed along the visiting order)}
///     \cgalParamType{`int`, 0 to the field's symmetry minus 1}
///     \cgalParamDefault{0}
///   \cgalParamNEnd
///   \cgalParamNBegin{texture_search}
///     \cgalParamDescription{how the exemplar is searched: every window (the paper's), or k-coherence
///       candidates and a search of PCA-reduced windows}
///     \cgalParamType{`Texture_search`}
///     \cgalParamDefault{`Texture_search::accelerated`}
///   \cgalParamNEnd
///   \cgalParamNBegin{refinement_passes}
///     \cgalParamDescription{the passes after the first, each vertex choosing again with all its neighbors
///       colored}
///     \cgalParamType{`int`, 0 to 100}
///     \cgalParamDefault{2 with `Texture_search::accelerated`, 0 with `Texture_search::exhaustive`}
///   \cgalParamNEnd
///   \cgalParamNBegin{coherence_candidates}
///     \cgalParamDescription{with `Texture_search::accelerated`: the windows most like each k-coherence
///       candidate that are candidates too}
///     \cgalParamType{`int`, 0 to 64}
///     \cgalParamDefault{4}
///   \cgalParamNEnd
///   \cgalParamNBegin{pca_candidates}
///     \cgalParamDescription{with `Texture_search::accelerated`: in the first pass, where no k-coherence
///       candidate fits, the windows nearest the grid added as candidates}
///     \cgalParamType{`int`, 0 to 64}
///     \cgalParamDefault{4}
///   \cgalParamNEnd
///   \cgalParamNBegin{color_deviation}
///     \cgalParamDescription{sigma: a vertex draws a window with likelihood exp(-(E - E_min) / (2 sigma^2)),
///       E the mean squared difference of colors in [0, 1]}
///     \cgalParamType{`double`, in (0, 1]}
///     \cgalParamDefault{0.02}
///   \cgalParamNEnd
///   \cgalParamNBegin{random_seed}
///     \cgalParamDescription{the seed of every random draw (each from the seed, the pass and the vertex)}
///     \cgalParamType{`unsigned int`}
///     \cgalParamDefault{0}
///   \cgalParamNEnd
///   \cgalParamNBegin{callback}
///     \cgalParamDescription{called on this thread during the passes with the progress over all of them, in
///       [0, 1]; returning false stops the synthesis (`cancelled`)}
///     \cgalParamType{`std::function<bool(double)>`}
///     \cgalParamDefault{none}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns per vertex (graph order) its color, its exemplar pixel, its grid's axis and matching error,
///   and statistics of the run
/// \throws Invalid_input if the exemplar is empty or above `maximum_exemplar_pixels`, the field has another
///   size than the graph, or a parameter is out of its range
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag, class NamedParameters = parameters::Default_named_parameters>
Texture_result synthesize_texture(const Neighborhood_graph& graph, const Direction_field& field, const IO::Image& exemplar,
                                  const NamedParameters& np = parameters::default_values()) {
  const std::size_t n = graph.number_of_vertices();
  if (field.size() != n) throw Invalid_input("synthesize_texture: the field has " + std::to_string(field.size()) +
                                             " vertices, the graph " + std::to_string(n));
  const internal::Texture_options options = internal::texture_options(field, exemplar, np);
  const internal::Exemplar_torus torus(exemplar, options.size / 2);

  Texture_result result;
  internal::Texture_progress progress(parameters::progress_callback(np), n, options.passes);
  result.neighborhood = options.size;
  result.passes = 1 + options.passes;
  result.texel_spacing = options.texel_spacing;
  if (n == 0) return result;
  const internal::Point_tree tree(graph.points(), ConcurrencyTag());
  if (result.texel_spacing == 0)
    result.texel_spacing = default_texel_spacings * internal::average_spacing<ConcurrencyTag>(graph.points(), tree);
  if (!(result.texel_spacing > 0 && std::isfinite(result.texel_spacing)))
    throw Invalid_input("texel_spacing must be positive and finite, not " + std::to_string(result.texel_spacing));

  // Setup: the visiting order, the axes, every vertex's grid and (accelerated) the exemplar's analysis.
  const auto start = std::chrono::steady_clock::now();
  const internal::Texture_order order =
      internal::texture_order(graph, tree, (options.size / 2) * result.texel_spacing, options.seed);
  result.seeds = order.seeds;
  result.undirected = internal::texture_axes(graph, field, order, options.which, result.axis);
  const auto grids = internal::texture_grids<ConcurrencyTag>(graph, tree, field, result.axis, options.size, result.texel_spacing);
  internal::Exemplar_analysis analysis;
  const auto analysis_start = std::chrono::steady_clock::now();
  analysis.analyze<ConcurrencyTag>(torus, options);
  result.analysis_seconds = internal::seconds_since(analysis_start);
  const internal::Texture_chooser chooser = analysis.chooser(torus, options);
  result.setup_seconds = internal::seconds_since(start);

  const auto search_start = std::chrono::steady_clock::now();
  const internal::Texture_pass_inputs inputs{graph, field, order, grids, chooser};
  internal::first_texture_pass<ConcurrencyTag>(inputs, progress, result);
  internal::refine_texture<ConcurrencyTag>(inputs, options.passes, progress, result);
  result.search_seconds = internal::seconds_since(search_start);
  result.cancelled = progress.cancelled();
  if (result.cancelled)  // stopped in the first pass: the vertices not reached take the exemplar's first pixel
    std::replace(result.source.begin(), result.source.end(), internal::no_cell, std::uint32_t(0));
  internal::texture_colors(exemplar, result);
  return result;
}

/// Per vertex, min over every exemplar window of E for the vertex's whole grid (every neighbor colored as in
/// `texture`, the center left out): 0 where the neighborhood is a copy of part of the exemplar. The grids
/// are those of `texture` (its axes, spacing and N). Costs one exhaustive search per vertex.
/// \tparam ConcurrencyTag `CGAL::Sequential_tag`, `CGAL::Parallel_tag` or `CGAL::Parallel_if_available_tag`;
///   the result does not depend on it
/// \param graph the graph \param field the field the texture was synthesized with
/// \param exemplar the exemplar it was synthesized from \param texture the result of `synthesize_texture`
/// \returns per vertex (graph order) the error of its best match (0 for a vertex whose grid has no
///   colored cell)
/// \throws Invalid_input if the texture, the field and the graph differ in size, or the exemplar is empty
template <class ConcurrencyTag = CGAL::Parallel_if_available_tag>
std::vector<float> texture_matching_error(const Neighborhood_graph& graph, const Direction_field& field,
                                          const IO::Image& exemplar, const Texture_result& texture) {
  const std::size_t n = graph.number_of_vertices();
  if (texture.source.size() != n || texture.axis.size() != n || field.size() != n)
    throw Invalid_input("texture_matching_error: the texture, the field and the graph differ in size");
  const internal::Exemplar_torus torus(exemplar, texture.neighborhood / 2);
  const internal::Point_tree tree(graph.points(), ConcurrencyTag());
  const auto grids = internal::texture_grids<ConcurrencyTag>(graph, tree, field, texture.axis, texture.neighborhood,
                                                             texture.texel_spacing);
  std::vector<float> out(n, 0.f);
  internal::for_each_block<ConcurrencyTag>(n, 64, [&](std::size_t, std::size_t begin, std::size_t end) {
    std::vector<internal::Grid_cell> grid;
    std::vector<float> errors;
    for (std::size_t v = begin; v != end; ++v) {
      internal::grid_cells(torus, grids.of(v), texture.neighborhood, texture.source, grid);
      if (grid.empty()) continue;
      torus.all_window_errors<CGAL::Sequential_tag>(grid, errors);
      out[v] = *std::min_element(errors.begin(), errors.end());
    }
  });
  return out;
}

}  // namespace dirfield

#endif  // DIRFIELD_SYNTHESIZE_TEXTURE_H
