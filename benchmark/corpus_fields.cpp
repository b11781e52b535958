// Benchmark: harmonically guided fields on every closed genus-0 mesh of the data folder, from many source
// and sink placements.
//
//   corpus_fields [--folder DIR] [--min-vertices N] [--placements N] [--seed S] [--only NAME]
//                 [--normals mesh|estimated|both] [--no-maps]
//
// Finds every closed, manifold, consistently wound, connected genus-0 triangle mesh with at least N vertices
// (default 1,000) under DIR (default: the data folder's meshes/) and, on its vertices, computes the field of
// `compute_direction_field` with `Guidance::harmonic` for the longest-axis placement and N placements drawn
// with seed S (default 10 and 1; examples/common/corpus_fields.h), with the mesh's outward normals and with
// estimated ones (default both). Per run it prints one JSON object: the spurious singularities the library's
// finder reports (`count_spurious`), those counted on the mesh's triangles (`mesh_singularities`), the
// Laplacian's components without a source or a sink, and the time; then, with the angle of `harmonic_angle`,
// the mesh's triangles whose image under (u, theta) is turned over or of zero area (`coordinate_flips`, away
// from the discs), and the angle's time (or why it has no solution); how ragged the map's chart (t and theta)
// is on the mesh (`roughness`, map_quality.h, away from the discs), beside the coordinate functions' (the
// largest of x, y, z) and the mesh's own harmonic potential's (`mesh_harmonic_potential`: as smooth, with
// the same uneven gradient); then the harmonic map (harmonic_map.h)
// of the shape onto three spheres (radius 0.5 with 10,000 random samples, 1 with 30,000, 5 with 100,000; a
// source and a sink at the poles) and back: the mesh's triangles flipped against the sphere's orientation (in
// all, and with no corner in a disc), unmapped points, the images' signed and unsigned areas over the
// sphere's, and the share of points the round trip brings back within 1% of the diagonal. A last line sums
// them, with the number of maps outside the targets (at most 0.1% flipped, none outside the discs, none
// unmapped, areas within 1% and 2%, 99.9% of the round trips), and the runs whose chart is rougher than 1.2
// times the coordinate functions, or than 1.2 times the larger of theirs and the mesh potential's.
#include "bench_common.h"

#include <dirfield/compute_direction_field.h>
#include <dirfield/harmonic_angle.h>
#include <dirfield/harmonic_map.h>

#include <corpus_fields.h>
#include <dirfield_data.h>
#include <map_quality.h>
#include <sphere_samples.h>

#include <CGAL/property_map.h>

#include <memory>

namespace {

using Corpus_mesh = dirfield_programs::Corpus_mesh;
using Point_with_normal = std::pair<Corpus_mesh::Point, Corpus_mesh::Vector>;

struct Options {
  std::string folder = dirfield_data::file("meshes");
  std::size_t min_vertices = 1000, placements = 10;
  unsigned seed = 1;
  std::string only, normals = "both";
  bool maps = true;
};

struct Totals {
  std::size_t runs = 0, spurious = 0, mesh_spurious = 0, runs_with_spurious = 0;
  std::size_t judged = 0, flipped = 0, degenerate = 0, runs_with_flips = 0, runs_without_angle = 0;
  std::size_t maps = 0, map_triangles = 0, map_flipped = 0, map_flipped_outside = 0, unmapped = 0;
  std::size_t maps_failing = 0;  // above 0.1% flipped, any flipped outside the discs or unmapped, coverage or round trip off
  double worst_signed = 0, worst_unsigned = 0, worst_round_trip = 1;
  // Roughness of t and theta over the coordinate functions', and over the larger of theirs and the mesh's
  // own harmonic potential's; runs above 1.2 times each.
  double worst_rough_t = 0, worst_rough_theta = 0, worst_rough_t_smooth = 0, worst_rough_theta_smooth = 0;
  std::size_t rough_runs = 0, rough_runs_smooth = 0;
};

// A sphere the shapes are mapped onto: random samples with exact normals, a source and a sink at its poles
// (radius a tenth of the sphere's), and its chart.
struct Sphere {
  double radius = 1;
  std::size_t samples = 0;
  std::vector<Point_with_normal> points;
  std::vector<dirfield::Discontinuity> discs;
  std::unique_ptr<dirfield::Harmonic_chart> chart;
};

const auto pm = CGAL::First_of_pair_property_map<Point_with_normal>();
const auto nm = CGAL::Second_of_pair_property_map<Point_with_normal>();

Sphere make_sphere(double radius, std::size_t samples, unsigned seed) {
  Sphere s;
  s.radius = radius;
  s.samples = samples;
  s.points = dirfield_programs::sphere_samples<Corpus_mesh::Point, Corpus_mesh::Vector>(samples, seed, radius, CGAL::ORIGIN);
  s.discs = {dirfield::Discontinuity::source(dirfield::internal::Point(0, 0, radius), radius / 10),
             dirfield::Discontinuity::sink(dirfield::internal::Point(0, 0, -radius), radius / 10)};
  const auto np = dirfield::parameters::point_map(pm).normal_map(nm);
  const dirfield::Neighborhood_graph graph = dirfield::build_neighborhood_graph(s.points, np);
  const dirfield::Direction_field field = dirfield::make_direction_field(s.points, graph, np);
  s.chart = std::make_unique<dirfield::Harmonic_chart>(
      dirfield::harmonic_chart(graph, field, dirfield::parameters::discontinuities(s.discs)));
  return s;
}

// The mesh's triangles under the polar coordinates (t the harmonic potential, theta its conjugate).
dirfield_programs::Coordinate_flips coordinate_flips(const Corpus_mesh& mesh, const dirfield::Direction_field_result& result,
                                                     const dirfield::Harmonic_angle& angle,
                                                     const std::vector<dirfield::Discontinuity>& ds) {
  const auto& graph = result.graph;
  const std::size_t n = graph.number_of_vertices();
  dirfield_programs::Split_values t{std::vector<double>(n), std::vector<double>(n)}, theta = t;
  for (dirfield::Neighborhood_graph::Vertex v = 0; v != n; ++v) {
    const std::size_t i = graph.input_index(v);
    t.value[i] = result.harmonic->potential[v];
    t.low[i] = result.harmonic->potential_low[v];
    theta.value[i] = angle.theta[v];
    theta.low[i] = angle.theta_low[v];
  }
  return dirfield_programs::coordinate_flips(mesh, t, theta, ds, graph.radius());
}

// The mesh mapped onto the sphere and back by the harmonic map: its triangles' images against the sphere's
// orientation, coverage, and the round trip within 1% of the diagonal; one JSON object.
bench::Json map_onto(const Corpus_mesh& mesh, const std::vector<std::vector<std::size_t>>& faces,
                     const std::vector<Point_with_normal>& points, const dirfield::Harmonic_chart& chart, const std::vector<dirfield::Discontinuity>& ds,
                     const Sphere& sphere, Totals& totals) {
  dirfield::Mapped_points m, back;
  const double seconds = bench::measure(1, [&] {
                           m = dirfield::map_points(chart, *sphere.chart, points, dirfield::parameters::point_map(pm));
                           back = dirfield::map_points(*sphere.chart, chart, m.image);
                         }).seconds;
  const auto cover = dirfield_programs::sphere_cover(mesh.vertices, faces, m, ds);
  const double round_trip = dirfield_programs::round_trip_share(mesh.vertices, m, back, 0.01 * mesh.diagonal);
  ++totals.maps;
  totals.map_triangles += cover.triangles;
  totals.map_flipped += cover.flipped;
  totals.map_flipped_outside += cover.flipped_outside;
  totals.unmapped += m.unmapped;
  totals.worst_signed = std::max(totals.worst_signed, std::abs(cover.signed_area - 1));
  totals.worst_unsigned = std::max(totals.worst_unsigned, std::abs(cover.unsigned_area - 1));
  totals.worst_round_trip = std::min(totals.worst_round_trip, round_trip);
  totals.maps_failing += double(cover.flipped) > 0.001 * double(cover.triangles) || cover.flipped_outside > 0 ||
                         m.unmapped > 0 || std::abs(cover.signed_area - 1) > 0.01 ||
                         std::abs(cover.unsigned_area - 1) > 0.02 || round_trip < 0.999;
  return bench::Json()
      .field("sphere_radius", sphere.radius)
      .field("sphere_samples", double(sphere.samples))
      .field("flipped", double(cover.flipped))
      .field("flipped_outside", double(cover.flipped_outside))
      .field("unmapped", double(m.unmapped))
      .field("signed_area", cover.signed_area)
      .field("unsigned_area", cover.unsigned_area)
      .field("round_trip", round_trip)
      .field("seconds", seconds);
}

void run(const Corpus_mesh& mesh, const std::string& placement_name, const dirfield_programs::Placement& placement,
         bool estimated, const std::vector<Sphere>& spheres, Totals& totals) {
  std::vector<Point_with_normal> points;
  for (std::size_t v = 0; v != mesh.vertices.size(); ++v) points.emplace_back(mesh.vertices[v], mesh.outward_normals[v]);
  const auto ds = placement.discontinuities(mesh);
  const auto np = dirfield::parameters::point_map(pm).discontinuities(ds).guidance(dirfield::Guidance::harmonic);
  dirfield::Direction_field_result result;
  const double seconds = bench::measure(1, [&] {
                           result = estimated ? dirfield::compute_direction_field(points, np)
                                              : dirfield::compute_direction_field(points, np.normal_map(nm));
                         }).seconds;
  const auto& graph = result.graph;
  const std::size_t spurious =
      dirfield::count_spurious(dirfield::find_singularities(graph, result.field), ds, graph.radius());
  std::vector<dirfield::internal::Vector> direction(points.size());
  for (dirfield::Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v)
    direction[graph.input_index(v)] = result.field.direction(v);
  const std::size_t on_mesh = dirfield_programs::mesh_singularities(mesh, direction, ds, graph.radius());
  ++totals.runs;
  totals.spurious += spurious;
  totals.mesh_spurious += on_mesh;
  totals.runs_with_spurious += spurious + on_mesh > 0;
  bench::Json line;
  line.field("shape", mesh.name)
      .field("placement", placement_name)
      .field("normals", estimated ? "estimated" : "mesh")
      .field("points", double(points.size()))
      .field("radius", placement.radius / mesh.diagonal)
      .field("spurious", double(spurious))
      .field("mesh_spurious", double(on_mesh))
      .field("components_without_boundary", double(result.harmonic->components_without_boundary))
      .field("seconds", seconds);
  // The angle and the map, where the angle has a solution (a part of the Laplacian joins the source to the sink).
  dirfield::Harmonic_angle angle;
  double angle_seconds = 0;
  try {
    angle_seconds = bench::measure(1, [&] {
                      angle = dirfield::harmonic_angle(graph, result.field, dirfield::parameters::discontinuities(ds));
                    }).seconds;
  } catch (const dirfield::Invalid_input& e) {
    ++totals.runs_without_angle;
    std::cout << line.field("angle_error", e.what()).str() << std::endl;
    return;
  }
  const auto flips = coordinate_flips(mesh, result, angle, ds);
  totals.judged += flips.judged;
  totals.flipped += flips.flipped;
  totals.degenerate += flips.degenerate;
  totals.runs_with_flips += flips.flipped + flips.degenerate > 0;
  line.field("coordinate_triangles", double(flips.judged))
      .field("coordinate_flipped", double(flips.flipped))
      .field("coordinate_degenerate", double(flips.degenerate))
      .field("angle_seconds", angle_seconds);
  const dirfield::Harmonic_chart chart(
      graph, result.field, dirfield::area_balanced_potential(graph, result.field, result.harmonic->potential), angle.theta);
  std::vector<std::vector<std::size_t>> faces;
  for (const auto& f : mesh.triangles) faces.push_back({f[0], f[1], f[2]});
  // How ragged the chart's coordinates are on the mesh, against the coordinate functions' and against the
  // mesh's own harmonic potential (smooth, with the same uneven gradient).
  std::vector<double> t(points.size()), theta(points.size());
  for (dirfield::Neighborhood_graph::Vertex v = 0; v != graph.number_of_vertices(); ++v) {
    t[graph.input_index(v)] = chart.t(v);
    theta[graph.input_index(v)] = chart.theta(v);
  }
  const auto near_disc = [&](std::size_t i) {
    return dirfield_programs::near_discontinuity(mesh, std::uint32_t(i), ds, graph.radius());
  };
  const auto rough = [&](const std::vector<double>& f, double period) {
    return dirfield_programs::roughness(points.size(), faces, [&](std::size_t i) { return f[i]; }, period, near_disc);
  };
  const double coordinates = dirfield_programs::coordinate_roughness(mesh.vertices, faces, near_disc);
  const std::vector<double> exact = dirfield_programs::mesh_harmonic_potential(mesh.vertices, faces, ds);
  const double potential = exact.empty() ? std::numeric_limits<double>::quiet_NaN() : rough(exact, 0.);
  const double rough_t = rough(t, 0.), rough_theta = rough(theta, 2 * M_PI);
  const double smooth = std::max(coordinates, potential);
  totals.worst_rough_t = std::max(totals.worst_rough_t, rough_t / coordinates);
  totals.worst_rough_theta = std::max(totals.worst_rough_theta, rough_theta / coordinates);
  totals.worst_rough_t_smooth = std::max(totals.worst_rough_t_smooth, rough_t / smooth);
  totals.worst_rough_theta_smooth = std::max(totals.worst_rough_theta_smooth, rough_theta / smooth);
  totals.rough_runs += !(std::max(rough_t, rough_theta) <= 1.2 * coordinates);
  totals.rough_runs_smooth += !(std::max(rough_t, rough_theta) <= 1.2 * smooth);
  line.field("roughness_t", rough_t)
      .field("roughness_theta", rough_theta)
      .field("roughness_coordinates", coordinates)
      .field("roughness_mesh_potential", potential);
  std::string maps;
  for (const Sphere& sphere : spheres)
    maps += (maps.empty() ? "" : ", ") + map_onto(mesh, faces, points, chart, ds, sphere, totals).str();
  std::cout << line.raw("maps", "[" + maps + "]").str() << std::endl;
}

Options parse(int argc, char** argv) {
  Options o;
  bench::parse_options(argc, argv, [&](const std::string& arg, const std::function<std::string()>& next) {
    if (arg == "--folder") o.folder = next();
    else if (arg == "--min-vertices") o.min_vertices = std::stoul(next());
    else if (arg == "--placements") o.placements = std::stoul(next());
    else if (arg == "--seed") o.seed = unsigned(std::stoul(next()));
    else if (arg == "--only") o.only = next();
    else if (arg == "--normals") o.normals = next();
    else if (arg == "--no-maps") o.maps = false;
    else return false;
    return true;
  });
  if (o.normals != "mesh" && o.normals != "estimated" && o.normals != "both")
    throw std::invalid_argument("--normals takes mesh, estimated or both");
  return o;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options options = parse(argc, argv);
  Totals totals;
  std::vector<Sphere> spheres;
  if (options.maps)
    for (const auto& [radius, samples] : std::vector<std::pair<double, std::size_t>>{{0.5, 10000}, {1, 30000}, {5, 100000}})
      spheres.push_back(make_sphere(radius, samples, options.seed));
  std::size_t shapes = 0;
  for (const auto& file : dirfield_programs::find_closed_meshes(options.folder, options.min_vertices)) {
    if (!options.only.empty() && file.find(options.only) == std::string::npos) continue;
    const auto mesh = dirfield_programs::read_closed_mesh(file, options.min_vertices);
    if (mesh->genus != 0 || mesh->components != 1) continue;
    ++shapes;
    std::vector<std::pair<std::string, dirfield_programs::Placement>> placements{
        {"longest axis", dirfield_programs::longest_axis_placement(*mesh)}};
    const auto drawn = dirfield_programs::draw_placements(*mesh, options.placements, options.seed);
    for (std::size_t k = 0; k != drawn.size(); ++k) placements.emplace_back("drawn " + std::to_string(k), drawn[k]);
    for (const auto& [name, placement] : placements)
      for (const bool estimated : {false, true})
        if (options.normals == "both" || (options.normals == "estimated") == estimated)
          run(*mesh, name, placement, estimated, spheres, totals);
  }
  std::cout << bench::Json()
                   .field("shapes", double(shapes))
                   .field("runs", double(totals.runs))
                   .field("spurious", double(totals.spurious))
                   .field("mesh_spurious", double(totals.mesh_spurious))
                   .field("runs_with_spurious", double(totals.runs_with_spurious))
                   .field("coordinate_triangles", double(totals.judged))
                   .field("coordinate_flipped", double(totals.flipped))
                   .field("coordinate_degenerate", double(totals.degenerate))
                   .field("runs_with_coordinate_flips", double(totals.runs_with_flips))
                   .field("runs_without_angle", double(totals.runs_without_angle))
                   .field("maps", double(totals.maps))
                   .field("map_triangles", double(totals.map_triangles))
                   .field("map_flipped", double(totals.map_flipped))
                   .field("map_flipped_outside", double(totals.map_flipped_outside))
                   .field("map_unmapped", double(totals.unmapped))
                   .field("map_worst_signed_area_error", totals.worst_signed)
                   .field("map_worst_unsigned_area_error", totals.worst_unsigned)
                   .field("map_worst_round_trip", totals.worst_round_trip)
                   .field("maps_failing", double(totals.maps_failing))
                   .field("worst_roughness_t_over_coordinates", totals.worst_rough_t)
                   .field("worst_roughness_theta_over_coordinates", totals.worst_rough_theta)
                   .field("runs_rougher_than_1.2_coordinates", double(totals.rough_runs))
                   .field("worst_roughness_t_over_smooth", totals.worst_rough_t_smooth)
                   .field("worst_roughness_theta_over_smooth", totals.worst_rough_theta_smooth)
                   .field("runs_rougher_than_1.2_smooth", double(totals.rough_runs_smooth))
                   .field("machine", bench::machine())
                   .str()
            << std::endl;
} catch (const std::exception& e) {
  std::cerr << "corpus_fields: " << e.what() << "\n";
  return 1;
}
