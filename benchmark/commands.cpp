// Benchmark: whole `dirfield` commands as a user runs them, reading and writing files: `dirfield polar` on the
// bunny's vertices (normals estimated; a source on the head, a sink under the feet: harmonic coordinates),
// `dirfield map` of the bunny onto 25,000 random samples of a sphere of radius 3 (normals given; harmonic
// charts), and `dirfield field` on 1M uniform unit-sphere samples in an ASCII XYZ file with normals, a source
// and a sink at the poles (radius 0.1). Each command runs three times at 2 threads; one JSON line per command
// with the median and the fastest time and their ratio to CGAL's plain kNN query (k = 16, one thread) over
// the same input's points, measured in the same run: the cost unit; for `dirfield field`, each stage's
// median time from its --report too, and its ratio to the unit.
//
//   commands [--cli PATH] [--quick]    (default: the dirfield executable of this build; --quick changes nothing)
//
// Inputs as examples/bunny_to_sphere (examples/common/bunny_and_sphere.h).
#include "bench_common.h"

#include <bunny_and_sphere.h>
#include <sphere_samples.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

namespace {

using Setup = dirfield_programs::Bunny_and_sphere<CGAL::Exact_predicates_inexact_constructions_kernel>;

// --X,Y,Z,R[,RX,RY,RZ] of a discontinuity.
std::string disc(const dirfield::Discontinuity& d) {
  std::ostringstream s;
  s << std::setprecision(17) << d.center.x() << "," << d.center.y() << "," << d.center.z() << "," << d.radius;
  if (d.reference) s << "," << d.reference->x() << "," << d.reference->y() << "," << d.reference->z();
  return s.str();
}

/// The stages' seconds of a `--report` file ("stages_seconds": {"read": 0.2, ...}), in their order.
std::vector<std::pair<std::string, double>> report_stages(const std::string& file) {
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t open = text.find('{', text.find("\"stages_seconds\""));
  const std::size_t close = text.find('}', open);
  if (open == std::string::npos || close == std::string::npos) throw std::runtime_error(file + ": no stages_seconds");
  std::vector<std::pair<std::string, double>> out;
  const std::regex entry("\"([a-z_]+)\": *([0-9.eE+-]+)");
  const std::string stages = text.substr(open, close - open);
  for (std::sregex_iterator i(stages.begin(), stages.end(), entry), end; i != end; ++i)
    out.emplace_back((*i)[1].str(), std::stod((*i)[2].str()));
  return out;
}

/// One command, three times; its JSON line. With a `report` file (the command writes it with --report),
/// each stage's median seconds and its ratio to the cost unit too.
void time_command(const std::string& name, const std::string& command, double knn_seconds, const std::string& report = "") {
  std::map<std::string, std::vector<double>> stages;
  std::vector<std::string> order;
  const auto m = bench::measure(3, [&] {
    if (std::system((command + (report.empty() ? "" : " --report " + report) + " > /dev/null").c_str()) != 0)
      throw std::runtime_error("failed: " + command);
    if (!report.empty())
      for (const auto& [stage, seconds] : report_stages(report)) {
        if (!stages.count(stage)) order.push_back(stage);
        stages[stage].push_back(seconds);
      }
  });
  bench::Json json;
  json.field("benchmark", "commands")
      .field("machine", bench::machine())
      .field("command", name)
      .field("threads", 2.)
      .field("seconds", m.seconds)
      .field("min_seconds", m.min_seconds)
      .field("knn_unit_seconds", knn_seconds)
      .field("knn_units", m.seconds / knn_seconds);
  for (const std::string& stage : order) {
    std::vector<double>& t = stages[stage];
    std::sort(t.begin(), t.end());
    json.field("stage_" + stage + "_seconds", t[t.size() / 2]).field("stage_" + stage + "_knn_units", t[t.size() / 2] / knn_seconds);
  }
  std::cout << json.str() << std::endl;
}

}  // namespace

int main(int argc, char** argv) try {
  std::string cli = DIRFIELD_CLI_PATH;
  bench::parse_options(argc, argv, [&](const std::string& arg, const std::function<std::string()>& next) {
    if (arg == "--quick") return true;  // as the other benchmarks take it: the inputs here are small anyway
    if (arg != "--cli") return false;
    cli = next();
    return true;
  });
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "dirfield_bench_commands";
  std::filesystem::create_directories(dir);
  std::vector<Setup::Point> vertices;
  Setup::read_bunny(&vertices);
  {
    std::ofstream bunny(dir / "bunny.xyz");
    bunny << std::setprecision(17);
    for (const auto& p : vertices) bunny << p.x() << " " << p.y() << " " << p.z() << "\n";
    std::ofstream sphere(dir / "sphere.xyz");
    sphere << std::setprecision(17);
    for (const auto& [p, n] : dirfield_programs::sphere_samples<Setup::Point, Setup::Vector>(25000, 7, 3, CGAL::ORIGIN))
      sphere << p.x() << " " << p.y() << " " << p.z() << " " << n.x() << " " << n.y() << " " << n.z() << "\n";
  }
  std::vector<bench::Point> unit;
  for (const auto& p : vertices) unit.emplace_back(p.x(), p.y(), p.z());
  const double knn = bench::plain_knn_seconds(unit, 16);
  std::vector<bench::Point> million;
  {
    std::ofstream sphere(dir / "sphere_1M.xyz");
    sphere << std::setprecision(9);
    for (const auto& [p, n] : dirfield_programs::sphere_samples<bench::Point, dirfield::internal::Vector>(1000000, 3, 1, CGAL::ORIGIN)) {
      sphere << p.x() << " " << p.y() << " " << p.z() << " " << n.x() << " " << n.y() << " " << n.z() << "\n";
      million.push_back(p);
    }
  }
  const double million_knn = bench::plain_knn_seconds(million, 16);
  const auto on_bunny = Setup::on_bunny();
  const std::string bunny = (dir / "bunny.xyz").string(), sphere = (dir / "sphere.xyz").string();
  time_command("polar", cli + " polar " + bunny + " " + (dir / "polar.ply").string() + " --threads 2 --source " +
                            disc(on_bunny[0]) + " --sink " + disc(on_bunny[1]), knn);
  time_command("map", cli + " map " + bunny + " " + sphere + " " + (dir / "map.ply").string() + " --threads 2 --a-source " +
                          disc(on_bunny[0]) + " --a-sink " + disc(on_bunny[1]) + " --b-source 0,3,0,0.3,0,0,1 --b-sink 0,-3,0,0.3", knn);
  time_command("field 1M", cli + " field " + (dir / "sphere_1M.xyz").string() + " " + (dir / "field.ply").string() +
                              " --threads 2 --source 0,0,1,0.1 --sink 0,0,-1,0.1", million_knn, (dir / "field.json").string());
  std::filesystem::remove_all(dir);
  return 0;
} catch (const std::exception& e) {
  std::cerr << "commands: " << e.what() << "\n";
  return 1;
}
