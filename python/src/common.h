// The Python module: what its calls share. Options as Python gives them (choices by name, sources and
// sinks as tuples, optional normals), the samples a computation starts from, and `Field`, a computed field
// with the graph it lives on.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PYTHON_COMMON_H
#define DIRFIELD_PYTHON_COMMON_H

#include "arrays.h"

#include <pybind11/stl.h>

#include <dirfield/compute_direction_field.h>
#include <dirfield/estimate_normals.h>

#include <CGAL/property_map.h>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dirfield_python {

namespace params = dirfield::parameters;
using dirfield::Point;
using dirfield::Vector;

/// `value` looked up among `choices`; a ValueError listing them otherwise.
template <class T>
T choice(const std::string& name, const std::string& value, const std::map<std::string, T>& choices) {
  const auto found = choices.find(value);
  if (found != choices.end()) return found->second;
  std::string names;
  for (const auto& [key, _] : choices) names += (names.empty() ? "'" : ", '") + key + "'";
  throw py::value_error(name + ": expected one of " + names + ", got '" + value + "'");
}

inline dirfield::Normal_orientation orientation_choice(const std::string& value) {
  return choice<dirfield::Normal_orientation>(
      "orientation", value, {{"global", dirfield::Normal_orientation::global}, {"mst", dirfield::Normal_orientation::mst}});
}

/// A point given as a sequence of three numbers.
inline Point point_of(const py::handle& object, const std::string& name) {
  const auto xyz = py::cast<std::vector<double>>(object);
  if (xyz.size() != 3) throw py::value_error(name + ": expected three coordinates, got " + std::to_string(xyz.size()));
  return {xyz[0], xyz[1], xyz[2]};
}

/// Sources and sinks given as sequences of (center, radius) or (center, radius, reference direction).
inline void add_discontinuities(const py::sequence& given, dirfield::Discontinuity::Kind kind, const std::string& name,
                         std::vector<dirfield::Discontinuity>& out) {
  for (std::size_t i = 0; i != given.size(); ++i) {
    const std::string where = name + "[" + std::to_string(i) + "]";
    const auto entry = py::cast<py::sequence>(given[i]);
    if (entry.size() != 2 && entry.size() != 3)
      throw py::value_error(where + ": expected (center, radius) or (center, radius, reference)");
    const Point center = point_of(entry[0], where + " center");
    const double radius = py::cast<double>(entry[1]);
    dirfield::Discontinuity d = kind == dirfield::Discontinuity::Kind::source ? dirfield::Discontinuity::source(center, radius)
                                                                            : dirfield::Discontinuity::sink(center, radius);
    if (entry.size() == 3) {
      const Point r = point_of(entry[2], where + " reference");
      d = d.with_reference(Vector(r.x(), r.y(), r.z()));
    }
    out.push_back(d);
  }
}

/// The rows of a normals array given for n points (a ValueError unless there are n).
inline Rows3 normal_rows(const py::object& normals, std::size_t n) {
  Rows3 rows(normals, "normals");
  if (rows.size() != n)
    throw py::value_error("normals: expected " + std::to_string(n) + " rows (one per point), got " + std::to_string(rows.size()));
  return rows;
}

/// The normals to hand to the library: the given array's rows, or zeros to be estimated.
inline std::vector<Vector> normals_of(const py::object& normals, std::size_t n) {
  if (normals.is_none()) return std::vector<Vector>(n, Vector(0, 0, 0));
  const Rows3 rows = normal_rows(normals, n);
  std::vector<Vector> out(n);
  for (std::size_t i = 0; i != n; ++i) out[i] = rows.vector(i);
  return out;
}

/// A computed field, with the graph it lives on (for further calls) and what each step reported.
struct Field {
  using Vertex = dirfield::Neighborhood_graph::Vertex;
  dirfield::Direction_field_result run;
  std::vector<dirfield::Discontinuity> discontinuities;

  std::size_t size() const { return run.graph.number_of_vertices(); }
  /// The graph vertex of input point i.
  Vertex vertex(std::size_t i) const { return vertex_of_input()[i]; }
  /// An (N, 3) array in input order, row i = per_vertex(v) for the graph vertex v of input point i.
  template <class F>
  py::array_t<double> rows(F&& per_vertex) const {
    return rows_array(size(), [&](std::size_t i) { return per_vertex(vertex_of_input()[i]); });
  }
  /// An (N,) array of T in input order, the same way.
  template <class T, class F>
  py::array_t<T> column(F&& per_vertex) const {
    return column_array<T>(size(), [&](std::size_t i) { return per_vertex(vertex_of_input()[i]); });
  }

 private:
  /// Per input point, its graph vertex: built at the first array asked for (the graph does not change).
  const std::vector<Vertex>& vertex_of_input() const {
    if (vertex_of_input_.size() != size()) {
      vertex_of_input_.resize(size());
      for (Vertex v = 0; v != size(); ++v) vertex_of_input_[run.graph.input_index(v)] = v;
    }
    return vertex_of_input_;
  }
  mutable std::vector<Vertex> vertex_of_input_;
};

/// A positive length, or a ValueError naming it.
inline void require_positive(std::optional<double> length, const std::string& name) {
  if (length && !(*length > 0)) throw py::value_error(name + ": expected a positive length");
}

/// A neighborhood graph with the unit normals of its points, built once for several calls on the same
/// points (see neighborhood_graph).
struct Graph {
  using Vertex = dirfield::Neighborhood_graph::Vertex;
  dirfield::Neighborhood_graph graph;
  dirfield::Normal_estimation_result normal_report;
  py::array_t<double> points;   // (N, 3), in input order
  std::vector<Vector> normals;  // in input order, as the library read them: unit up to rounding
  std::vector<Vertex> vertex;   // per input point, its graph vertex

  std::size_t size() const { return vertex.size(); }
};

/// The normals a call hands the library, without a copy of the given ones: the given rows read made unit,
/// as `prepare_normals` would write them back, so that its writes can be dropped; a Graph's normals as they
/// are (the library's unit normals already: made unit again they could change in the last bit); or, for
/// normals to be estimated, storage that the library writes.
class Normal_map {
 public:
  using key_type = std::size_t;
  using value_type = Vector;
  using reference = Vector;
  using category = boost::read_write_property_map_tag;

  static Normal_map given(const Rows3& rows) { return Normal_map(&rows, nullptr, nullptr); }
  static Normal_map given(const std::vector<Vector>& vectors) { return Normal_map(nullptr, vectors.data(), nullptr); }
  static Normal_map storage(std::vector<Vector>& vectors) { return Normal_map(nullptr, nullptr, &vectors); }

  friend Vector get(const Normal_map& m, std::size_t i) {
    if (m.storage_) return (*m.storage_)[i];
    if (m.vectors_) return m.vectors_[i];
    const Vector v = m.rows_->vector(i);
    return v / std::sqrt(v.squared_length());  // zero: NaN, which prepare_normals reports as a bad normal
  }
  friend void put(const Normal_map& m, std::size_t i, const Vector& n) {
    if (m.storage_) (*m.storage_)[i] = n;
  }

 private:
  Normal_map(const Rows3* rows, const Vector* vectors, std::vector<Vector>* storage)
      : rows_(rows), vectors_(vectors), storage_(storage) {}
  const Rows3* rows_;
  const Vector* vectors_;
  std::vector<Vector>* storage_;
};

/// Points as a call receives them: an (N, 3) array with optional normals and radius, or a Graph built on
/// them, whose graph and normals are then reused (normals and radius must not be given with it).
struct Samples {
  const Graph* graph;
  Rows3 rows;
  std::optional<Rows3> given_normals;
  std::vector<Vector> estimated;  // storage for the normals to be estimated
  bool estimate;
  std::optional<double> radius;

  /// `name` and `radius_name` name the arguments in errors.
  Samples(const py::object& points, const py::object& normals, std::optional<double> neighbor_radius,
          const std::string& name, const std::string& radius_name)
      : graph(py::isinstance<Graph>(points) ? &py::cast<const Graph&>(points) : nullptr),
        rows(graph ? py::object(graph->points) : points, name),
        estimate(!graph && normals.is_none()),
        radius(neighbor_radius) {
    if (graph && (radius || !normals.is_none()))
      throw py::value_error(name + ": a Graph has its own normals and radius (give neither with it)");
    require_positive(radius, radius_name);
    if (!graph && !normals.is_none()) given_normals.emplace(normal_rows(normals, rows.size()));
    if (estimate) estimated.assign(rows.size(), Vector(0, 0, 0));
  }
  std::size_t size() const { return rows.size(); }
  /// The normals for the library's `normal_map`.
  Normal_map normal_map() {
    if (graph) return Normal_map::given(graph->normals);
    return given_normals ? Normal_map::given(*given_normals) : Normal_map::storage(estimated);
  }

  /// What a harmonic computation starts from, as `dirfield polar` and `dirfield map` prepare it: the
  /// normals (the given ones made unit, or estimated and oriented by `orientation`), the neighborhood graph
  /// (of `radius`, or the default) and an undirected field carrying the normals; with a Graph, a copy of its
  /// graph and its normals. `step` names each step for the progress function. Runs without the GIL: it
  /// touches no Python object.
  void prepare(dirfield::Normal_orientation orientation, const std::function<void(const std::string&)>& step,
               dirfield::Direction_field_result& run) {
    const auto indices = row_indices(size());
    const auto np = params::point_map(Row_point_map{&rows}).normal_map(normal_map());
    if (graph) {
      run.normals = graph->normal_report;
      run.graph = graph->graph;
    } else {
      step("normals");
      run.normals = estimate ? dirfield::estimate_normals(indices, np.normal_orientation(orientation))
                             : dirfield::prepare_normals(indices, np);
      step("graph");
      run.graph = radius ? dirfield::build_neighborhood_graph(indices, np.neighbor_radius(*radius))
                         : dirfield::build_neighborhood_graph(indices, np);
    }
    run.field = dirfield::make_direction_field(indices, run.graph, np.symmetry_order(1));
  }
};

/// The sources and sinks of `sources` and `sinks`, which must be exactly one of each (a ValueError naming
/// `what` otherwise).
inline std::vector<dirfield::Discontinuity> one_source_and_sink(const py::sequence& sources, const py::sequence& sinks,
                                                               const std::string& what) {
  std::vector<dirfield::Discontinuity> ds;
  add_discontinuities(sources, dirfield::Discontinuity::Kind::source, "sources", ds);
  add_discontinuities(sinks, dirfield::Discontinuity::Kind::sink, "sinks", ds);
  if (ds.size() != 2 || ds[0].kind == ds[1].kind) throw py::value_error(what + ": needs exactly one source and one sink");
  return ds;
}

}  // namespace dirfield_python

#endif  // DIRFIELD_PYTHON_COMMON_H
