// The Python module: streamlines of a field (trace_streamline.h) and the iso-contours around its sources and
// sinks (iso_contours.h), on the field's own samples (Field_sampler) projected back onto the surface by
// Levin's MLS or a jet.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "bindings.h"
#include "call.h"
#include "common.h"

#include <dirfield/Field_sampler.h>
#include <dirfield/Jet_projection.h>
#include <dirfield/MLS_projection.h>
#include <dirfield/iso_contours.h>
#include <dirfield/polar_parameterization.h>
#include <dirfield/trace_streamline.h>

#include <optional>
#include <string>
#include <vector>

namespace dirfield_python {
namespace {

/// A streamline as arrays.
struct Traced {
  py::array_t<double> points, normals, arc_length;
  std::string end;
  int discontinuity = -1;
};

Traced traced(const dirfield::Streamline& s) {
  Traced t;
  t.points = rows_array(s.points.size(), [&](std::size_t i) { return s.points[i]; });
  t.normals = rows_array(s.normals.size(), [&](std::size_t i) { return s.normals[i]; });
  t.arc_length = column_array<double>(s.arc_length.size(), [&](std::size_t i) { return s.arc_length[i]; });
  t.end = dirfield::to_string(s.end);
  t.discontinuity = s.discontinuity;
  return t;
}

/// How streamlines are traced, as given from Python.
struct Tracing {
  std::optional<double> step, maximum_length;
  std::string integrator, projection;

  /// The library's tracing parameters on `field` (the step defaults to h / 4, the length to 10,000 steps).
  auto parameters(const Field& field) const {
    const double e = step.value_or(field.run.graph.radius() / 4);
    if (!(e > 0) || !std::isfinite(e)) throw py::value_error("step: expected a positive length");
    const double longest = maximum_length.value_or(10000 * e);
    if (!(longest >= 0)) throw py::value_error("maximum_length: expected a nonnegative length");
    return params::discontinuities(field.discontinuities)
        .step_length(e)
        .maximum_length(longest)
        .integrator(choice<dirfield::Integrator>("integrator", integrator,
                                                 {{"euler", dirfield::Integrator::euler}, {"rk4", dirfield::Integrator::rk4}}));
  }

  /// Calls f with the field's sampler and the projection asked for.
  template <class F>
  void with_surface(const Field& field, F&& f) const {
    const bool jet = choice<bool>("projection", projection, {{"mls", false}, {"jet", true}});
    const dirfield::Field_sampler sample(field.run.graph, field.run.field);
    if (jet)
      f(sample, dirfield::Jet_projection(field.run.graph, field.run.field.normals()));
    else
      f(sample, dirfield::MLS_projection(field.run.graph, field.run.field.normals()));
  }
};

std::vector<Traced> trace_streamlines(const Field& field, const py::object& starts, bool backward, const Tracing& tracing,
                                      long threads, const py::object& progress) {
  const Rows3 rows(starts, "starts");
  const auto np = tracing.parameters(field).backward(backward);
  Long_call call(progress, threads);
  const auto report = call.progress();
  std::vector<dirfield::Streamline> lines;
  call.run([&] {
    tracing.with_surface(field, [&](const auto& sample, const auto& project) {
      for (std::size_t k = 0; k != rows.size(); ++k) {
        lines.push_back(dirfield::trace_streamline(sample, project, rows.point(k), np));
        if (!report(double(k + 1) / double(rows.size()))) break;
      }
    });
    return 0;
  });
  std::vector<Traced> out;
  for (const auto& s : lines) out.push_back(traced(s));
  return out;
}

/// The iso-contours around one discontinuity, as arrays.
struct Contours {
  std::vector<Traced> streamlines;
  py::array_t<double> distances;
  std::vector<std::vector<py::tuple>> contours;  // per distance: (points, closed) pieces
};

std::vector<Contours> iso_contours(const Field& field, std::size_t angles, std::size_t distances, const Tracing& tracing,
                                   long threads, const py::object& progress) {
  if (field.discontinuities.empty()) throw py::value_error("iso_contours: the field has no source or sink");
  const auto np = tracing.parameters(field);
  Long_call call(progress, threads);
  const auto report = call.progress();
  std::vector<dirfield::Iso_contours> found;
  call.run([&] {
    tracing.with_surface(field, [&](const auto& sample, const auto& project) {
      for (const dirfield::Discontinuity& d : field.discontinuities) {
        found.push_back(dirfield::iso_contours(sample, project, d, angles, distances, np));
        if (!report(double(found.size()) / double(field.discontinuities.size()))) break;
      }
    });
    return 0;
  });
  std::vector<Contours> out;
  for (const auto& c : found) {
    Contours k;
    for (const auto& s : c.streamlines) k.streamlines.push_back(traced(s));
    k.distances = column_array<double>(c.distances.size(), [&](std::size_t i) { return c.distances[i]; });
    for (const auto& pieces : c.contours) {
      k.contours.emplace_back();
      for (const auto& piece : pieces)
        k.contours.back().push_back(py::make_tuple(
            rows_array(piece.points.size(), [&](std::size_t i) { return piece.points[i]; }), piece.closed));
    }
    out.push_back(std::move(k));
  }
  return out;
}

/// The paper's polar coordinates of a field's points, as arrays in input order.
struct Traced_polar {
  py::array_t<float> r, theta, t;
  py::array_t<std::int32_t> source, sink;
  std::size_t traced_points = 0, without_source = 0, without_sink = 0;
};

Traced_polar traced_polar_coordinates(const Field& field, const Tracing& tracing, long threads, const py::object& progress) {
  if (field.discontinuities.empty()) throw py::value_error("traced_polar_coordinates: the field has no source or sink");
  Long_call call(progress, threads);
  const auto np = tracing.parameters(field).callback(call.progress());
  dirfield::Polar_coordinates polar;
  call.run([&] {
    tracing.with_surface(field, [&](const auto& sample, const auto& project) {
      polar = dirfield::polar_parameterization(field.run.graph, sample, project, np);
    });
    return 0;
  });
  Traced_polar out;
  out.r = field.column<float>([&](auto v) { return polar.r[v]; });
  out.theta = field.column<float>([&](auto v) { return polar.theta[v]; });
  out.t = field.column<float>([&](auto v) { return polar.t[v]; });
  out.source = field.column<std::int32_t>([&](auto v) { return polar.source[v]; });
  out.sink = field.column<std::int32_t>([&](auto v) { return polar.sink[v]; });
  out.traced_points = polar.traced_points;
  out.without_source = polar.without_source;
  out.without_sink = polar.without_sink;
  return out;
}

constexpr const char* tracing_doc =
    "step: the length e of a step (None: h / 4). integrator: 'euler' (the paper's) or 'rk4' (fourth-order\n"
    "Runge-Kutta, every stage projected). projection: 'mls' (Levin's moving least squares) or 'jet'.\n"
    "maximum_length: where tracing ends at the latest (None: 10,000 steps). A streamline also ends where it\n"
    "enters a source or sink, leaves the surface, meets a singularity or closes a loop.\n";

}  // namespace

void bind_trace(py::module_& m) {
  py::class_<Traced>(m, "Streamline", "A streamline on the surface (see trace_streamlines).")
      .def("__len__", [](const Traced& t) { return std::size_t(t.points.shape(0)); })
      .def_readonly("points", &Traced::points, "(M, 3) float64: its points on the surface, the projected start first")
      .def_readonly("normals", &Traced::normals, "(M, 3) float64: the surface's unit normals there")
      .def_readonly("arc_length", &Traced::arc_length, "(M,) float64: the length along it from the start")
      .def_readonly("end", &Traced::end,
                    "why it ended: 'discontinuity', 'left the surface', 'singularity', 'closed loop' or 'maximum length'")
      .def_readonly("discontinuity", &Traced::discontinuity,
                    "the index of the source or sink it entered (sources first, then sinks), or -1");
  py::class_<Contours>(m, "Iso_contours", "The streamlines and contours around one source or sink (see iso_contours).")
      .def_readonly("streamlines", &Contours::streamlines, "the M streamlines leaving it at equal angles, in angle order")
      .def_readonly("distances", &Contours::distances, "(K,) float64: the distances of the contours from its center")
      .def_readonly("contours", &Contours::contours,
                    "per distance, the contour's pieces as (points, closed): one closed (M, 3) polyline, or open pieces "
                    "where streamlines end short of it");

  m.def(
      "trace_streamlines",
      [](const Field& field, const py::object& starts, bool backward, std::optional<double> step,
         const std::string& integrator, const std::string& projection, std::optional<double> maximum_length,
         long threads, const py::object& progress) {
        return trace_streamlines(field, starts, backward, {step, maximum_length, integrator, projection}, threads, progress);
      },
      "field"_a, "starts"_a, py::kw_only(), "backward"_a = false, "step"_a = py::none(), "integrator"_a = "euler",
      "projection"_a = "mls", "maximum_length"_a = py::none(), "threads"_a = 0, "progress"_a = py::none(),
      (std::string("Traces the field's streamlines from the points `starts` ((K, 3)), each start projected onto the\n"
                   "surface first; backward: against the field.\n") +
       tracing_doc + "Returns K Streamline objects (empty where a start is not near the surface).")
          .c_str());
  py::class_<Traced_polar>(m, "Traced_polar", "The paper's polar coordinates, by streamlines (see traced_polar_coordinates).")
      .def("__len__", [](const Traced_polar& p) { return std::size_t(p.r.shape(0)); })
      .def_readonly("r", &Traced_polar::r, "(N,) float32: the length of the point's streamline from its source (0 where none)")
      .def_readonly("theta", &Traced_polar::theta, "(N,) float32: the angle at which the streamline leaves its source")
      .def_readonly("t", &Traced_polar::t, "(N,) float32: the length upstream over the whole length, 0 at the source, 1 at the sink")
      .def_readonly("source", &Traced_polar::source, "(N,) int32: the source reached, its index among the field's sources and sinks (sources first), or -1")
      .def_readonly("sink", &Traced_polar::sink, "(N,) int32: the sink reached, its index among the field's sources and sinks (sources first), or -1")
      .def_readonly("traced_points", &Traced_polar::traced_points, "the points whose own streamlines were traced")
      .def_readonly("without_source", &Traced_polar::without_source, "the points whose streamline reached no source")
      .def_readonly("without_sink", &Traced_polar::without_sink, "the points whose streamline reached no sink");
  m.def(
      "traced_polar_coordinates",
      [](const Field& field, std::optional<double> step, const std::string& integrator, const std::string& projection,
         std::optional<double> maximum_length, long threads, const py::object& progress) {
        return traced_polar_coordinates(field, {step, maximum_length, integrator, projection}, threads, progress);
      },
      "field"_a, py::kw_only(), "step"_a = py::none(), "integrator"_a = "euler", "projection"_a = "mls",
      "maximum_length"_a = py::none(), "threads"_a = 0, "progress"_a = py::none(),
      (std::string("The paper's polar coordinates on any field with sources and sinks: every point's streamline\n"
                   "traced back to a source and on to a sink (reusing streamlines that pass close by), as\n"
                   "`dirfield polar --polar-method traced`. Use guide='harmonic' for a field whose streamlines all run\n"
                   "from the sources to the sinks.\n") +
       tracing_doc + "Returns a Traced_polar: r, theta, t, source, sink per input point.")
          .c_str());
  m.def(
      "iso_contours",
      [](const Field& field, std::size_t angles, std::size_t distances, std::optional<double> step,
         const std::string& integrator, const std::string& projection, std::optional<double> maximum_length,
         long threads, const py::object& progress) {
        return iso_contours(field, angles, distances, {step, maximum_length, integrator, projection}, threads, progress);
      },
      "field"_a, py::kw_only(), "angles"_a = 16, "distances"_a = 8, "step"_a = py::none(), "integrator"_a = "euler",
      "projection"_a = "mls", "maximum_length"_a = py::none(), "threads"_a = 0, "progress"_a = py::none(),
      (std::string("The iso-contours around each source and sink of the field (the paper's Figure 5): `angles`\n"
                   "streamlines leaving it at equal angles, and the contours joining their points at `distances`\n"
                   "distances from its center.\n") +
       tracing_doc + "Returns one Iso_contours per source and sink, sources first.")
          .c_str());
}

}  // namespace dirfield_python
