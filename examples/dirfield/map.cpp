// dirfield map A B OUT.ply: maps the points of A onto B, two surfaces with the same numbers of sources and
// sinks: by their harmonic charts (harmonic_map.h) where each has one source and one sink, else (or with
// --map-method fan) by streamline fans (Surface_map.h).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands.h"
#include "field_options.h"

#include <dirfield/Surface_map.h>
#include <dirfield/harmonic_map.h>
#include <dirfield/prepare_map_surface.h>

#include <algorithm>
#include <iostream>
#include <optional>

namespace cli {
namespace {

enum class Map_method { harmonic, fan };

/// One surface: its harmonic chart, or its field (harmonically guided unless --guide says otherwise, with
/// prepare_map_surface's guide weight unless --guide-weight is given) and the fan over it.
struct Side {
  Point_cloud cloud;
  Field_setup setup;
  Field_run run;
  std::optional<dirfield::Harmonic_chart> chart;
  dirfield::Map_fan streamlines;  // the fan over run's field, as prepare_map_surface builds it

  Side(const std::string& file, const Arguments& args, const std::string& prefix) : cloud(read_point_cloud(file)) {
    setup = parse_field_options(args, cloud.points.size(), prefix);
    if (args.text("guide", "").empty()) setup.guide = Field_setup::Guide::harmonic;
    if (!args.has("guide-weight")) setup.guide_weight = dirfield::map_guide_weight;  // as prepare_map_surface
    if (setup.discontinuities.empty()) throw Usage_error("map needs --" + prefix + "source and --" + prefix + "sink");
  }

  void compute(Map_method method, Report& report) {
    if (method == Map_method::harmonic) {
      run = prepare_samples(cloud, setup, report);
      report.stage("harmonic_chart");
      about_input(cloud, [&] {
        chart.emplace(dirfield::harmonic_chart(run.graph, run.field, dirfield::parameters::discontinuities(setup.discontinuities)));
      });
      return;
    }
    run = run_field(cloud, setup, report);
    if (run.spurious > 0)
      std::cerr << "map: warning: " << cloud.filename << ": " << run.spurious
                << " singularities besides the sources and sinks (saddles, where there are several of each?)\n";
    about_input(cloud, [&] {
      const auto np = dirfield::parameters::discontinuities(setup.discontinuities).callback(report.progress());
      streamlines = dirfield::build_map_fan(run.graph, run.field, run.harmonic ? &*run.harmonic : nullptr, np);
    });
  }
};

/// --map-method: harmonic by default where the surfaces have one source and one sink each (fan otherwise, or
/// when an option that shapes a direction field is given); the harmonic chart uses no direction field, so
/// those options are refused with an explicit --map-method harmonic.
Map_method map_method(const Arguments& args, const Side& a) {
  return harmonic_method(args, "map-method", "fan", a.setup.discontinuities, field_shaping_options()) ? Map_method::harmonic
                                                                                                   : Map_method::fan;
}

/// The paper's map: each point along its streamline of A's fan onto the matched one of B's.
template <class NamedParameters>
dirfield::Mapped_points map_by_fans(const Side& a, const Side& b, const NamedParameters& np, Report& report) {
  for (const Side* side : {&a, &b})
    if (!side->streamlines.fan->complete() && !side->streamlines.fan->cancelled())
      std::cerr << "map: warning: " << side->cloud.filename << ": the streamline fan stopped refining at "
                << dirfield::default_maximum_fan_lines << " streamlines (the field bends them apart); points between "
                << "its streamlines are interpolated coarsely\n";
  const dirfield::Surface_map a_to_b(*a.streamlines.fan, *b.streamlines.fan);
  for (const std::size_t s : a_to_b.unmatched_sources())
    std::cerr << "map: warning: source " << s << " reaches its sinks in another order on the second surface; its points are unmapped\n";
  report.count("fan_streamlines", double(a.streamlines.fan->number_of_lines() + b.streamlines.fan->number_of_lines()));
  return dirfield::map_points(a_to_b, a.cloud.indices, np);
}

int run_map_command(const Arguments& args) {
  const Thread_limit threads(args.integer("threads", 0, 0, 1024));
  Report report;
  Side a(args.positional[0], args, "a-"), b(args.positional[1], args, "b-");
  // Before the fields are computed: a mismatch is cheap to find and costly to find late.
  dirfield::require_matching_discontinuities(a.setup.discontinuities, b.setup.discontinuities);
  const Map_method method = map_method(args, a);
  report.stage("first surface");
  a.compute(method, report);
  report.stage("second surface");
  b.compute(method, report);
  report.stage("map");
  const auto np = dirfield::parameters::point_map(a.cloud.point_map()).callback(report.progress());
  const dirfield::Mapped_points m = method == Map_method::harmonic ? dirfield::map_points(*a.chart, *b.chart, a.cloud.indices, np)
                                                                   : map_by_fans(a, b, np, report);
  report.count("unmapped_points", double(m.unmapped));

  report.stage("write");  // throws Interrupted if the map was stopped
  const std::size_t n = a.cloud.points.size();
  std::vector<Vector> image(n);
  std::vector<float> theta(n), t(n);
  for (std::size_t i = 0; i != n; ++i) {
    image[i] = Vector(m.image[i].x(), m.image[i].y(), m.image[i].z());
    theta[i] = float(m.coordinates[i].theta);
    t[i] = float(m.coordinates[i].t);
  }
  namespace IO = dirfield::IO;
  IO::write_PLY(args.positional[2], a.cloud.indices,
                dirfield::parameters::point_map(a.cloud.point_map()).normal_map(a.cloud.normal_map()),
                IO::vector_property<float>({"mx", "my", "mz"}, CGAL::make_property_map(image)),
                IO::scalar_property<unsigned char>("mapped", CGAL::make_property_map(m.mapped)),
                IO::scalar_property<float>("theta", CGAL::make_property_map(theta)),
                IO::scalar_property<float>("t", CGAL::make_property_map(t)));
  report.end_stage();
  std::cout << "map: " << n << " points, " << n - m.unmapped << " mapped, " << m.unmapped << " unmapped\n";
  finish(report, args, threads, n);
  return 0;
}

}  // namespace

const Command& map_command() {
  std::vector<Option> options;
  for (const char* side : {"a-", "b-"})
    for (const char* kind : {"source", "sink"})
      options.push_back({std::string(side) + kind, "X,Y,Z,R[,RX,RY,RZ]",
                         std::string("a ") + kind + " on the " + (side[0] == 'a' ? "first" : "second") +
                             " surface: center, radius, optional reference direction",
                         true});
  for (const Option& o : field_options())
    if (o.name != "source" && o.name != "sink" && o.name != "directions") options.push_back(o);
  options.push_back({"map-method", "harmonic|fan",
                     "by the surfaces' harmonic charts (default with one source and one sink and no option shaping a "
                     "field: bijective where the coordinates are, no streamline traced) or by streamline fans (the "
                     "paper's; any sources and sinks)"});
  static const Command command{
      "map",
      {"A", "B", "OUT.ply"},
      "Maps the points of A onto B: the i-th source of A goes with the i-th of B, likewise the sinks. With one\n"
      "source and one sink, by default, a point goes to the point of B with the same harmonic coordinates:\n"
      "theta, the angle conjugate to the harmonic potential, and t, that potential balanced by area\n"
      "(harmonic_map.h). Otherwise (several sources or sinks, --map-method fan, or an option that shapes a\n"
      "direction field) it goes where the streamline leaving the matched source at its angle reaches the\n"
      "same progress (Surface_map.h); both fields then use --guide harmonic unless told otherwise. Writes A's\n"
      "points in input order with mx my mz (the image on B), mapped (0 where the point has no image), theta\n"
      "(angle at the source) and t.",
      options,
      run_map_command};
  return command;
}

}  // namespace cli
