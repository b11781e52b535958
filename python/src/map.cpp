// The Python module: the map between two surfaces with the same sources and sinks: by their harmonic
// charts (harmonic_map.h) with one source and one sink, as `dirfield map` computes it by default, or by
// streamline fans over two computed fields (Surface_map.h), as `dirfield map --map-method fan`; and the
// transfer of values from the second surface to the first's points.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "bindings.h"
#include "call.h"
#include "common.h"

#include <dirfield/Surface_map.h>
#include <dirfield/harmonic_map.h>
#include <dirfield/prepare_map_surface.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dirfield_python {
namespace {

/// The images of the first surface's points on the second, with the second's graph for transfers.
struct Map {
  dirfield::Mapped_points mapped;
  dirfield::Neighborhood_graph second;        // the second surface's graph
  std::vector<std::size_t> unmatched_sources;  // by fans: sources reaching their sinks in another order

  std::size_t size() const { return mapped.image.size(); }
};

/// One surface as the map reads it from Python (with the GIL held): its samples and its source and sink.
struct Surface {
  Samples samples;
  std::vector<dirfield::Discontinuity> discontinuities;

  Surface(const py::object& points, const py::object& normals, const py::sequence& sources, const py::sequence& sinks,
          std::optional<double> radius, const std::string& side)
      : samples(points, normals, radius, "points_" + side, "radius_" + side),
        discontinuities(one_source_and_sink(sources, sinks, "surface_map: surface " + side)) {}

  /// Its chart: the samples prepared as `dirfield map` does, then `harmonic_chart` (without the GIL).
  dirfield::Harmonic_chart chart(dirfield::Normal_orientation orientation, const std::function<void(const std::string&)>& step,
                                 const std::string& side, dirfield::Direction_field_result& run) {
    samples.prepare(orientation, [&](const std::string& name) { step(side + " " + name); }, run);
    step(side + " harmonic_chart");
    return dirfield::harmonic_chart(run.graph, run.field, params::discontinuities(discontinuities));
  }
};

struct Map_arguments {
  py::object points_a, points_b, normals_a, normals_b;
  py::sequence sources_a, sinks_a, sources_b, sinks_b;
  std::optional<double> radius_a, radius_b;
  std::string orientation;
};

Map surface_map(const Map_arguments& a, long threads, const py::object& progress) {
  Surface first(a.points_a, a.normals_a, a.sources_a, a.sinks_a, a.radius_a, "a");
  Surface second(a.points_b, a.normals_b, a.sources_b, a.sinks_b, a.radius_b, "b");
  const auto orientation = orientation_choice(a.orientation);
  Map out;
  Long_call call(progress, threads);
  const auto step = call.stage();
  out.mapped = call.run([&] {
    dirfield::Direction_field_result run_a, run_b;
    const auto chart_a = first.chart(orientation, step, "a", run_a);
    const auto chart_b = second.chart(orientation, step, "b", run_b);
    out.second = std::move(run_b.graph);
    step("map");
    return dirfield::map_points(chart_a, chart_b, row_indices(first.samples.size()),
                                params::point_map(Row_point_map{&first.samples.rows}).callback(call.progress()));
  });
  return out;
}

/// One surface's streamline fan over a computed field, as `dirfield map --map-method fan` builds it.
dirfield::Map_fan fan_over(const Field& f, const std::function<bool(double)>& callback) {
  return dirfield::build_map_fan(f.run.graph, f.run.field, f.run.harmonic ? &*f.run.harmonic : nullptr,
                                 params::discontinuities(f.discontinuities).callback(callback));
}

/// A Field's points, by input index.
struct Field_point_map {
  using key_type = std::size_t;
  using value_type = Point;
  using reference = const Point&;
  using category = boost::readable_property_map_tag;
  const Field* field;
  friend const Point& get(const Field_point_map& m, std::size_t i) { return m.field->run.graph.point(m.field->vertex(i)); }
};

Map fan_map(const Field& a, const Field& b, long threads, const py::object& progress) {
  dirfield::require_matching_discontinuities(a.discontinuities, b.discontinuities);
  (void)a.vertex(0);  // builds the input-to-vertex table now, with the GIL held
  Map out;
  bool complete = true;
  Long_call call(progress, threads);
  out.mapped = call.run([&] {
    const dirfield::Map_fan first = fan_over(a, call.progress()), second = fan_over(b, call.progress());
    complete = first.fan->complete() && second.fan->complete();
    const dirfield::Surface_map<dirfield::Map_fan::Fan, dirfield::Map_fan::Fan> a_to_b(*first.fan, *second.fan);
    out.unmatched_sources = a_to_b.unmatched_sources();
    return dirfield::map_points(a_to_b, row_indices(a.size()), params::point_map(Field_point_map{&a}).callback(call.progress()));
  });
  out.second = b.run.graph;
  if (!complete)
    PyErr_WarnEx(PyExc_RuntimeWarning,
                 "fan_map: a streamline fan stopped refining (the field bends its streamlines apart); points between "
                 "its streamlines are interpolated coarsely", 1);
  return out;
}

/// `values` (one row per point of the second surface: an (M,) or (M, K) array) read at the images, column by
/// column (the library fits each component on its own, so a column at a time gives the same numbers).
py::array_t<double> transfer(const Map& map, const py::array_t<double, py::array::forcecast>& values,
                             const std::string& mode, double fallback) {
  const std::size_t m = map.second.number_of_vertices();
  if (values.ndim() < 1 || values.ndim() > 2 || std::size_t(values.shape(0)) != m)
    throw py::value_error("values: expected an (M,) or (M, K) array with M = " + std::to_string(m) +
                          " (one row per point of the second surface)");
  const auto how = choice<dirfield::Transfer>("mode", mode, {{"average", dirfield::Transfer::average},
                                                             {"nearest", dirfield::Transfer::nearest}});
  const py::ssize_t columns = values.ndim() == 2 ? values.shape(1) : 1;
  const auto in = values.unchecked();
  std::vector<py::ssize_t> shape{py::ssize_t(map.size())};
  if (values.ndim() == 2) shape.push_back(columns);
  py::array_t<double> out(shape);
  double* written = out.mutable_data();
  std::vector<double> column(m);
  for (py::ssize_t c = 0; c != columns; ++c) {
    for (std::size_t k = 0; k != m; ++k) {
      column[k] = values.ndim() == 2 ? in.data(py::ssize_t(k), c)[0] : in.data(py::ssize_t(k))[0];
      if (!std::isfinite(column[k])) throw py::value_error("values: row " + std::to_string(k) + " is not finite");
    }
    std::vector<double> read;
    {
      py::gil_scoped_release release;
      read = dirfield::transfer_attribute(map.mapped, map.second, column, fallback, how);
    }
    for (std::size_t i = 0; i != read.size(); ++i) written[i * std::size_t(columns) + std::size_t(c)] = read[i];
  }
  return out;
}

}  // namespace

void bind_map(py::module_& m) {
  py::class_<Map>(m, "Map", "The images of a surface's points on another surface (see surface_map).")
      .def("__len__", &Map::size)
      .def("__repr__",
           [](const Map& map) {
             return "<dirfield.Map: " + std::to_string(map.size()) + " points, " + std::to_string(map.mapped.unmapped) +
                    " unmapped>";
           })
      .def_property_readonly(
          "image", [](const Map& map) { return rows_array(map.size(), [&](std::size_t i) { return map.mapped.image[i]; }); },
          "(N, 3) float64: per point of the first surface, its image on the second (the point itself where unmapped)")
      .def_property_readonly(
          "image_normals",
          [](const Map& map) { return rows_array(map.size(), [&](std::size_t i) { return map.mapped.normal[i]; }); },
          "(N, 3) float64: the second surface's unit normal at each image (zero where unmapped)")
      .def_property_readonly(
          "mapped", [](const Map& map) { return column_array<bool>(map.size(), [&](std::size_t i) { return map.mapped.mapped[i]; }); },
          "(N,) bool: whether the point has an image")
      .def_property_readonly("unmapped", [](const Map& map) { return map.mapped.unmapped; },
                             "the number of points without an image")
      .def_readonly("unmatched_sources", &Map::unmatched_sources,
                    "by fans: the sources that reach their sinks in another order on the second surface (their points "
                    "are unmapped); empty for surface_map")
      .def_property_readonly(
          "theta",
          [](const Map& map) { return column_array<double>(map.size(), [&](std::size_t i) { return map.mapped.coordinates[i].theta; }); },
          "(N,) float64: the point's angle about the first surface's source, in [0, 2 pi)")
      .def_property_readonly(
          "t", [](const Map& map) { return column_array<double>(map.size(), [&](std::size_t i) { return map.mapped.coordinates[i].t; }); },
          "(N,) float64: the point's height from 0 at the source to 1 at the sink, the share of the area below it")
      .def("transfer", &transfer, "values"_a, py::kw_only(), "mode"_a = "average", "fallback"_a = 0.0,
           "Values of the second surface's points read at the images of the first's.\n\n"
           "values: (M,) or (M, K) numbers, one row per point of the second surface in its input order.\n"
           "mode: 'average' (a weighted least-squares linear fit at the image in its tangent plane, weights\n"
           "  exp(-d^2 / h^2) within the graph's radius h, clamped to the range of the values fitted) or 'nearest'\n"
           "  (the nearest sample's value, for labels). fallback: the value of the unmapped points.\n"
           "Returns (N,) or (N, K) float64, one row per point of the first surface.");

  m.def("fan_map", &fan_map, "field_a"_a, "field_b"_a, py::kw_only(), "threads"_a = 0, "progress"_a = py::none(),
        "Maps the points of field_a's surface onto field_b's by streamline fans (the paper's map): a point goes\n"
        "where the streamline leaving the matched source at its angle reaches the same progress. The fields need\n"
        "the same numbers of sources and sinks (the i-th source of A goes with the i-th of B, likewise the\n"
        "sinks), any number of each; compute them as `dirfield map --map-method fan` does with\n"
        "direction_field(..., guide='harmonic', guide_weight=dirfield.MAP_GUIDE_WEIGHT): then progress runs by\n"
        "the area-balanced potential. Warns (RuntimeWarning) where a fan stopped refining.\n"
        "Returns a Map (as surface_map's; unmatched_sources lists the sources whose points are unmapped because\n"
        "they reach their sinks in another order on B).");
  m.attr("MAP_GUIDE_WEIGHT") = dirfield::map_guide_weight;
  m.def(
      "surface_map",
      [](const py::object& points_a, const py::object& points_b, const py::object& normals_a, const py::object& normals_b,
         const py::sequence& sources_a, const py::sequence& sinks_a, const py::sequence& sources_b,
         const py::sequence& sinks_b, std::optional<double> radius_a, std::optional<double> radius_b,
         const std::string& orientation, long threads, const py::object& progress) {
        return surface_map({points_a, points_b, normals_a, normals_b, sources_a, sinks_a, sources_b, sinks_b, radius_a,
                            radius_b, orientation},
                           threads, progress);
      },
      "points_a"_a, "points_b"_a, "normals_a"_a = py::none(), "normals_b"_a = py::none(), py::kw_only(),
      "sources_a"_a = py::tuple(), "sinks_a"_a = py::tuple(), "sources_b"_a = py::tuple(), "sinks_b"_a = py::tuple(),
      "radius_a"_a = py::none(), "radius_b"_a = py::none(), "orientation"_a = "global", "threads"_a = 0,
      "progress"_a = py::none(),
      "Maps the points of surface A onto surface B, each with one source and one sink (the source of A goes to\n"
      "the source of B, the sink to the sink), by their harmonic charts: a point goes to the point of B with the\n"
      "same harmonic coordinates (theta about the source, t the area balanced potential). No streamline is\n"
      "traced; the map is bijective where the coordinates are.\n\n"
      "points_a, points_b: (N, 3) and (M, 3) float64 or float32, or Graphs (neighborhood_graph) built on them.\n"
      "normals_a, normals_b: their normals, or None to estimate them (oriented as `orientation` says).\n"
      "sources_*, sinks_*: one (center, radius) each.\n"
      "radius_a, radius_b: the neighborhood graphs' radii (None: four average spacings).\n"
      "threads, progress: as in direction_field.\n"
      "Returns a Map: image, image_normals, mapped, theta, t per point of A in input order, and transfer().");
}

}  // namespace dirfield_python
