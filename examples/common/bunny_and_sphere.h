// The bunny-to-sphere setup shared by the example, the test and the benchmark: the Stanford bunny's mesh
// vertices with estimated normals, the unit sphere scan (smoothed, normals estimated), and the places of
// their sources and sinks.
//
//  - bunny00.off: a source on top of the head (-0.33, 0.296, 0.13), radius 0.05, angles from +z; a sink
//    at the middle of the underside (0.02, -0.46, 0.08), radius 0.1: the underside is the sparsest part of
//    the scan (its hole was closed with triangles up to 0.06 long, twice the field's radius), and
//    streamlines that cross it stop where no sample is near; in the sink they need not.
//  - sphere_20k_normal.xyz: a noisy scan (radius 0.84 to 1.19; the file's normals are 18 degrees off the
//    radius at the median and 1% point inward), smoothed by CGAL's jet smoothing over 96 neighbors (radius
//    0.97 to 1.03 after) and its normals estimated; a source at the north pole (0, 1, 0) (the bunny's up is
//    +y), angles from +z, and a sink at the south pole, radii 0.1.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PROGRAMS_BUNNY_AND_SPHERE_H
#define DIRFIELD_PROGRAMS_BUNNY_AND_SPHERE_H

#include <dirfield/Discontinuity.h>
#include <dirfield/IO/read_points.h>
#include <dirfield/estimate_normals.h>

#include <dirfield_data.h>

#include <CGAL/IO/OFF.h>
#include <CGAL/jet_smooth_point_set.h>
#include <CGAL/property_map.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dirfield_programs {

template <class Kernel>
struct Bunny_and_sphere {
  using Point = typename Kernel::Point_3;
  using Vector = typename Kernel::Vector_3;
  using Point_with_normal = std::pair<Point, Vector>;

  std::vector<Point> vertices;                   ///< the bunny mesh's, in file order
  std::vector<std::vector<std::size_t>> faces;   ///< its triangles: for evaluation only
  std::vector<Point_with_normal> bunny, sphere;  ///< with estimated normals

  static auto np() {
    return dirfield::parameters::point_map(CGAL::First_of_pair_property_map<Point_with_normal>())
        .normal_map(CGAL::Second_of_pair_property_map<Point_with_normal>());
  }

  /// bunny00.off's vertices with estimated normals (and its triangles, if asked).
  static std::vector<Point_with_normal> read_bunny(std::vector<Point>* mesh_vertices = nullptr,
                                                   std::vector<std::vector<std::size_t>>* mesh_faces = nullptr) {
    const std::string mesh = dirfield_data::file("meshes/bunny00.off");
    std::vector<Point> v;
    std::vector<std::vector<std::size_t>> f;
    if (!CGAL::IO::read_OFF(mesh, v, f)) throw std::runtime_error(mesh + ": cannot read the mesh");
    std::vector<Point_with_normal> out;
    for (const Point& p : v) out.emplace_back(p, Vector(0, 0, 0));
    dirfield::estimate_normals(out, np());
    if (mesh_vertices) *mesh_vertices = std::move(v);
    if (mesh_faces) *mesh_faces = std::move(f);
    return out;
  }

  Bunny_and_sphere() {
    bunny = read_bunny(&vertices, &faces);
    dirfield::IO::read_points(dirfield_data::file("points_3/sphere_20k_normal.xyz"), std::back_inserter(sphere), np());
    CGAL::jet_smooth_point_set<CGAL::Sequential_tag>(sphere, 96, CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Point_with_normal>()));
    dirfield::estimate_normals(sphere, np());
  }

  /// One source and one sink (`pairs` = 1), or two of each (2): head and back, underside and front feet on
  /// the bunny; on the sphere in the same directions from the bunny's centroid.
  static std::vector<dirfield::Discontinuity> on_bunny(int pairs = 1) {
    const Vector up(0, 0, 1);
    std::vector<dirfield::Discontinuity> d = {dirfield::Discontinuity::source(Point(-0.33, 0.296, 0.13), 0.05).with_reference(up)};
    if (pairs == 2) d.push_back(dirfield::Discontinuity::source(Point(0.153, 0.136, 0.091), 0.05).with_reference(up));
    d.push_back(dirfield::Discontinuity::sink(Point(0.02, -0.46, 0.08), 0.1));
    if (pairs == 2) d.push_back(dirfield::Discontinuity::sink(Point(-0.26, -0.49, 0.0), 0.05));
    return d;
  }
  static std::vector<dirfield::Discontinuity> on_sphere(int pairs = 1) {
    const Vector up(0, 0, 1);
    if (pairs == 1)
      return {dirfield::Discontinuity::source(Point(0, 1, 0), 0.1).with_reference(up), dirfield::Discontinuity::sink(Point(0, -1, 0), 0.1)};
    return {dirfield::Discontinuity::source(Point(-0.514, 0.844, 0.154), 0.1).with_reference(up),
            dirfield::Discontinuity::source(Point(0.697, 0.71, 0.1), 0.1).with_reference(up),
            dirfield::Discontinuity::sink(Point(0.284, -0.957, 0.064), 0.1),
            dirfield::Discontinuity::sink(Point(-0.411, -0.902, -0.133), 0.1)};
  }

  /// A source on top of the head and a sink under the front feet (the texture example's and benchmark's).
  static std::vector<dirfield::Discontinuity> head_to_feet() {
    return {dirfield::Discontinuity::source(Point(-0.33, 0.296, 0.13), 0.05), dirfield::Discontinuity::sink(Point(-0.26, -0.49, 0.0), 0.05)};
  }

  /// The bunny's bounding-box diagonal.
  double diagonal() const {
    CGAL::Bbox_3 box;
    for (const Point& v : vertices) box += v.bbox();
    return std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                     CGAL::square(box.zmax() - box.zmin()));
  }
};

}  // namespace dirfield_programs

#endif  // DIRFIELD_PROGRAMS_BUNNY_AND_SPHERE_H
