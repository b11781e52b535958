// Example: the Stanford bunny mapped onto the unit sphere and back, the paper's bijective map between two
// shapes with the same sources and sinks (places in examples/common/bunny_and_sphere.h). Both fields are
// harmonically guided; every bunny point is mapped onto the sphere and back, a checkerboard in the
// sphere's own polar coordinates (theta, t) is carried onto the bunny, and the map's quality is printed,
// measured with the bunny's triangles (which the map never sees).
//
//   bunny_to_sphere [OUT_FOLDER]   (default: the current folder) writes
//     bunny_to_sphere.ply   the bunny's points: x y z, mx my mz (the image), mapped, theta, t, red green blue
//     sphere_checkerboard.ply, sphere_checkerboard.png, bunny_checkerboard.png
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include <dirfield/IO/PNG.h>
#include <dirfield/IO/write_PLY.h>
#include <dirfield/Surface_map.h>
#include <dirfield/prepare_map_surface.h>
#include <dirfield/render_points.h>

#include <bunny_and_sphere.h>
#include <map_quality.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <chrono>
#include <iostream>
#include <numeric>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Setup = dirfield_programs::Bunny_and_sphere<Kernel>;
using Color = dirfield::Color;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// 12 sectors by 8 bands of the sphere's own polar coordinates.
Color checker(const dirfield::Fan_coordinates& c) {
  if (c.region == dirfield::Fan_region::none) return {128, 128, 128};
  const int sector = int(c.theta / (2 * M_PI / 12)), band = int(c.t * 8);
  return (sector + band) % 2 ? Color{230, 120, 30} : Color{245, 240, 225};
}

dirfield::IO::Image render(const std::vector<Setup::Point_with_normal>& points, const std::vector<Color>& colors,
                           double azimuth) {
  std::vector<dirfield::internal::Point> p;
  std::vector<dirfield::internal::Vector> n;
  for (const auto& [point, normal] : points) {
    p.push_back(dirfield::internal::to_work_point(point));
    n.push_back(dirfield::internal::to_work_vector(normal));
  }
  dirfield::Render_options view;
  view.azimuth = azimuth;
  view.elevation = 20;
  return dirfield::render_points(p, n, view, &colors);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? std::string(argv[1]) + "/" : "";
  try {
    Setup data;
    auto start = std::chrono::steady_clock::now();
    const auto bunny = dirfield::prepare_map_surface(data.bunny, Setup::np().discontinuities(Setup::on_bunny()));
    const auto sphere = dirfield::prepare_map_surface(data.sphere, Setup::np().discontinuities(Setup::on_sphere()));
    std::cout << "fields and fans: " << seconds_since(start) << " s; " << bunny.fan->number_of_lines() << " + "
              << sphere.fan->number_of_lines() << " fan streamlines\n";
    for (const auto* side : {&bunny, &sphere})
      if (!side->spurious.empty())
        std::cout << "warning: " << side->spurious.size() << " singularities besides the sources and sinks on the "
                  << (side == &bunny ? "bunny" : "sphere") << ": the map may fold there\n";

    const dirfield::Surface_map to_sphere(*bunny.fan, *sphere.fan), to_bunny(*sphere.fan, *bunny.fan);
    start = std::chrono::steady_clock::now();
    const auto m = dirfield::map_points(to_sphere, data.bunny, Setup::np());
    std::cout << "bunny onto the sphere: " << seconds_since(start) << " s, " << m.unmapped << " of " << data.bunny.size()
              << " points unmapped\n";
    std::vector<Kernel::Point_3> images;
    for (const auto& q : m.image) images.emplace_back(q.x(), q.y(), q.z());
    const auto back = dirfield::map_points(to_bunny, images);

    const auto cover = dirfield_programs::sphere_cover(data.vertices, data.faces, m, Setup::on_bunny());
    std::cout << "flipped triangles: " << cover.flipped << " of " << cover.triangles << " ("
              << 100. * double(cover.flipped) / double(cover.triangles) << "%), " << cover.flipped_outside
              << " outside the sources and sinks\n"
              << "images' spherical area / 4 pi: signed " << cover.signed_area << ", unsigned " << cover.unsigned_area << "\n"
              << "round trip within 1% of the bounding box's diagonal: "
              << 100 * dirfield_programs::round_trip_share(data.vertices, m, back, 0.01 * data.diagonal()) << "% of the points\n";

    // The checkerboard on the sphere, in its own coordinates; each bunny point takes its color at its
    // image (transfer_attribute would take the nearest sphere sample's: the same, with ragged borders).
    std::vector<Color> on_sphere, on_bunny;
    for (const auto& [p, n] : data.sphere) on_sphere.push_back(checker(sphere.fan->locate(dirfield::internal::to_work_point(p))));
    for (std::size_t i = 0; i != data.bunny.size(); ++i)
      on_bunny.push_back(m.mapped[i] ? checker(sphere.fan->locate(m.image[i])) : Color{128, 128, 128});

    std::vector<std::size_t> ids(data.bunny.size());
    std::iota(ids.begin(), ids.end(), std::size_t(0));
    const std::vector<dirfield::internal::Point> image(m.image.begin(), m.image.end());
    std::vector<double> theta, t;
    for (const auto& c : m.coordinates) theta.push_back(c.theta), t.push_back(c.t);
    namespace IO = dirfield::IO;
    IO::write_PLY(out + "bunny_to_sphere.ply", ids, dirfield::parameters::point_map(CGAL::make_property_map(data.vertices)),
                  IO::vector_property<double>({"mx", "my", "mz"}, CGAL::make_property_map(image)),
                  IO::scalar_property<unsigned char>("mapped", CGAL::make_property_map(m.mapped)),
                  IO::scalar_property<float>("theta", CGAL::make_property_map(theta)),
                  IO::scalar_property<float>("t", CGAL::make_property_map(t)),
                  IO::color_property(CGAL::make_property_map(on_bunny)));
    std::vector<std::size_t> sphere_ids(data.sphere.size());
    std::iota(sphere_ids.begin(), sphere_ids.end(), std::size_t(0));
    std::vector<Kernel::Point_3> sphere_points;
    for (const auto& [p, n] : data.sphere) sphere_points.push_back(p);
    IO::write_PLY(out + "sphere_checkerboard.ply", sphere_ids,
                  dirfield::parameters::point_map(CGAL::make_property_map(sphere_points)),
                  IO::color_property(CGAL::make_property_map(on_sphere)));
    IO::write_PNG(out + "sphere_checkerboard.png", render(data.sphere, on_sphere, -60));
    IO::write_PNG(out + "bunny_checkerboard.png", render(data.bunny, on_bunny, -60));
    std::cout << "wrote " << out << "bunny_to_sphere.ply, sphere_checkerboard.ply and the pictures\n";
  } catch (const std::exception& e) {
    std::cerr << "bunny_to_sphere: " << e.what() << "\n";
    return 1;
  }
}
