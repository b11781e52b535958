// dirfield texture IN EXEMPLAR OUT.ply: texture synthesis oriented by the field (see synthesize_texture.h).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands.h"
#include "field_options.h"

#include <dirfield/IO/read_exemplar.h>
#include <dirfield/synthesize_texture.h>

#include <iostream>

namespace cli {
namespace {

int run_texture_command(const Arguments& args) {
  const Thread_limit threads(args.integer("threads", 0, 0, 1024));
  Report report;
  report.stage("read");
  Point_cloud cloud = read_point_cloud(args.positional[0]);
  const dirfield::IO::Image exemplar = dirfield::IO::read_exemplar(args.positional[1]);
  const Field_setup setup = parse_field_options(args, cloud.points.size());
  const int neighborhood = int(args.integer("neighborhood", 7, 3, 31));
  if (neighborhood % 2 == 0) throw Usage_error("--neighborhood must be odd, not " + std::to_string(neighborhood));
  const double texel = args.has("texel") ? args.real("texel", 0, 1e-300, 1e300) : 0;  // 0: the default
  const int direction = int(args.integer("texture-direction", 0, 0, setup.symmetry - 1));
  const int passes = args.has("refinement-passes") ? int(args.integer("refinement-passes", 0, 0, 100)) : -1;
  const bool exhaustive = args.has("exhaustive");
  const Field_run run = run_field(cloud, setup, report);

  report.stage("texture");
  auto np = dirfield::parameters::texture_neighborhood(neighborhood)
                .texel_spacing(texel)
                .texture_direction(direction)
                .texture_search(exhaustive ? dirfield::Texture_search::exhaustive : dirfield::Texture_search::accelerated)
                .random_seed(setup.random_seed)
                .callback(report.progress());
  const dirfield::Texture_result texture =
      passes >= 0 ? dirfield::synthesize_texture(run.graph, run.field, exemplar, np.refinement_passes(passes))
                  : dirfield::synthesize_texture(run.graph, run.field, exemplar, np);
  report.count("texel_spacing", texture.texel_spacing);
  report.count("texture_passes", double(texture.passes));
  report.count("texture_seeds", double(texture.seeds));
  report.count("texture_random_choices", double(texture.random_choices));
  report.count("texture_windows_compared", double(texture.windows_compared));
  report.count("texture_searched", double(texture.searched));
  report.count("texture_mean_matching_error", texture.mean_matching_error());

  report.stage("write");
  const std::size_t n = run.graph.number_of_vertices();
  std::vector<unsigned char> red(n), green(n), blue(n);
  for (dirfield::Neighborhood_graph::Vertex v = 0; v != n; ++v) {
    const std::size_t i = run.graph.input_index(v);
    red[i] = texture.color[v][0], green[i] = texture.color[v][1], blue[i] = texture.color[v][2];
  }
  write_field(args.positional[2], cloud, field_columns(run),
              dirfield::IO::scalar_property<unsigned char>("red", CGAL::make_property_map(red)),
              dirfield::IO::scalar_property<unsigned char>("green", CGAL::make_property_map(green)),
              dirfield::IO::scalar_property<unsigned char>("blue", CGAL::make_property_map(blue)));
  report.end_stage();
  std::cout << "texture: " << n << " points, " << exemplar.width << " x " << exemplar.height << " exemplar, texel "
            << texture.texel_spacing << ", " << texture.passes << " pass(es), mean matching error " << texture.mean_matching_error()
            << "\n";
  finish(report, args, threads, n);
  return 0;
}

}  // namespace

const Command& texture_command() {
  std::vector<Option> options = field_options();
  options.push_back({"neighborhood", "N", "the grid's size, N x N cells (odd, 3 to 31; default 7)"});
  options.push_back({"texel", "S", "the grid's spacing, the texture's scale on the surface (default: 2 average spacings)"});
  options.push_back({"texture-direction", "K", "which of the field's N directions (0 to --symmetry - 1) the texture's x axis follows (default 0)"});
  options.push_back({"exhaustive", "", "the paper's search: every window of the exemplar, one pass (default: k-coherence "
                                       "candidates, a PCA search where none fits, and refinement passes)"});
  options.push_back({"refinement-passes", "P", "passes after the first, each point choosing again (default 2, or 0 with --exhaustive)"});
  static const Command command{
      "texture",
      {"IN", "EXEMPLAR", "OUT.ply"},
      "Texture synthesis on the points, oriented by the field: computes the field (as 'field' does), then\n"
      "colors every point from the exemplar (PNG or GIMP .pat, e.g. /usr/share/gimp/2.0/patterns/Wood/pine.pat),\n"
      "matching N x N grids in the tangent planes, their x axes along the field, against the exemplar.\n"
      "Writes the field's properties plus red green blue (uchar) per input point. --random-seed also seeds the texture.",
      options,
      run_texture_command};
  return command;
}

}  // namespace cli
