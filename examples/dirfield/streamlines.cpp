// dirfield streamlines IN OUT.obj: streamlines at equal angles and iso-contours around every source and
// sink, as OBJ polylines (see iso_contours.h).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands.h"
#include "field_options.h"

#include <dirfield/Field_sampler.h>
#include <dirfield/IO/write_OBJ.h>
#include <dirfield/iso_contours.h>

#include <iostream>

namespace cli {
namespace {

int run_streamlines_command(const Arguments& args) {
  const Thread_limit threads(args.integer("threads", 0, 0, 1024));
  Report report;
  report.stage("read");
  Point_cloud cloud = read_point_cloud(args.positional[0]);
  const Field_setup setup = parse_field_options(args, cloud.points.size());
  const std::size_t angles = std::size_t(args.integer("angles", 16, 3, 100000));
  const std::size_t distances = std::size_t(args.integer("distances", 8, 1, 100000));
  const Tracing_setup tracing = parse_tracing_options(args, "rk4");
  if (setup.discontinuities.empty()) throw Usage_error("streamlines needs at least one --source or --sink");
  const Field_run run = run_field(cloud, setup, report);

  report.stage("streamlines");
  const dirfield::Field_sampler sample(run.graph, run.field);
  std::vector<dirfield::Iso_contours> all;
  about_input(cloud, [&] {
    with_projection(run, tracing, [&](const auto& project) {
      for (const auto& d : setup.discontinuities)
        all.push_back(dirfield::iso_contours(sample, project, d, angles, distances, tracing_parameters(setup, tracing, run)));
    });
  });
  std::vector<dirfield::IO::OBJ_polyline> lines;
  std::size_t contours = 0;
  for (const auto& c : all) {
    for (const auto& s : c.streamlines) lines.push_back({&s.points, false});
    for (const auto& pieces : c.contours)
      for (const auto& piece : pieces) {
        lines.push_back({&piece.points, piece.closed});
        ++contours;
      }
  }
  report.count("streamlines", double(all.size() * angles));
  report.count("contour_polylines", double(contours));
  report.stage("write");
  dirfield::IO::write_OBJ_polylines(args.positional[1], lines);
  report.end_stage();
  std::cout << "streamlines: " << all.size() * angles << " streamlines and " << contours << " contour polylines around "
            << all.size() << " discontinuities\n";
  finish(report, args, threads, cloud.points.size());
  return 0;
}

}  // namespace

const Command& streamlines_command() {
  std::vector<Option> options = field_options();
  options.push_back({"angles", "M", "streamlines per discontinuity, at equal angles (default 16)"});
  options.push_back({"distances", "K", "iso-contours per discontinuity, at equal distances (default 8)"});
  for (Option& o : tracing_options("rk4")) options.push_back(o);
  static const Command command{
      "streamlines",
      {"IN", "OUT.obj"},
      "Streamlines and iso-contours around every source and sink: computes the field (as 'field' does),\n"
      "traces M streamlines leaving each discontinuity at equal angles, and joins their points of equal\n"
      "distance into K contours. Writes them as OBJ polylines ('l' lines), for CloudCompare or Blender (MeshLab skips them).",
      options,
      run_streamlines_command};
  return command;
}

}  // namespace cli
