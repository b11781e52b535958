// Example: texture synthesis on the Stanford bunny (the paper's Figures 7 and 8). The field is harmonically
// guided from a source on the head to a sink under the front feet; one anisotropic exemplar (GIMP's tree
// bark, its ridges made to follow the field) and one isotropic (GIMP's leopard, which only takes the
// field's frame) are synthesized on the bunny's 37,706 points with the accelerated search.
//
//   texture_bunny [OUT_FOLDER]   (default: the current folder) writes, for bark and leopard,
//     texture_bunny_NAME.ply (x y z nx ny nz red green blue, in the input's order) and texture_bunny_NAME.png
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include <dirfield/IO/read_exemplar.h>
#include <dirfield/IO/write_PLY.h>
#include <dirfield/compute_direction_field.h>
#include <dirfield/render_points.h>
#include <dirfield/synthesize_texture.h>

#include <bunny_and_sphere.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <chrono>
#include <iostream>

using Setup = dirfield_programs::Bunny_and_sphere<CGAL::Exact_predicates_inexact_constructions_kernel>;

namespace {

/// The image turned a quarter counter-clockwise: bark's ridges run down the image, and the texture's x axis
/// (the image's rows) is the one that follows the field.
dirfield::IO::Image quarter_turn(const dirfield::IO::Image& image) {
  dirfield::IO::Image out(image.height, image.width);
  for (int y = 0; y != image.height; ++y)
    for (int x = 0; x != image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      std::copy(p, p + 3, out.pixel(y, image.width - 1 - x));
    }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? std::string(argv[1]) + "/" : "";
  try {
    auto bunny = Setup::read_bunny();
    const auto result = dirfield::compute_direction_field(bunny, Setup::np().discontinuities(Setup::head_to_feet()).guidance(dirfield::Guidance::harmonic));

    const std::vector<std::pair<std::string, dirfield::IO::Image>> exemplars = {
        {"bark", quarter_turn(dirfield::IO::read_exemplar(dirfield_data::file("patterns/bark.pat")))},
        {"leopard", dirfield::IO::read_exemplar(dirfield_data::file("patterns/leopard.pat"))}};
    for (const auto& [name, exemplar] : exemplars) {
      const auto start = std::chrono::steady_clock::now();
      const auto texture = dirfield::synthesize_texture(result.graph, result.field, exemplar, dirfield::parameters::random_seed(1u));
      std::cout << name << " (" << exemplar.width << " x " << exemplar.height << "): "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s, texel "
                << texture.texel_spacing << ", mean matching error " << texture.mean_matching_error() << "\n";

      // The graph's order (the picture's) and the input's (the PLY's).
      const std::vector<dirfield::internal::Point> points(result.graph.points().begin(), result.graph.points().end());
      const std::vector<dirfield::internal::Vector> normals(result.field.normals().begin(), result.field.normals().end());
      std::vector<std::size_t> in_input_order(points.size());
      for (std::uint32_t v = 0; v != points.size(); ++v) in_input_order[result.graph.input_index(v)] = v;
      dirfield::IO::write_PLY(out + "texture_bunny_" + name + ".ply", in_input_order,
                              dirfield::parameters::point_map(CGAL::make_property_map(points)).normal_map(CGAL::make_property_map(normals)),
                              dirfield::IO::color_property(CGAL::make_property_map(texture.color)));
      dirfield::Render_options view;
      view.azimuth = -30;
      view.elevation = 15;
      dirfield::IO::write_PNG(out + "texture_bunny_" + name + ".png", dirfield::render_points(points, normals, view, &texture.color));
    }
    std::cout << "wrote " << out << "texture_bunny_bark.ply, texture_bunny_leopard.ply and their pictures\n";
  } catch (const std::exception& e) {
    std::cerr << "texture_bunny: " << e.what() << "\n";
    return 1;
  }
}
