// Benchmark: harmonically guided fields on every closed genus-0 mesh of the data folder, from many source
// and sink placements.
//
//   corpus_fields [--folder DIR] [--min-vertices N] [--placements N] [--seed S] [--only NAME]
//                 [--normals mesh|estimated|both]
//
// Finds every closed, manifold, consistently wound, connected genus-0 triangle mesh with at least N vertices
// (default 1,000) under DIR (default: the data folder's meshes/) and, on its vertices, computes the field of
// `compute_direction_field` with `Guidance::harmonic` for the longest-axis placement and N placements drawn
// with seed S (default 10 and 1; examples/common/corpus_fields.h), with the mesh's outward normals and with
// estimated ones (default both). Per run it prints one JSON object: the spurious singularities the library's
// finder reports (`count_spurious`), those counted on the mesh's triangles (`mesh_singularities`), the
// Laplacian's components without a source or a sink, and the time. A last line sums them.
#include "bench_common.h"

#include <dirfield/compute_direction_field.h>

#include <corpus_fields.h>
#include <dirfield_data.h>

#include <CGAL/property_map.h>

namespace {

using Corpus_mesh = dirfield_programs::Corpus_mesh;
using Point_with_normal = std::pair<Corpus_mesh::Point, Corpus_mesh::Vector>;

struct Options {
  std::string folder = dirfield_data::file("meshes");
  std::size_t min_vertices = 1000, placements = 10;
  unsigned seed = 1;
  std::string only, normals = "both";
};

struct Totals {
  std::size_t runs = 0, spurious = 0, mesh_spurious = 0, runs_with_spurious = 0;
};

void run(const Corpus_mesh& mesh, const std::string& placement_name, const dirfield_programs::Placement& placement,
         bool estimated, Totals& totals) {
  std::vector<Point_with_normal> points;
  for (std::size_t v = 0; v != mesh.vertices.size(); ++v) points.emplace_back(mesh.vertices[v], mesh.outward_normals[v]);
  const auto pm = CGAL::First_of_pair_property_map<Point_with_normal>();
  const auto nm = CGAL::Second_of_pair_property_map<Point_with_normal>();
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
  std::cout << bench::Json()
                   .field("shape", mesh.name)
                   .field("placement", placement_name)
                   .field("normals", estimated ? "estimated" : "mesh")
                   .field("points", double(points.size()))
                   .field("radius", placement.radius / mesh.diagonal)
                   .field("spurious", double(spurious))
                   .field("mesh_spurious", double(on_mesh))
                   .field("components_without_boundary", double(result.harmonic->components_without_boundary))
                   .field("seconds", seconds)
                   .str()
            << std::endl;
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
          run(*mesh, name, placement, estimated, totals);
  }
  std::cout << bench::Json()
                   .field("shapes", double(shapes))
                   .field("runs", double(totals.runs))
                   .field("spurious", double(totals.spurious))
                   .field("mesh_spurious", double(totals.mesh_spurious))
                   .field("runs_with_spurious", double(totals.runs_with_spurious))
                   .field("machine", bench::machine())
                   .str()
            << std::endl;
} catch (const std::exception& e) {
  std::cerr << "corpus_fields: " << e.what() << "\n";
  return 1;
}
