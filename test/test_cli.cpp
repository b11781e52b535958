// The dirfield command-line program: success paths, and for each bad input its exit code (1 bad input,
// 2 usage), a one-line reason on stderr and no output file.
#include "support.h"

#include <dirfield/IO/PNG.h>
#include <dirfield/version.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

namespace {

struct Run {
  int exit_code;
  std::string out, err;
};

std::string slurp(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs a shell command line, its streams captured in dir/stdout and dir/stderr.
Run run_shell(const std::string& command_line, const std::string& dir) {
  const std::string command = command_line + " > " + dir + "/stdout 2> " + dir + "/stderr";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir + "/stdout"), slurp(dir + "/stderr")};
}

/// Runs the dirfield program with these arguments.
Run run(const std::string& arguments, const std::string& dir) { return run_shell(std::string(DIRFIELD_CLI) + " " + arguments, dir); }

std::size_t lines(const std::string& s) { return std::size_t(std::count(s.begin(), s.end(), '\n')); }

/// n unit-sphere samples with their normals, as an xyz file.
void write_sphere_xyz(const std::string& file, std::size_t n, unsigned seed) {
  std::string xyz;
  for (const auto& [p, normal] : test::sphere_samples(n, seed))
    xyz += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + " " +
           std::to_string(normal.x()) + " " + std::to_string(normal.y()) + " " + std::to_string(normal.z()) + "\n";
  test::write_text(file, xyz);
}

}  // namespace

TEST_CASE("cli: info and normals on real data, with reports", "[cli][data]") {
  DIRFIELD_REQUIRE_DATA("meshes/bunny00.off");
  const std::string dir = test::scratch_folder("cli_ok");
  const std::string bunny = dirfield_data::file("meshes/bunny00.off");

  Run info = run("info " + bunny + " --report " + dir + "/info.json", dir);
  CHECK(info.exit_code == 0);
  CHECK(info.err.empty());
  CHECK_THAT(info.out, Catch::Matchers::Contains("points: 37706") && Catch::Matchers::Contains("components: 1"));
  CHECK_THAT(slurp(dir + "/info.json"), Catch::Matchers::Contains("\"components\": 1"));

  Run normals = run("normals " + dirfield_data::file("points_3/kitten.xyz") + " " + dir + "/kitten.ply --k 20 "
                    "--threads 1 --report " + dir + "/normals.json", dir);
  CHECK(normals.exit_code == 0);
  CHECK(normals.err.empty());
  CHECK(std::filesystem::file_size(dir + "/kitten.ply") > 5210 * 36);
  CHECK_THAT(slurp(dir + "/normals.json"),
             Catch::Matchers::Contains("\"stages_seconds\"") && Catch::Matchers::Contains("\"points\": 5210"));

  // CGAL's spanning tree on request: every point oriented by it or from a further part's highest point.
  Run mst = run("normals " + dirfield_data::file("points_3/kitten.xyz") + " " + dir + "/kitten_mst.ply "
                "--orientation mst --report " + dir + "/mst.json", dir);
  CHECK(mst.exit_code == 0);
  CHECK_THAT(slurp(dir + "/mst.json"), Catch::Matchers::Contains("\"oriented_by_mst\": 5210"));
  CHECK_THAT(slurp(dir + "/normals.json"), Catch::Matchers::Contains("\"closed_components\": 1"));

  for (const char* command : {"--help", "info --help", "normals --help"}) {
    INFO(command);
    CHECK(run(command, dir).exit_code == 0);
  }
  const Run version = run("--version", dir);
  CHECK(version.exit_code == 0);
  CHECK(version.out == std::string("dirfield ") + DIRFIELD_VERSION + "\n");
}

TEST_CASE("cli: bad input gives exit code 1, one line on stderr, no output file", "[cli][errors]") {
  const std::string dir = test::scratch_folder("cli_bad");
  test::write_text(dir + "/empty.xyz", "");
  test::write_text(dir + "/truncated.off", "OFF\n10 0 0\n0 0 0\n1 0 0\n");
  test::write_text(dir + "/nan.xyz", "0 0 0\n1 nan 0\n0 1 0\n");
  test::write_text(dir + "/words.xyz", "0 0 0\n1 a 0\n");
  test::write_text(dir + "/two.xyz", "0 0 0\n1 0 0\n");
  test::write_text(dir + "/same.xyz", "1 1 1\n1 1 1\n1 1 1\n1 1 1\n");
  test::write_text(dir + "/good.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n");
  test::write_text(dir + "/notes.txt", "0 0 0\n");
  const std::string out = dir + "/out.ply";
  struct Case {
    std::string arguments, message;
  };
  const std::vector<Case> cases = {
      {"normals " + dir + "/missing.xyz " + out, "cannot open"},
      {"normals " + dir + "/empty.xyz " + out, "no points"},
      {"normals " + dir + "/truncated.off " + out, "declares 10"},
      {"normals " + dir + "/nan.xyz " + out, "malformed"},
      {"normals " + dir + "/words.xyz " + out, "malformed"},
      {"normals " + dir + "/notes.txt " + out, "unknown point file extension"},
      {"normals " + dir + "/two.xyz " + out, "at least 3 points"},
      {"normals " + dir + "/good.xyz " + dir + "/no/folder/out.ply", "does not exist"},
      {"info " + dir + "/same.xyz", "coincide"},
      {"info " + dir + "/empty.xyz", "no points"},
  };
  for (const Case& c : cases) {
    INFO(c.arguments);
    const Run r = run(c.arguments, dir);
    CHECK(r.exit_code == 1);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Catch::Matchers::Contains(c.message));
    CHECK_FALSE(std::filesystem::exists(out));
  }
  // Nothing but the inputs and the captured streams is left in the folder (no temporary files).
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files += entry.is_regular_file();
  CHECK(files == 10);
}

TEST_CASE("cli: usage errors give exit code 2 and one line", "[cli][errors]") {
  const std::string dir = test::scratch_folder("cli_usage");
  test::write_text(dir + "/good.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n");
  const std::string in = dir + "/good.xyz", out = dir + "/out.ply";
  for (const std::string& arguments :
       {std::string(""), std::string("frobnicate"), "normals " + in, "normals " + in + " " + out + " extra",
        "normals " + in + " " + out + " --k", "normals " + in + " " + out + " --k abc",
        "normals " + in + " " + out + " --k 2", "normals " + in + " " + out + " --k 1.5",
        "normals " + in + " " + out + " --frobnicate", "normals " + in + " " + out + " --threads -1",
        "normals " + in + " " + out + " --k 5 --k 6", "info " + in + " --spacing-factor nan",
        "normals " + in + " " + out + " --ascii=yes", "normals " + in + " " + out + " --orientation sideways",
        "field " + in + " " + out + " --orientation"}) {
    INFO(arguments);
    const Run r = run(arguments, dir);
    CHECK(r.exit_code == 2);
    CHECK(lines(r.err) == (arguments.empty() ? lines(r.err) : 1));  // with no command: the overview
    CHECK_FALSE(std::filesystem::exists(out));
  }
}

namespace {

std::string ply_header(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::string header, line;
  while (std::getline(in, line) && line != "end_header") header += line + "\n";
  return header;
}

}  // namespace

TEST_CASE("cli: field and render on the bunny", "[cli][data]") {
  DIRFIELD_REQUIRE_DATA("meshes/bunny00.off");
  const std::string dir = test::scratch_folder("cli_field");
  const std::string bunny = dirfield_data::file("meshes/bunny00.off");
  const Run field = run("field " + bunny + " " + dir + "/field.ply --source -0.33,0.296,0.13,0.05 "
                        "--sink -0.26,-0.49,0,0.05,1,0,0 --passes 5 --report " + dir + "/field.json", dir);
  CHECK(field.exit_code == 0);
  CHECK(field.err.empty());
  CHECK(ply_header(dir + "/field.ply") ==
        "ply\nformat binary_little_endian 1.0\ncomment written by dirfield\nelement vertex 37706\n"
        "property double x\nproperty double y\nproperty double z\nproperty float nx\nproperty float ny\n"
        "property float nz\nproperty float dx\nproperty float dy\nproperty float dz\nproperty uchar constrained\n"
        "property float dist\n");
  const std::string report = slurp(dir + "/field.json");
  for (const char* key : {"\"energy_after_wavefront\"", "\"energy_after_relaxation\"", "\"singularities\"",
                          "\"singularity_index_sum\": 2", "\"wavefront\"", "\"relaxation\"", "\"graph\""})
    CHECK_THAT(report, Catch::Matchers::Contains(key));

  const Run render = run("render " + dir + "/field.ply " + dir + "/field.png --color-by dist --view 30,15 --size 300,200", dir);
  CHECK(render.exit_code == 0);
  const std::string png = slurp(dir + "/field.png");
  REQUIRE(png.size() > 1000);
  CHECK(png.substr(1, 3) == "PNG");

  // With no option at all: one random seed, a complete field.
  const Run plain = run("field " + dirfield_data::file("points_3/kitten.xyz") + " " + dir + "/kitten.ply --report " +
                        dir + "/kitten.json", dir);
  CHECK(plain.exit_code == 0);
  CHECK_THAT(slurp(dir + "/kitten.json"), Catch::Matchers::Contains("\"random_seeds\": 1") &&
                                              Catch::Matchers::Contains("\"wavefront_fallbacks\": 0"));
}

TEST_CASE("cli: field with a symmetry and a guide", "[cli]") {
  const std::string dir = test::scratch_folder("cli_guides");
  write_sphere_xyz(dir + "/sphere.xyz", 4000, 9);
  const std::string in = dir + "/sphere.xyz";
  const std::string common = "ply\nformat binary_little_endian 1.0\ncomment written by dirfield\nelement vertex 4000\n"
                             "property double x\nproperty double y\nproperty double z\nproperty float nx\nproperty float ny\n"
                             "property float nz\nproperty float dx\nproperty float dy\nproperty float dz\n"
                             "property uchar constrained\nproperty float dist\n";

  const Run harmonic = run("field " + in + " " + dir + "/harmonic.ply --guide harmonic --source 0,0,1,0.2 "
                           "--sink 0,0,-1,0.2 --report " + dir + "/harmonic.json", dir);
  CHECK(harmonic.exit_code == 0);
  CHECK(ply_header(dir + "/harmonic.ply") == common + "property float potential\n");
  CHECK_THAT(slurp(dir + "/harmonic.json"), Catch::Matchers::Contains("\"singularities\": 2,") &&
                                                Catch::Matchers::Contains("\"singularities_not_at_discontinuities\": 0") &&
                                                Catch::Matchers::Contains("\"directions_from_guide\": ") &&
                                                Catch::Matchers::Contains("\"harmonic_guidance\""));

  const Run lines = run("field " + in + " " + dir + "/lines.ply --symmetry 2 --guide curvature --guide-weight 2 "
                        "--report " + dir + "/lines.json", dir);
  CHECK(lines.exit_code == 0);
  CHECK(ply_header(dir + "/lines.ply") == common + "property float k1\nproperty float k2\n");
  CHECK_THAT(slurp(dir + "/lines.json"), Catch::Matchers::Contains("\"guide_discrepancy\"") &&
                                             Catch::Matchers::Contains("\"singularity_index_sum\": 2"));
  CHECK(run("render " + dir + "/lines.ply " + dir + "/lines.png --symmetry 2 --color-by k1", dir).exit_code == 0);
  CHECK(std::filesystem::file_size(dir + "/lines.png") > 1000);

  const Run polar = run("polar " + in + " " + dir + "/polar.ply --guide harmonic --source 0,0,1,0.2,1,0,0 "
                        "--sink 0,0,-1,0.2 --integrator rk4 --report " + dir + "/polar.json", dir);
  CHECK(polar.exit_code == 0);
  CHECK(ply_header(dir + "/polar.ply") == common + "property float potential\nproperty float r\nproperty float theta\n"
                                                  "property float t\nproperty int source\nproperty int sink\n");
  CHECK_THAT(slurp(dir + "/polar.json"), Catch::Matchers::Contains("\"points_without_source\": 0,") &&
                                             Catch::Matchers::Contains("\"points_without_sink\": 0,"));
  // With one source and one sink and nothing shaping the field: harmonic coordinates, against the sphere's own
  // (theta the longitude from the reference direction, t the area's share above, r the arc from the pole).
  const Run harmonic_polar = run("polar " + in + " " + dir + "/hpolar.ply --source 0,0,1,0.2,1,0,0 --sink 0,0,-1,0.2 "
                                 "--report " + dir + "/hpolar.json", dir);
  CHECK(harmonic_polar.exit_code == 0);
  const std::string polar_report = slurp(dir + "/hpolar.json");
  const std::size_t radius_at = polar_report.find("\"radius\": ");
  REQUIRE(radius_at != std::string::npos);
  const double h = std::stod(polar_report.substr(radius_at + 10));
  CHECK_THAT(harmonic_polar.out, Catch::Matchers::Contains("harmonic coordinates"));
  const std::string header = common + "property float potential\nproperty float r\nproperty float theta\n"
                                      "property float t\nproperty int source\nproperty int sink\nend_header\n";
  const std::string ply = slurp(dir + "/hpolar.ply");
  REQUIRE(ply.rfind(header, 0) == 0);
  const std::size_t row_size = 3 * 8 + 6 * 4 + 1 + 5 * 4 + 2 * 4;
  REQUIRE(ply.size() == header.size() + 4000 * row_size);
  double worst_theta = 0, mean_theta = 0, worst_t = 0, worst_r = 0, worst_direction = 0;
  std::size_t away = 0;
  for (std::size_t i = 0; i != 4000; ++i) {
    const char* row = ply.data() + header.size() + i * row_size;
    double p[3];
    float d[3], polar[5];  // dist, potential, r, theta, t
    std::int32_t ends[2];
    std::memcpy(p, row, sizeof p);
    std::memcpy(d, row + 36, sizeof d);
    std::memcpy(polar, row + 49, sizeof polar);
    std::memcpy(ends, row + 69, sizeof ends);
    CHECK((ends[0] == 0 && ends[1] == 1));
    const double longitude = std::atan2(p[1], p[0]), colatitude = std::acos(std::clamp(p[2], -1., 1.));
    if (colatitude > 0.3 && colatitude < M_PI - 0.3) {  // where the library states the angle's accuracy
      const double error = std::abs(std::remainder(double(polar[3]) - longitude, 2 * M_PI));
      worst_theta = std::max(worst_theta, error);
      mean_theta += error;
      ++away;
    }
    if (std::abs(p[2]) > 0.9) continue;  // beyond the discs' rims by about 0.25
    worst_t = std::max(worst_t, std::abs(double(polar[4]) - (1 - p[2]) / 2));
    worst_r = std::max(worst_r, std::abs(double(polar[2]) - colatitude) / colatitude);
    const double ring = std::sqrt(p[0] * p[0] + p[1] * p[1]);  // the direction against the meridian's, south
    worst_direction = std::max(worst_direction, std::acos(std::clamp((d[0] * p[0] * p[2] + d[1] * p[1] * p[2] - d[2] * ring * ring) / ring, -1., 1.)));
  }
  REQUIRE(away > 0);
  mean_theta /= double(away);
  INFO("harmonic polar on 4000 sphere samples: theta error mean " << mean_theta * 180 / M_PI << " deg, worst "
       << worst_theta * 180 / M_PI << " deg (h " << h << "), t " << worst_t << ", r " << 100 * worst_r << "%, direction "
       << worst_direction * 180 / M_PI << " deg");
  // The accuracy the library states for the harmonic angle (harmonic_angle.h): beyond 0.3 of the centers,
  // a mean error of at most 0.25 degrees and a worst of at most (h / 0.3)^2 radians.
  CHECK(mean_theta < 0.25 * M_PI / 180);
  CHECK(worst_theta < (h / 0.3) * (h / 0.3));
  CHECK(worst_t < 0.02);
  CHECK(worst_direction < 5 * M_PI / 180);
  CHECK(worst_r < 0.2);  // a shortest path through random samples zigzags: longer than the arc
  for (const auto& [options, message] : std::vector<std::pair<std::string, std::string>>{
           {"--source 0,0,1,0.2 --integrator midpoint", "euler or rk4"},
           {"--source 0,0,1,0.2 --polar-method harmonic", "exactly one source and one sink"},
           {"--source 0,0,1,0.2 --sink 0,0,-1,0.2 --polar-method harmonic --step 0.01", "--step shapes"},
           {"--source 0,0,1,0.2 --sink 0,0,-1,0.2 --polar-method spiral", "harmonic or traced"},
           {"--source 0,0,1,0.2 --projection plane", "mls or jet"},
           {"", "at least one --source or --sink"}}) {
    const Run bad = run("polar " + in + " " + dir + "/bad.ply " + options, dir);
    CHECK(bad.exit_code == 2);
    CHECK_THAT(bad.err, Catch::Matchers::Contains(message));
    CHECK_FALSE(std::filesystem::exists(dir + "/bad.ply"));
  }

  const Run lines_obj = run("streamlines " + in + " " + dir + "/lines.obj --guide harmonic --source 0,0,1,0.2 "
                            "--sink 0,0,-1,0.2 --angles 12 --distances 3", dir);
  CHECK(lines_obj.exit_code == 0);
  std::size_t polylines = 0;
  std::ifstream obj(dir + "/lines.obj");
  for (std::string line; std::getline(obj, line);) polylines += line.rfind("l ", 0) == 0;
  CHECK(polylines == 2 * (12 + 3));  // around the source and around the sink
  CHECK(run("streamlines " + in + " " + dir + "/x.obj --source 0,0,1,0.2 --angles 2", dir).exit_code == 2);

  const Run cross = run("field " + in + " " + dir + "/cross.ply --symmetry 4 --passes 30 --report " + dir + "/cross.json", dir);
  CHECK(cross.exit_code == 0);
  CHECK_THAT(slurp(dir + "/cross.json"), Catch::Matchers::Contains("\"singularity_index_sum\": 2"));
}

TEST_CASE("cli: field options and their errors", "[cli][errors]") {
  const std::string dir = test::scratch_folder("cli_field_bad");
  write_sphere_xyz(dir + "/sphere.xyz", 3000, 8);  // a small sphere, with normals
  test::write_text(dir + "/good.txt", "# index dx dy dz\n0 1 0 0\n7 0 1 0 free\n");
  test::write_text(dir + "/bad_index.txt", "3000 1 0 0\n");
  test::write_text(dir + "/bad_words.txt", "0 1 zero 0\n");
  test::write_text(dir + "/bad_flag.txt", "0 1 0 0 loose\n");
  test::write_text(dir + "/zero.txt", "0 0 0 0\n");
  const std::string in = dir + "/sphere.xyz", out = dir + "/out.ply";
  CHECK(run("field " + in + " " + out + " --directions " + dir + "/good.txt --passes 2", dir).exit_code == 0);
  std::filesystem::remove(out);
  // The other field methods: the same columns (dist is still Eq. 1's), their own report entries.
  for (const std::string method : {"multiresolution", "smoothest"}) {
    INFO(method);
    const Run r = run("field " + in + " " + out + " --source 0,0,1,0.2 --sink 0,0,-1,0.2 --method " + method +
                          " --report " + dir + "/method.json", dir);
    CHECK(r.exit_code == 0);
    CHECK_THAT(ply_header(out), Catch::Matchers::Contains("property float dist\n"));
    const std::string report = slurp(dir + "/method.json");
    CHECK_THAT(report, Catch::Matchers::Contains(method == "smoothest" ? "\"energy_lower_bound\"" : "\"levels\""));
    CHECK_THAT(report, Catch::Matchers::Contains("\"singularity_index_sum\": 2"));
    CHECK_FALSE(report.find("\"wavefront\"") != std::string::npos);
    std::filesystem::remove(out);
  }
  struct Case {
    std::string options, message;
    int code;
  };
  for (const Case& c : std::vector<Case>{
           {"--directions " + dir + "/bad_index.txt", "index 3000", 1},
           {"--directions " + dir + "/bad_words.txt", "line 1", 1},
           {"--directions " + dir + "/bad_flag.txt", "loose", 1},
           {"--directions " + dir + "/zero.txt", "nonzero", 1},
           {"--directions " + dir + "/missing.txt", "cannot open", 1},
           {"--source 0,0,5,0.1", "contains no point", 1},
           {"--source 0,0,1", "X,Y,Z,R", 2},
           {"--source 0,0,1,-1", "radius", 2},
           {"--sink 0,0,-1,0.1,0,0,0", "reference direction is zero", 2},
           {"--sink a,0,-1,0.1", "finite number", 2},
           {"--passes -1", "out of range", 2},
           {"--normals guess", "estimate or input", 2},
           {"--radius 0", "out of range", 2},
           {"--symmetry 3", "expected 1, 2 or 4", 2},
           {"--symmetry 8", "out of range", 2},
           {"--guide smooth", "none, curvature or harmonic", 2},
           {"--method fastest", "wavefront, multiresolution or smoothest", 2},
           {"--guide-weight 1", "needs --guide", 2},
           {"--guide curvature --guide-weight -1", "out of range", 2},
           {"--guide harmonic --source 0,0,1,0.2", "at least one source and one sink", 1},
           {"--guide harmonic --source 0,0,1,0.2 --sink 0,0,-1,0.2 --directions " + dir + "/good.txt",
            "cannot take --directions", 2},
       }) {
    INFO(c.options);
    const Run r = run("field " + in + " " + out + " " + c.options, dir);
    CHECK(r.exit_code == c.code);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Catch::Matchers::Contains(c.message));
    CHECK_FALSE(std::filesystem::exists(out));
  }
  const Run missing_property = run("render " + in + " " + dir + "/x.png --color-by nothing", dir);
  CHECK(missing_property.exit_code == 1);
  CHECK_THAT(missing_property.err, Catch::Matchers::Contains("nothing"));
  CHECK(run("render " + in + " " + dir + "/x.png --size 10", dir).exit_code == 2);
  CHECK(run("render " + in + " " + dir + "/x.png --symmetry 3", dir).exit_code == 2);
  CHECK_FALSE(std::filesystem::exists(dir + "/x.png"));
}

TEST_CASE("cli: map one sphere onto a sphere twice as large", "[cli][map]") {
  const std::string dir = test::scratch_folder("cli_map");
  write_sphere_xyz(dir + "/a.xyz", 4000, 11);
  std::string xyz;
  for (const auto& [p, normal] : test::sphere_samples(5000, 12, 2))
    xyz += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + " " +
           std::to_string(normal.x()) + " " + std::to_string(normal.y()) + " " + std::to_string(normal.z()) + "\n";
  test::write_text(dir + "/b.xyz", xyz);
  const std::string poles = "--a-source 0,0,1,0.15 --a-sink 0,0,-1,0.15 --b-source 0,0,2,0.3 --b-sink 0,0,-2,0.3";
  // By the harmonic charts (the default with one source and one sink) and by streamline fans.
  for (const std::string method : {"", " --map-method fan"}) {
    const Run map = run("map " + dir + "/a.xyz " + dir + "/b.xyz " + dir + "/map.ply " + poles + method, dir);
    CHECK(map.exit_code == 0);
    CHECK_THAT(map.out, Catch::Matchers::Contains("4000 mapped, 0 unmapped"));
    const std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by dirfield\nelement vertex 4000\n"
                               "property double x\nproperty double y\nproperty double z\nproperty float nx\nproperty float ny\n"
                               "property float nz\nproperty float mx\nproperty float my\nproperty float mz\n"
                               "property uchar mapped\nproperty float theta\nproperty float t\nend_header\n";
    const std::string ply = slurp(dir + "/map.ply");
    REQUIRE(ply.rfind(header, 0) == 0);
    REQUIRE(ply.size() == header.size() + 4000 * (3 * 8 + 6 * 4 + 1 + 2 * 4));
    // Each image is near twice its point (the fields' own error aside: a few percent at this sampling) and on
    // the sphere of radius 2.
    std::vector<double> error;
    for (std::size_t i = 0; i != 4000; ++i) {
      const char* row = ply.data() + header.size() + i * 57;
      double p[3];
      float m[3];
      std::memcpy(p, row, sizeof p);
      std::memcpy(m, row + 36, sizeof m);
      CHECK(row[48] == 1);
      CHECK(std::abs(std::sqrt(CGAL::square(m[0]) + CGAL::square(m[1]) + CGAL::square(m[2])) - 2) < 0.02);
      error.push_back(std::sqrt(CGAL::square(m[0] - 2 * p[0]) + CGAL::square(m[1] - 2 * p[1]) + CGAL::square(m[2] - 2 * p[2])) / 2);
    }
    WARN("map" << method << ": |image - 2p| / 2: median " << test::quantile(error, 0.5) << ", max " << test::quantile(error, 1));
    CHECK(test::quantile(error, 0.5) < 0.02);
  }

  const Run one_sink = run("map " + dir + "/a.xyz " + dir + "/b.xyz " + dir + "/bad.ply --a-source 0,0,1,0.15 "
                           "--a-sink 0,0,-1,0.15 --b-source 0,0,2,0.3 --b-sink 0,0,-2,0.3 --b-sink 2,0,0,0.3", dir);
  CHECK(one_sink.exit_code == 1);
  // Refused before either field is computed: the one line, no warning about the saddle B's field would have.
  CHECK(one_sink.err == "dirfield map: Surface_map: the two surfaces need as many sources (1 and 1) and sinks (1 and 2)\n");
  CHECK_FALSE(std::filesystem::exists(dir + "/bad.ply"));
  const Run none = run("map " + dir + "/a.xyz " + dir + "/b.xyz " + dir + "/bad.ply --b-source 0,0,2,0.3", dir);
  CHECK(none.exit_code == 2);
  CHECK_THAT(none.err, Catch::Matchers::Contains("map needs --a-source"));
  // The harmonic map uses no direction field: options shaping one are refused with it.
  const Run guided = run("map " + dir + "/a.xyz " + dir + "/b.xyz " + dir + "/bad.ply " + poles + " --passes 3 --map-method harmonic", dir);
  CHECK(guided.exit_code == 2);
  CHECK_THAT(guided.err, Catch::Matchers::Contains("--passes shapes a direction field or its streamlines"));
  const Run method = run("map " + dir + "/a.xyz " + dir + "/b.xyz " + dir + "/bad.ply " + poles + " --map-method streamlines", dir);
  CHECK(method.exit_code == 2);
  CHECK_FALSE(std::filesystem::exists(dir + "/bad.ply"));
}

TEST_CASE("cli: texture from a PNG exemplar, and its errors", "[cli][texture]") {
  const std::string dir = test::scratch_folder("cli_texture");
  write_sphere_xyz(dir + "/sphere.xyz", 4000, 13);
  dirfield::IO::Image exemplar(24, 20);
  for (int y = 0; y != 20; ++y)
    for (int x = 0; x != 24; ++x) exemplar.pixel(x, y)[0] = std::uint8_t(10 * x), exemplar.pixel(x, y)[1] = std::uint8_t(12 * y);
  dirfield::IO::write_PNG(dir + "/exemplar.png", exemplar);
  const std::string in = dir + "/sphere.xyz", png = dir + "/exemplar.png";
  const Run texture = run("texture " + in + " " + png + " " + dir + "/texture.ply --guide harmonic --source 0,0,1,0.2 "
                          "--sink 0,0,-1,0.2 --neighborhood 5 --random-seed 3 --report " + dir + "/texture.json", dir);
  CHECK(texture.exit_code == 0);
  const std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by dirfield\nelement vertex 4000\n"
                             "property double x\nproperty double y\nproperty double z\nproperty float nx\nproperty float ny\n"
                             "property float nz\nproperty float dx\nproperty float dy\nproperty float dz\n"
                             "property uchar constrained\nproperty float dist\nproperty float potential\n"
                             "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  const std::string ply = slurp(dir + "/texture.ply");
  REQUIRE(ply.rfind(header, 0) == 0);
  const std::size_t row = 3 * 8 + 6 * 4 + 1 + 2 * 4 + 3;
  REQUIRE(ply.size() == header.size() + 4000 * row);
  for (std::size_t i = 0; i != 4000; ++i) {  // every color is one of the exemplar's
    const auto* c = reinterpret_cast<const std::uint8_t*>(ply.data() + header.size() + i * row + row - 3);
    REQUIRE((c[0] % 10 == 0 && c[0] < 240 && c[1] % 12 == 0 && c[1] < 240 && c[2] == 255));
  }
  CHECK_THAT(slurp(dir + "/texture.json"), Catch::Matchers::Contains("\"texture_random_choices\": 1,"));

  // The picture shows the texture: with the shading divided out (every exemplar color has blue 255, so a
  // pixel's blue is 255 times its shade), a pixel's red and green are those of a point's color, up to the
  // blending of neighboring splats. A picture in the default gray would be (255, 255) everywhere.
  REQUIRE(run("render " + dir + "/texture.ply " + dir + "/texture.png --size 300,300", dir).exit_code == 0);
  const dirfield::IO::Image picture = dirfield::IO::read_PNG(dir + "/texture.png");
  std::vector<std::array<int, 2>> file_colors;
  for (std::size_t i = 0; i != 4000; ++i) {
    const auto* c = reinterpret_cast<const std::uint8_t*>(ply.data() + header.size() + i * row + row - 3);
    file_colors.push_back({c[0], c[1]});
  }
  std::size_t covered = 0, matched = 0;
  for (int y = 0; y != picture.height; ++y)
    for (int x = 0; x != picture.width; ++x) {
      const std::uint8_t* px = picture.pixel(x, y);
      if ((px[0] == 255 && px[1] == 255 && px[2] == 255) || px[2] < 64) continue;  // background, deep shade
      ++covered;
      const double r = px[0] * 255. / px[2], g = px[1] * 255. / px[2];
      for (const auto& c : file_colors)
        if (std::abs(r - c[0]) <= 12 && std::abs(g - c[1]) <= 12) {
          ++matched;
          break;
        }
    }
  INFO("pixels " << covered << ", with a point's color " << matched);
  REQUIRE(covered > 20000);
  CHECK(matched >= 0.95 * double(covered));
  CHECK(run("texture " + in + " " + png + " " + dir + "/exhaustive.ply --exhaustive --neighborhood 3", dir).exit_code == 0);

  for (const auto& [options, code, message] : std::vector<std::tuple<std::string, int, std::string>>{
           {"--neighborhood 6", 2, "must be odd"},
           {"--neighborhood 41", 2, "--neighborhood"},
           {"--texel 0", 2, "--texel"},
           {"--texture-direction 1", 2, "--texture-direction"},
           {"--refinement-passes -1", 2, "--refinement-passes"}}) {
    const Run bad = run("texture " + in + " " + png + " " + dir + "/bad.ply " + options, dir);
    CHECK(bad.exit_code == code);
    CHECK_THAT(bad.err, Catch::Matchers::Contains(message));
    CHECK_FALSE(std::filesystem::exists(dir + "/bad.ply"));
  }
  test::write_text(dir + "/broken.pat", "GPAT?");
  const Run broken = run("texture " + in + " " + dir + "/broken.pat " + dir + "/bad.ply", dir);
  CHECK(broken.exit_code == 1);
  CHECK_THAT(broken.err, Catch::Matchers::Contains("broken.pat: not a GIMP pattern"));
  CHECK_FALSE(std::filesystem::exists(dir + "/bad.ply"));
}

namespace {

/// Waits (at most a minute) until process `pid` runs the command-line program and catches SIGINT (its
/// handler installed: Linux's SigCgt mask), so that a signal sent next tests the program, not the shell or
/// the loader still starting (under ASan and a loaded machine that took more than 200 ms).
bool catches_interrupts(pid_t pid) {
  const std::string proc = "/proc/" + std::to_string(pid);
  const std::filesystem::path program = std::filesystem::canonical(DIRFIELD_CLI);
  for (int attempt = 0; attempt != 6000; ++attempt) {
    std::error_code error;
    if (std::filesystem::read_symlink(proc + "/exe", error) == program) {
      std::ifstream status(proc + "/status");
      for (std::string line; std::getline(status, line);)
        if (line.rfind("SigCgt:", 0) == 0 && (std::stoull(line.substr(7), nullptr, 16) & (1ull << (SIGINT - 1)))) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

/// Starts `command` through sh in a child process, its stderr to `stderr_file` and its stdout discarded.
pid_t spawn(const std::string& command, const std::string& stderr_file) {
  const pid_t child = fork();
  if (child == 0) {
    std::freopen(stderr_file.c_str(), "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return child;
}

}  // namespace

TEST_CASE("cli: a progress bar on a terminal, and Ctrl-C stops with exit code 130 and no output file", "[cli][interrupt]") {
  const std::string dir = test::scratch_folder("cli_interrupt");
  write_sphere_xyz(dir + "/sphere.xyz", 200000, 12);
  const std::string field = std::string(DIRFIELD_CLI) + " field " + dir + "/sphere.xyz " + dir +
                            "/out.ply --source 0,0,1,0.1 --sink 0,0,-1,0.1 --passes 150";

  // On a terminal (script(1) gives it one) the stages show with their bars; piped, stderr stays empty.
  const Run shown = run_shell("script -qec '" + field + "' /dev/null", dir);
  CHECK(shown.exit_code == 0);
  CHECK_THAT(shown.out, Catch::Matchers::Contains("wavefront [") && Catch::Matchers::Contains("relaxation [") &&
                            Catch::Matchers::Contains("] 100%"));
  CHECK(std::filesystem::exists(dir + "/out.ply"));
  std::filesystem::remove(dir + "/out.ply");
  CHECK(run_shell(field, dir).err.empty());
  std::filesystem::remove(dir + "/out.ply");

  // SIGINT while it runs (at any stage: reading, the graph, the wavefront or relaxation), counted from when
  // the program is ready to catch it.
  for (const int delay_ms : {200, 1500}) {
    INFO("SIGINT after " << delay_ms << " ms");
    const pid_t child = spawn(field, dir + "/stderr");
    REQUIRE(child >= 0);
    REQUIRE(catches_interrupts(child));
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(child, SIGINT);
    int status = 0;
    waitpid(child, &status, 0);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 130);
    CHECK(slurp(dir + "/stderr") == "dirfield field: interrupted\n");
    CHECK_FALSE(std::filesystem::exists(dir + "/out.ply"));
  }
  std::size_t files = 0;  // the input and the captured streams: no temporary file left
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files += entry.is_regular_file();
  CHECK(files == 3);
}

TEST_CASE("cli: SIGTERM stops a map inside its streamline fan within a second, exit 130, no output file",
          "[cli][interrupt][data]") {
  DIRFIELD_REQUIRE_DATA("meshes/camel.off");
  // The camel's fan, harmonically guided from its head to a hind foot, refines for minutes: the signal
  // arrives while it traces.
  const std::string dir = test::scratch_folder("cli_map_interrupt");
  write_sphere_xyz(dir + "/sphere.xyz", 25000, 5);
  const std::string map = std::string(DIRFIELD_CLI) + " map " + dirfield_data::file("meshes/camel.off") + " " + dir +
                          "/sphere.xyz " + dir + "/out.ply --a-source -0.0008,0.441,0.479,0.036 --a-sink " +
                          "-0.0573,-0.484,-0.448,0.036 --b-source 0,0,1,0.1 --b-sink 0,0,-1,0.1 --map-method fan";
  const pid_t child = spawn(map, dir + "/stderr");
  REQUIRE(child >= 0);
  REQUIRE(catches_interrupts(child));
  std::this_thread::sleep_for(std::chrono::seconds(12));
  const auto sent = std::chrono::steady_clock::now();
  kill(child, SIGTERM);
  int status = 0;
  waitpid(child, &status, 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  WARN("map stopped " << seconds << " s after SIGTERM");
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK_THAT(slurp(dir + "/stderr"), Catch::Matchers::EndsWith("dirfield map: interrupted\n"));
  CHECK(seconds < 1);
  CHECK_FALSE(std::filesystem::exists(dir + "/out.ply"));
}

namespace {

/// Whether every float and double of a binary little-endian PLY's vertices is finite (uchar, int too).
bool ply_values_finite(const std::string& file) {
  const std::string text = slurp(file), end = "end_header\n";
  const std::size_t body = text.find(end);
  if (body == std::string::npos) return false;
  std::istringstream header(text.substr(0, body));
  std::size_t count = 0;
  std::vector<std::string> types;
  for (std::string line; std::getline(header, line);) {
    std::istringstream words(line);
    std::string first, type, name;
    words >> first;
    if (first == "element") words >> name >> count;
    if (first == "property") words >> type, types.push_back(type);
  }
  const char* p = text.data() + body + end.size();
  const char* const stop = text.data() + text.size();
  for (std::size_t row = 0; row != count; ++row)
    for (const std::string& type : types) {
      const std::size_t size = type == "double" ? 8 : type == "float" || type == "int" || type == "uint" ? 4 : 1;
      if (p + size > stop) return false;
      if (type == "float") {
        float v;
        std::memcpy(&v, p, 4);
        if (!std::isfinite(v)) return false;
      } else if (type == "double") {
        double v;
        std::memcpy(&v, p, 8);
        if (!std::isfinite(v)) return false;
      }
      p += size;
    }
  return p == stop;
}

}  // namespace

// Every bad input of the manual's list ("Bad input"), through the program: a clear one-line error (exit 1,
// or 2 for a usage mistake) and no output file, or a reported fallback and an output without NaN.
TEST_CASE("cli: each kind of bad input gets a clear error or a reported fallback", "[cli][errors]") {
  const std::string dir = test::scratch_folder("cli_bad_kinds");
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0, 1);
  std::string plane, line, duplicated, zero_normal;
  for (int i = 0; i != 2000; ++i) {
    const std::string xy = std::to_string(unit(rng)) + " " + std::to_string(unit(rng)) + " 0";
    plane += xy + " 0 0 1\n";
    if (i < 500) duplicated += xy + " 0 0 1\n" + xy + " 0 0 1\n";
    if (i < 500) zero_normal += xy + (i == 7 ? " 0 0 0\n" : " 0 0 1\n");
    if (i < 200) line += std::to_string(0.01 * i) + " " + std::to_string(0.02 * i) + " 0\n";
  }
  std::string big;  // 100,000 points in a unit cube
  for (int i = 0; i != 100000; ++i)
    big += std::to_string(unit(rng)) + " " + std::to_string(unit(rng)) + " " + std::to_string(unit(rng)) + "\n";
  test::write_text(dir + "/plane.xyz", plane);
  test::write_text(dir + "/line.xyz", line);
  test::write_text(dir + "/duplicated.xyz", duplicated);
  test::write_text(dir + "/zero_normal.xyz", zero_normal);
  test::write_text(dir + "/big.xyz", big);
  test::write_text(dir + "/one.xyz", "0 0 0 0 0 1\n");
  test::write_text(dir + "/inf.xyz", "0 0 0\n1 inf 0\n0 1 0\n");
  test::write_text(dir + "/nan_normal.xyz", "0 0 0 0 0 1\n1 0 0 nan 0 1\n0 1 0 0 0 1\n");
  test::write_text(dir + "/truncated.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
                                           "property float y\nproperty float z\nend_header\nabc");
  test::write_text(dir + "/no_y.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n2\n3\n");
  test::write_text(dir + "/unterminated.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  test::write_text(dir + "/malformed.off", "OFF\nthree 0 0\n");
  test::write_text(dir + "/not_a.png", "this is text\n");
  test::write_text(dir + "/integer_x.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty uchar x\nproperty float y\n"
                                           "property float z\nend_header\n1 0 0\n2 0 0\n3 0 0\n");
  test::write_text(dir + "/property_first.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\n"
                                                "property float y\nproperty float z\nend_header\n1 0 0\n");
  {  // a 2 x 2 PNG whose image data is damaged (found by fuzzing: the reader leaked its row buffer)
    dirfield::IO::Image image(2, 2, {200, 10, 10});
    dirfield::IO::write_PNG(dir + "/damaged.png", image);
    std::string bytes = slurp(dir + "/damaged.png");
    const std::size_t data = bytes.find("IDAT");
    REQUIRE(data != std::string::npos);
    bytes[data + 6] = char(bytes[data + 6] ^ 0x5a);
    test::write_text(dir + "/damaged.png", bytes);
  }
  const std::string out = dir + "/out.ply", in = dir + "/";
  struct Case {
    std::string what, arguments;
    int exit_code;
    std::string message;  ///< in stderr; "" for none
  };
  const std::vector<Case> cases = {
      {"one point", "field " + in + "one.xyz " + out, 1, "one point has no neighbors"},
      {"collinear points: no tangent plane anywhere, refused", "field " + in + "line.xyz " + out, 1,
       "no point has a tangent plane: the 200 points are all equal or on one line"},
      {"coplanar points", "field " + in + "plane.xyz " + out + " --normals estimate", 0, ""},
      {"duplicate points", "field " + in + "duplicated.xyz " + out + " --source 0.5,0.5,0,0.2", 0, ""},
      {"an infinite coordinate", "field " + in + "inf.xyz " + out, 1, "malformed"},
      {"a zero normal", "field " + in + "zero_normal.xyz " + out, 1, "normal 7 is zero or not finite"},
      {"a NaN normal", "field " + in + "nan_normal.xyz " + out, 1, "normal 1 is zero or not finite"},
      {"a radius so small the weights vanish", "field " + in + "plane.xyz " + out + " --radius 1e-6", 0,
       "points got a fallback direction"},
      {"a radius so large the graph would not fit", "field " + in + "big.xyz " + out + " --radius 10", 1, "smaller radius"},
      {"a source with no point inside", "field " + in + "plane.xyz " + out + " --source 5,5,5,0.1", 1, "contains no point"},
      {"a source and no sink: polar reports the points without a sink",
       "polar " + in + "plane.xyz " + out + " --source 0.5,0.5,0,0.1", 0, ""},
      {"a source and no sink on one surface of a map", "map " + in + "plane.xyz " + in + "plane.xyz " + out +
       " --a-source 0.5,0.5,0,0.1 --a-sink 0.1,0.1,0,0.1 --b-source 0.5,0.5,0,0.1", 1, "sink"},
      {"symmetry 3", "field " + in + "plane.xyz " + out + " --symmetry 3", 2, "expected 1, 2 or 4"},
      {"a truncated PLY", "field " + in + "truncated.ply " + out, 1, "truncated"},
      {"a PLY without y", "field " + in + "no_y.ply " + out, 1, "no y property"},
      {"a PLY header without end", "field " + in + "unterminated.ply " + out, 1, "not terminated"},
      {"a malformed OFF", "field " + in + "malformed.off " + out, 1, "not a number"},
      {"a missing exemplar", "texture " + in + "plane.xyz " + in + "missing.png " + out, 1, "cannot open"},
      {"an exemplar that is not a PNG", "texture " + in + "plane.xyz " + in + "not_a.png " + out, 1, "cannot read PNG"},
      {"a damaged PNG", "texture " + in + "plane.xyz " + in + "damaged.png " + out, 1, "cannot read PNG"},
      {"a PLY with integer coordinates (CGAL's reader would crash)", "field " + in + "integer_x.ply " + out, 1,
       "the PLY property x has type uchar"},
      {"a PLY property before any element (CGAL's reader would crash)", "field " + in + "property_first.ply " + out, 1,
       "comes before any element"},
      {"an output folder that does not exist", "field " + in + "plane.xyz " + in + "no/such/folder/out.ply", 1,
       "does not exist"},
  };
  for (const Case& c : cases) {
    INFO(c.what << ": dirfield " << c.arguments);
    std::filesystem::remove(out);
    const Run r = run(c.arguments, dir);
    CHECK(r.exit_code == c.exit_code);
    if (c.message.empty()) {
      CHECK(r.err.empty());
    } else {
      CHECK(lines(r.err) == 1);
      CHECK_THAT(r.err, Catch::Matchers::Contains(c.message));
    }
    CHECK(std::filesystem::exists(out) == (c.exit_code == 0));
    if (c.exit_code == 0) CHECK(ply_values_finite(out));
  }
}
