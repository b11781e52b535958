// The Python module `dirfield` (its compiled part, `dirfield._dirfield`): reading points, normals, the
// direction field and its singularities, on numpy arrays. The pipeline is the library's
// `compute_direction_field` with the named parameters the `dirfield field` program passes, so the same
// options give the same numbers.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "bindings.h"
#include "call.h"
#include "common.h"

#include <dirfield/IO/read_points.h>
#include <dirfield/compute_direction_field.h>
#include <dirfield/errors.h>
#include <dirfield/estimate_normals.h>
#include <dirfield/field_analysis.h>
#include <dirfield/harmonic_polar.h>
#include <dirfield/initial_directions.h>
#include <dirfield/version.h>

#include <CGAL/property_map.h>
#include <boost/iterator/function_output_iterator.hpp>

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dirfield_python {
namespace {

/// What the reader writes per point: its point and normal (zero when the file has none).
struct Read_element {
  Point point{0, 0, 0};
  Vector normal{0, 0, 0};
};
template <class T, T Read_element::*member>
struct Read_element_map {
  using key_type = Read_element;
  using value_type = T;
  using reference = const T&;
  using category = boost::read_write_property_map_tag;
  friend const T& get(Read_element_map, const Read_element& e) { return e.*member; }
  friend void put(Read_element_map, Read_element& e, const T& value) { e.*member = value; }
};

py::tuple read_points(const std::string& path) {
  std::vector<double> points, normals;
  const auto append = [&](const Read_element& e) {
    points.insert(points.end(), {e.point.x(), e.point.y(), e.point.z()});
    normals.insert(normals.end(), {e.normal.x(), e.normal.y(), e.normal.z()});
  };
  dirfield::IO::Point_file_info info;
  {
    py::gil_scoped_release release;
    info = dirfield::IO::read_points<Read_element>(path, boost::make_function_output_iterator(append),
                                                   params::point_map(Read_element_map<Point, &Read_element::point>())
                                                       .normal_map(Read_element_map<Vector, &Read_element::normal>()));
  }
  const py::ssize_t n = py::ssize_t(info.points);
  py::object normal_array = py::none();
  if (info.has_normals) normal_array = owning_array(std::move(normals), {n, 3});
  return py::make_tuple(owning_array(std::move(points), {n, 3}), normal_array);
}

py::array_t<double> estimate_normals(const py::object& points, unsigned neighbors, const std::string& orientation,
                                     const std::string& estimator, long threads, const py::object& progress) {
  const Rows3 rows(points, "points");
  const auto indices = row_indices(rows.size());
  std::vector<Vector> normals(rows.size(), Vector(0, 0, 0));
  const auto np = params::point_map(Row_point_map{&rows})
                      .normal_map(CGAL::make_property_map(normals))
                      .normal_neighbors(neighbors)
                      .normal_orientation(orientation_choice(orientation))
                      .normal_estimator(choice<dirfield::Normal_estimator>(
                          "estimator", estimator, {{"jet", dirfield::Normal_estimator::jet}, {"pca", dirfield::Normal_estimator::pca}}));
  Long_call call(progress, threads);
  call.run([&] { return dirfield::estimate_normals(indices, np); });
  return rows_array(normals.size(), [&](std::size_t i) { return normals[i]; });
}

struct Field_options {
  py::object normals, direction_indices, directions, free;
  py::sequence sources, sinks;
  std::string method, guide, orientation;
  double guide_weight = dirfield::default_guide_weight;
  int symmetry = 1;
  long passes = 10;
  std::optional<double> radius;
  unsigned random_seed = 0;
};

/// The user's directions as the maps the library reads: zero for no direction, all constrained but the free.
void user_directions(const Field_options& o, std::size_t n, std::vector<Vector>& given, std::vector<unsigned char>& constrained) {
  given.assign(n, Vector(0, 0, 0));
  constrained.assign(n, 1);
  if (o.directions.is_none() != o.direction_indices.is_none())
    throw py::value_error("directions and direction_indices: give both or neither");
  if (o.directions.is_none()) {
    if (!o.free.is_none()) throw py::value_error("free: needs directions and direction_indices");
    return;
  }
  const Rows3 rows(o.directions, "directions");
  const auto indices = py::cast<std::vector<long long>>(o.direction_indices);
  if (indices.size() != rows.size())
    throw py::value_error("direction_indices: expected " + std::to_string(rows.size()) + " indices (one per direction), got " +
                          std::to_string(indices.size()));
  std::vector<bool> free(rows.size(), false);
  if (!o.free.is_none()) {
    free = py::cast<std::vector<bool>>(o.free);
    if (free.size() != rows.size()) throw py::value_error("free: expected one flag per direction");
  }
  for (std::size_t k = 0; k != rows.size(); ++k) {
    if (indices[k] < 0 || std::size_t(indices[k]) >= n)
      throw py::value_error("direction_indices[" + std::to_string(k) + "]: " + std::to_string(indices[k]) +
                            " is not a point index (0 to " + std::to_string(n - 1) + ")");
    const Vector d = rows.vector(k);
    if (d == CGAL::NULL_VECTOR) throw py::value_error("directions: row " + std::to_string(k) + " is zero");
    given[std::size_t(indices[k])] = d;
    constrained[std::size_t(indices[k])] = free[k] ? 0 : 1;
  }
}

Field direction_field(const py::object& points, const Field_options& o, long threads, const py::object& progress) {
  Samples samples(points, o.normals, o.radius, "points", "radius");
  const std::size_t n = samples.size();
  Field field;
  add_discontinuities(o.sources, dirfield::Discontinuity::Kind::source, "sources", field.discontinuities);
  add_discontinuities(o.sinks, dirfield::Discontinuity::Kind::sink, "sinks", field.discontinuities);
  const auto method = choice<dirfield::Field_method>("method", o.method, {{"wavefront", dirfield::Field_method::wavefront_relaxation},
                                                                     {"multiresolution", dirfield::Field_method::multiresolution},
                                                                     {"smoothest", dirfield::Field_method::smoothest}});
  const auto guidance = choice<dirfield::Guidance>(
      "guide", o.guide, {{"none", dirfield::Guidance::none}, {"curvature", dirfield::Guidance::curvature}, {"harmonic", dirfield::Guidance::harmonic}});
  if (o.passes < 0) throw py::value_error("passes: expected a count, got " + std::to_string(o.passes));
  std::vector<Vector> given;
  std::vector<unsigned char> constrained;
  user_directions(o, n, given, constrained);
  if (guidance == dirfield::Guidance::harmonic && !o.directions.is_none())
    throw py::value_error("guide='harmonic' comes from the sources and sinks alone; it cannot take directions");

  const auto indices = row_indices(n);
  Long_call call(progress, threads);
  const auto np = params::point_map(Row_point_map{&samples.rows})
                      .normal_map(samples.normal_map())
                      .input_normals(samples.estimate ? dirfield::Input_normals::estimate : dirfield::Input_normals::use)
                      .normal_orientation(orientation_choice(o.orientation))
                      .symmetry_order(o.symmetry)
                      .discontinuities(field.discontinuities)
                      .direction_map(CGAL::make_property_map(given))
                      .point_is_constrained_map(CGAL::make_property_map(constrained))
                      .random_seed(o.random_seed)
                      .guidance(guidance)
                      .guide_weight(o.guide_weight)
                      .field_method(method)
                      .number_of_iterations(int(o.passes))
                      .callback(call.progress())
                      .stage_callback(call.stage());
  field.run = call.run([&] {
    if (samples.graph) return dirfield::compute_direction_field(indices, np.neighborhood_graph(std::cref(samples.graph->graph)));
    return samples.radius ? dirfield::compute_direction_field(indices, np.neighbor_radius(*samples.radius))
                          : dirfield::compute_direction_field(indices, np);
  });
  return field;
}

/// A graph on the points with their normals (given, or estimated), as the calls build them.
Graph neighborhood_graph(const py::object& points, const py::object& normals, std::optional<double> radius,
                         const std::string& orientation, long threads, const py::object& progress) {
  if (py::isinstance<Graph>(points)) throw py::value_error("points: already a Graph");
  Samples samples(points, normals, radius, "points", "radius");
  const auto how = orientation_choice(orientation);
  Long_call call(progress, threads);
  dirfield::Direction_field_result run = call.run([&] {
    dirfield::Direction_field_result prepared;
    samples.prepare(how, call.stage(), prepared);
    return prepared;
  });
  Graph out;
  out.vertex = run.graph.vertex_of_input();
  out.points = rows_array(out.vertex.size(), [&](std::size_t i) { return run.graph.point(out.vertex[i]); });
  // The normals as the library read them (a field made from them is the one made from the points).
  const Normal_map read = samples.normal_map();
  for (std::size_t i = 0; i != out.vertex.size(); ++i) out.normals.push_back(get(read, i));
  out.normal_report = run.normals;
  out.graph = std::move(run.graph);
  return out;
}

/// Polar coordinates about one source and one sink, with the field they come with.
struct Polar {
  Field field;
  dirfield::Polar_coordinates coordinates;
};

/// Harmonic polar coordinates as `dirfield polar` computes them with one source and one sink: normals
/// (given or estimated), the graph, then `harmonic_polar_field`.
Polar polar_coordinates(const py::object& points, const py::object& normals, const py::sequence& sources,
                        const py::sequence& sinks, std::optional<double> radius, const std::string& orientation,
                        long threads, const py::object& progress) {
  Samples samples(points, normals, radius, "points", "radius");
  const std::size_t n = samples.size();
  Polar out;
  auto& ds = out.field.discontinuities;
  ds = one_source_and_sink(sources, sinks, "polar_coordinates");
  const auto how = orientation_choice(orientation);
  const auto indices = row_indices(n);
  Long_call call(progress, threads);
  const auto step = call.stage();
  dirfield::Direction_field_result& run = out.field.run;
  out.coordinates = call.run([&] {
    samples.prepare(how, step, run);
    step("harmonic_polar");
    dirfield::Harmonic_polar_field harmonic = dirfield::harmonic_polar_field(
        indices, run.graph, run.field, params::point_map(Row_point_map{&samples.rows}).discontinuities(ds));
    run.propagation.dist = std::move(harmonic.dist);
    run.harmonic = std::move(harmonic.polar.potential);
    return std::move(harmonic.coordinates);
  });
  return out;
}

/// What `find_singularities` found, as arrays.
struct Singularities {
  py::array_t<double> positions;  // (M, 3)
  py::array_t<double> indices;    // (M,)
  std::vector<py::array_t<std::int64_t>> points;
  std::size_t not_at_discontinuities = 0;
  double index_sum = 0;
};

Singularities find_singularities(const Field& field, long threads) {
  Long_call call(py::none(), threads);
  const auto found = call.run([&] { return dirfield::find_singularities(field.run.graph, field.run.field); });
  Singularities s;
  s.positions = rows_array(found.size(), [&](std::size_t k) { return found[k].position; });
  s.indices = column_array<double>(found.size(), [&](std::size_t k) { return found[k].index; });
  for (const auto& one : found)
    s.points.push_back(column_array<std::int64_t>(one.vertices.size(), [&](std::size_t k) {
      return field.run.graph.input_index(one.vertices[k]);
    }));
  s.not_at_discontinuities = dirfield::count_spurious(found, field.discontinuities, field.run.graph.radius());
  s.index_sum = dirfield::index_sum(found);
  return s;
}

void register_errors(py::module_& m) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const dirfield::IO_error& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const dirfield::Resource_error& e) {
      PyErr_SetString(PyExc_MemoryError, e.what());
    } catch (const dirfield::Invalid_input& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  (void)m;
}

/// A Polar's property: one of its coordinates, per input point.
auto polar_column(dirfield::Large_vector<float> dirfield::Polar_coordinates::*coordinate) {
  return [coordinate](const Polar& p) { return p.field.column<float>([&](auto v) { return (p.coordinates.*coordinate)[v]; }); };
}

void bind_field(py::module_& m) {
  py::class_<Field>(m, "Field", "A direction field on a point cloud, with its neighborhood graph (see direction_field).")
      .def("__len__", &Field::size)
      .def("__repr__",
           [](const Field& f) {
             return "<dirfield.Field: " + std::to_string(f.size()) + " points, symmetry " +
                    std::to_string(f.run.field.symmetry()) + ", h = " + std::to_string(f.run.graph.radius()) + ">";
           })
      .def_property_readonly(
          "directions", [](const Field& f) { return f.rows([&](auto v) { return f.run.field.direction(v); }); },
          "(N, 3) float64: per input point its unit tangent direction (the representative one of the symmetry's)")
      .def_property_readonly(
          "normals", [](const Field& f) { return f.rows([&](auto v) { return f.run.field.normal(v); }); },
          "(N, 3) float64: the unit normals the field was computed with (the given ones normalized, or estimated)")
      .def_property_readonly(
          "dist", [](const Field& f) { return f.column<double>([&](auto v) { return f.run.propagation.dist[v]; }); },
          "(N,) float64: Eq. 1's graph distance from the initially directed points, in the points' length unit")
      .def_property_readonly(
          "constrained", [](const Field& f) { return f.column<bool>([&](auto v) { return f.run.field.is_constrained(v); }); },
          "(N,) bool: whether the point kept its initial direction")
      .def_property_readonly(
          "potential",
          [](const Field& f) -> py::object {
            if (!f.run.harmonic) return py::none();
            return f.column<double>([&](auto v) { return f.run.harmonic->potential[v]; });
          },
          "(N,) float64 with guide='harmonic': the harmonic potential, 0 on the sources and 1 on the sinks; else None")
      .def_property_readonly(
          "principal_curvatures",
          [](const Field& f) -> py::object {
            if (!f.run.curvatures) return py::none();
            const auto& c = *f.run.curvatures;
            return py::make_tuple(f.column<double>([&](auto v) { return c.k1[v]; }),
                                  f.column<double>([&](auto v) { return c.k2[v]; }));
          },
          "(k1, k2), two (N,) float64 arrays, with guide='curvature' (in inverse length units); else None")
      .def_property_readonly("radius", [](const Field& f) { return f.run.graph.radius(); },
                             "the neighborhood graph's radius h, in the points' length unit")
      .def_property_readonly("mean_neighbors", [](const Field& f) { return f.run.graph.mean_degree(); },
                             "the graph's mean number of neighbors per point")
      .def_property_readonly(
          "energy",
          [](const Field& f) -> std::vector<double> {
            if (f.run.smoothest) return {f.run.smoothest->energy};
            return f.run.relaxation.energy;
          },
          "the smoothness energy after the wavefront and after each relaxation pass (one value for "
          "method='smoothest')")
      .def_property_readonly(
          "stage_seconds",
          [](const Field& f) {
            py::dict d;
            for (const auto& [name, seconds] : f.run.stage_seconds) d[py::str(name)] = seconds;
            return d;
          },
          "the steps in the order they ran, each with its wall-clock time in seconds");

  py::class_<Graph>(m, "Graph",
                    "A neighborhood graph of a point cloud with its unit normals, built once and given to direction_field "
                    "in place of the points (see neighborhood_graph).")
      .def("__len__", &Graph::size)
      .def("__repr__",
           [](const Graph& g) {
             return "<dirfield.Graph: " + std::to_string(g.size()) + " points, h = " + std::to_string(g.graph.radius()) +
                    ", " + std::to_string(g.graph.mean_degree()) + " neighbors per point>";
           })
      .def_property_readonly("radius", [](const Graph& g) { return g.graph.radius(); },
                             "the graph's radius h, in the points' length unit")
      .def_property_readonly("mean_neighbors", [](const Graph& g) { return g.graph.mean_degree(); },
                             "the mean number of neighbors per point")
      .def_readonly("points", &Graph::points, "(N, 3) float64: the points, in input order")
      .def_property_readonly(
          "normals", [](const Graph& g) { return rows_array(g.size(), [&](std::size_t i) { return g.normals[i]; }); },
          "(N, 3) float64: the unit normals (the given ones normalized, or estimated), in input order")
      .def(
          "neighbors",
          [](const Graph& g, long long i) {
            if (i < 0 || std::size_t(i) >= g.size()) throw py::index_error("neighbors: no point " + std::to_string(i));
            const auto around = g.graph.neighbors(g.vertex[std::size_t(i)]);
            std::vector<std::int64_t> out;
            for (const auto w : around) out.push_back(std::int64_t(g.graph.input_index(w)));
            return column_array<std::int64_t>(out.size(), [&](std::size_t k) { return out[k]; });
          },
          "i"_a, "(K,) int64: the input indices of point i's neighbors (the points within h, and the nearest ones added "
                 "so that every point has a few)");

  py::class_<Polar>(m, "Polar", "Polar coordinates about one source and one sink (see polar_coordinates).")
      .def("__len__", [](const Polar& p) { return p.field.size(); })
      .def_readonly("field", &Polar::field, "the Field along the potential's gradient (with its potential)")
      .def_property_readonly("r", polar_column(&dirfield::Polar_coordinates::r),
                             "(N,) float32: the distance from the source (the graph's shortest path from its disc plus its radius)")
      .def_property_readonly("theta", polar_column(&dirfield::Polar_coordinates::theta),
                             "(N,) float32: the angle about the source in [0, 2 pi), counter-clockwise about the outward normal")
      .def_property_readonly("t", polar_column(&dirfield::Polar_coordinates::t),
                             "(N,) float32: from 0 at the source to 1 at the sink, about the share of the area below the point");

  py::class_<Singularities>(m, "Singularities", "The singularities of a field (see find_singularities).")
      .def("__len__", [](const Singularities& s) { return s.points.size(); })
      .def_readonly("positions", &Singularities::positions, "(M, 3) float64: where each lies")
      .def_readonly("indices", &Singularities::indices, "(M,) float64: each one's index (a multiple of 1/symmetry)")
      .def_readonly("points", &Singularities::points, "per singularity, the input indices of the points around it")
      .def_readonly("not_at_discontinuities", &Singularities::not_at_discontinuities,
                    "how many lie farther than their disc's radius plus h from every source and sink")
      .def_readonly("index_sum", &Singularities::index_sum, "the sum of the indices (2 on a closed genus-0 surface)");
}

}  // namespace
}  // namespace dirfield_python

PYBIND11_MODULE(_dirfield, m) {
  using namespace dirfield_python;
  namespace py = pybind11;
  using namespace pybind11::literals;
  m.doc() = "Direction fields over point-sampled geometry (Alexa, Klug, Stoll 2003): the compiled part of dirfield.";
  m.attr("__version__") = DIRFIELD_VERSION;
  register_errors(m);
  bind_field(m);
  bind_map(m);
  bind_trace(m);
  bind_output(m);
  bind_texture(m);

  m.def("read_points", &read_points, "path"_a,
        "Reads a point cloud (PLY, OFF, XYZ or PWN).\n\n"
        "Returns (points, normals): (N, 3) float64 arrays, normals None when the file has none.\n"
        "Raises OSError naming the file when it is missing, unreadable or malformed.");
  m.def("estimate_normals", &estimate_normals, "points"_a, py::kw_only(), "neighbors"_a = dirfield::default_normal_neighbors,
        "orientation"_a = "global", "estimator"_a = "jet", "threads"_a = 0, "progress"_a = py::none(),
        "Estimates unit normals of a point cloud, consistently oriented (outward on closed surfaces).\n\n"
        "points: (N, 3) float64 or float32, any memory layout (read in place).\n"
        "neighbors: the k nearest neighbors of each fit. orientation: 'global' (all signs at once, outward on\n"
        "closed parts) or 'mst' (CGAL's spanning tree). estimator: 'jet' (CGAL's jet fitting) or 'pca'.\n"
        "threads: most threads to use, 0 for all cores. progress: None or a callable progress(step, fraction).\n"
        "Returns an (N, 3) float64 array in input order.");
  m.def(
      "direction_field",
      [](const py::object& points, const py::object& normals, const py::sequence& sources, const py::sequence& sinks,
         const py::object& direction_indices, const py::object& directions, const py::object& free,
         const std::string& method, const py::object& guide, double guide_weight, int symmetry, long passes,
         std::optional<double> radius, unsigned random_seed, const std::string& orientation, long threads,
         const py::object& progress) {
        Field_options o;
        o.normals = normals;
        o.direction_indices = direction_indices;
        o.directions = directions;
        o.free = free;
        o.sources = sources;
        o.sinks = sinks;
        o.method = method;
        o.guide = guide.is_none() ? "none" : py::cast<std::string>(guide);
        o.orientation = orientation;
        o.guide_weight = guide_weight;
        o.symmetry = symmetry;
        o.passes = passes;
        o.radius = radius;
        o.random_seed = random_seed;
        return direction_field(points, o, threads, progress);
      },
      "points"_a, "normals"_a = py::none(), py::kw_only(), "sources"_a = py::tuple(), "sinks"_a = py::tuple(),
      "direction_indices"_a = py::none(), "directions"_a = py::none(), "free"_a = py::none(), "method"_a = "wavefront",
      "guide"_a = py::none(), "guide_weight"_a = dirfield::default_guide_weight, "symmetry"_a = 1, "passes"_a = 10,
      "radius"_a = py::none(), "random_seed"_a = 0, "orientation"_a = "global", "threads"_a = 0, "progress"_a = py::none(),
      "Computes a smooth tangent direction field on a point cloud.\n\n"
      "points: (N, 3) float64 or float32, any memory layout (read in place), or a Graph (neighborhood_graph)\n"
      "  built on them: then its normals and radius are used, and normals and radius must be None.\n"
      "normals: (N, 3) unit-ish normals, or None to estimate them (oriented as `orientation` says).\n"
      "sources, sinks: sequences of (center, radius) or (center, radius, reference direction): the points within\n"
      "  radius of center point away from it (source) or toward it (sink).\n"
      "direction_indices, directions, free: user directions, (K,) point indices with (K, 3) vectors; free (K,)\n"
      "  bools mark the ones that may change (default: all kept).\n"
      "method: 'wavefront' (the paper's wavefront and relaxation), 'multiresolution' or 'smoothest' (the exact\n"
      "  minimizer of the smoothness energy). guide: None, 'curvature' or 'harmonic' (the gradient of the\n"
      "  harmonic potential from the sources to the sinks), weighted by guide_weight.\n"
      "symmetry: 1 (vectors), 2 (lines) or 4 (crosses). passes: relaxation passes. radius: the neighborhood\n"
      "  radius h (None: four average spacings). random_seed: for random initial directions when none is given.\n"
      "threads: most threads to use, 0 for all cores. progress: None or a callable progress(step, fraction);\n"
      "  an exception it raises stops the call. Ctrl-C raises KeyboardInterrupt.\n"
      "Returns a Field: directions, normals, dist, constrained, potential, ... per input point in input order.\n"
      "Raises ValueError for bad arguments or arrays, MemoryError when the graph would not fit.");
  m.def("neighborhood_graph", &neighborhood_graph, "points"_a, "normals"_a = py::none(), py::kw_only(),
        "radius"_a = py::none(), "orientation"_a = "global", "threads"_a = 0, "progress"_a = py::none(),
        "Builds the neighborhood graph of a point cloud and its normals once, for several fields: give the Graph to\n"
        "direction_field in place of the points (and no normals or radius) and it skips both steps.\n\n"
        "points, normals, radius, orientation, threads, progress: as in direction_field.\n"
        "Returns a Graph: radius, mean_neighbors, points, normals, neighbors(i).");
  m.def("polar_coordinates", &polar_coordinates, "points"_a, "normals"_a = py::none(), py::kw_only(),
        "sources"_a = py::tuple(), "sinks"_a = py::tuple(), "radius"_a = py::none(), "orientation"_a = "global",
        "threads"_a = 0, "progress"_a = py::none(),
        "Harmonic polar coordinates about one source and one sink (two sparse solves, no streamline traced).\n\n"
        "points (or a Graph), normals, sources, sinks, radius, orientation, threads, progress: as in\n"
        "direction_field; exactly one source and one sink. Returns a Polar: r, theta, t per input point, and the\n"
        "field (the potential's gradient) as a Field.");
  m.def("find_singularities", &find_singularities, "field"_a, py::kw_only(), "threads"_a = 0,
        "Finds the singularities of a field: where its turning around a small loop is not zero.\n\n"
        "Returns a Singularities: positions (M, 3), indices (M,), the points around each, the count not at a\n"
        "source or sink, and the index sum.");
}
