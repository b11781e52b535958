// Point I/O: every format reads the real data files, PLY output round-trips with its properties, and every
// malformed file gets one clear error; no partial output file is ever left behind.
#include "support.h"

#include <dirfield/IO/read_points.h>
#include <dirfield/IO/write_PLY.h>
#include <dirfield/render_points.h>

#include <CGAL/IO/PLY.h>
#include <CGAL/property_map.h>

#include <array>
#include <fstream>

using test::Point_with_normal;
namespace params = dirfield::parameters;
using Catch::Matchers::Contains;

namespace {

using test::nm;
using test::pm;

std::vector<Point_with_normal> read(const std::string& file, dirfield::IO::Point_file_info* info = nullptr) {
  std::vector<Point_with_normal> points;
  const auto i = dirfield::IO::read_points(file, std::back_inserter(points), params::point_map(pm).normal_map(nm));
  if (info) *info = i;
  return points;
}

std::size_t files_in(const std::string& folder) {
  return std::size_t(std::distance(std::filesystem::directory_iterator(folder), std::filesystem::directory_iterator()));
}

std::string binary_ply(const std::vector<std::array<float, 3>>& rows, std::size_t declared) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(declared) +
                  "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (const auto& row : rows) s.append(reinterpret_cast<const char*>(row.data()), sizeof(row));
  return s;
}

}  // namespace

TEST_CASE("IO: the real data files read with the right counts and normals", "[io][data]") {
  DIRFIELD_REQUIRE_DATA("meshes/bunny00.off");
  struct Expected {
    const char* file;
    std::size_t points;
    bool normals;
  };
  for (const Expected& e : {Expected{"meshes/bunny00.off", 37706, false}, Expected{"meshes/hand.off", 1197, false},
                            Expected{"meshes/ChineseDragon-10kv.off", 10000, false},
                            Expected{"points_3/sphere_20k_normal.xyz", 21000, true},
                            Expected{"points_3/kitten.xyz", 5210, true}, Expected{"points_3/oni.pwn", 0, true}}) {
    INFO(e.file);
    dirfield::IO::Point_file_info info;
    const auto points = read(dirfield_data::file(e.file), &info);
    if (e.points) CHECK(points.size() == e.points);
    CHECK(info.points == points.size());
    CHECK(info.has_normals == e.normals);
    if (e.normals) CHECK(points.front().second.squared_length() == Approx(1).epsilon(1e-3));
  }
}

TEST_CASE("IO: XYZ, PWN, OFF and PLY, with and without normals", "[io]") {
  const std::string dir = test::scratch_folder("formats");
  test::write_text(dir + "/a.xyz", "# comment\n1 2 3\n4 5 6\n");
  test::write_text(dir + "/b.xyz", "1 2 3 0 0 1\n4 5 6 0 1 0\n");
  test::write_text(dir + "/c.pwn", "1 2 3 0 0 1\n4 5 6 1 0 0\n7 8 9 0 1 0\n");
  test::write_text(dir + "/d.off", "OFF\n# a comment\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  test::write_text(dir + "/e.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                   "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                                   "end_header\n1 2 3 0 0 1\n4 5 6 1 0 0\n");
  dirfield::IO::Point_file_info info;
  CHECK(read(dir + "/a.xyz", &info).size() == 2);
  CHECK_FALSE(info.has_normals);
  CHECK(read(dir + "/b.xyz", &info)[1].second == test::Vector(0, 1, 0));
  CHECK(info.has_normals);
  CHECK(read(dir + "/c.pwn", &info)[2].second == test::Vector(0, 1, 0));
  CHECK(read(dir + "/d.off", &info).size() == 3);
  CHECK(info.format == "off");
  const auto e = read(dir + "/e.ply", &info);
  CHECK(info.has_normals);
  CHECK(e[1].first == test::Point(4, 5, 6));
  CHECK(e[1].second == test::Vector(1, 0, 0));

  // Into a CGAL::Point_set_3, which gets a normal map only if the file has normals.
  CGAL::Point_set_3<test::Point> with, without;
  dirfield::IO::read_point_set(dir + "/e.ply", with);
  dirfield::IO::read_point_set(dir + "/a.xyz", without);
  CHECK(with.has_normal_map());
  CHECK(with.normal(*(with.begin() + 1)) == test::Vector(1, 0, 0));
  CHECK_FALSE(without.has_normal_map());
  CHECK(without.size() == 2);
}

TEST_CASE("IO: PLY output round-trips, binary and ASCII, with vector, scalar and color properties", "[io]") {
  const std::string dir = test::scratch_folder("roundtrip");
  auto points = test::sphere_samples(500, 3);
  std::vector<test::Vector> direction;
  std::vector<float> dist;
  std::vector<unsigned char> flag;
  std::vector<std::array<unsigned char, 3>> color;
  for (std::size_t i = 0; i != points.size(); ++i) {
    direction.push_back(CGAL::cross_product(points[i].second, test::Vector(0, 0, 1)));
    dist.push_back(float(i) * 0.25f);
    flag.push_back(i % 3 == 0);
    color.push_back({{(unsigned char)(i % 256), 7, 255}});
  }
  std::vector<std::size_t> ids(points.size());
  std::iota(ids.begin(), ids.end(), std::size_t(0));
  std::vector<test::Point> p;
  std::vector<test::Vector> n;
  for (const auto& x : points) {
    p.push_back(x.first);
    n.push_back(x.second);
  }
  for (bool binary : {true, false}) {
    INFO("binary: " << binary);
    const std::string file = dir + (binary ? "/out_binary.ply" : "/out_ascii.ply");
    dirfield::IO::write_PLY(file, ids,
                            params::point_map(CGAL::make_property_map(p)).normal_map(CGAL::make_property_map(n))
                                .use_binary_mode(binary),
                            dirfield::IO::vector_property<float>({"dx", "dy", "dz"}, CGAL::make_property_map(direction)),
                            dirfield::IO::scalar_property<float>("dist", CGAL::make_property_map(dist)),
                            dirfield::IO::scalar_property<unsigned char>("constrained", CGAL::make_property_map(flag)),
                            dirfield::IO::color_property(CGAL::make_property_map(color)));
    std::ifstream header(file, std::ios::binary);
    std::string format;
    std::getline(header, format);
    std::getline(header, format);
    CHECK(format == (binary ? "format binary_little_endian 1.0" : "format ascii 1.0"));

    // Read back with CGAL's own PLY reader.
    using Row = std::tuple<test::Point, test::Vector, test::Vector, float, unsigned char, int>;
    std::vector<Row> rows;
    std::ifstream in(file, std::ios::binary);
    using CGAL::IO::PLY_property;
    REQUIRE(CGAL::IO::read_PLY_with_properties(
        in, std::back_inserter(rows), CGAL::IO::make_ply_point_reader(CGAL::Nth_of_tuple_property_map<0, Row>()),
        CGAL::IO::make_ply_normal_reader(CGAL::Nth_of_tuple_property_map<1, Row>()),
        std::make_tuple(CGAL::Nth_of_tuple_property_map<2, Row>(), test::K::Construct_vector_3(),
                        PLY_property<float>("dx"), PLY_property<float>("dy"), PLY_property<float>("dz")),
        std::make_pair(CGAL::Nth_of_tuple_property_map<3, Row>(), PLY_property<float>("dist")),
        std::make_pair(CGAL::Nth_of_tuple_property_map<4, Row>(), PLY_property<unsigned char>("constrained")),
        std::make_pair(CGAL::Nth_of_tuple_property_map<5, Row>(), PLY_property<unsigned char>("red"))));
    REQUIRE(rows.size() == points.size());
    for (std::size_t i = 0; i != rows.size(); ++i) {
      REQUIRE(std::get<0>(rows[i]) == p[i]);  // doubles, exactly
      REQUIRE(std::abs(std::get<1>(rows[i]).z() - n[i].z()) < 1e-6);
      REQUIRE(std::abs(std::get<2>(rows[i]).x() - direction[i].x()) < 1e-6);
      REQUIRE(std::get<3>(rows[i]) == dist[i]);
      REQUIRE(std::get<4>(rows[i]) == flag[i]);
      REQUIRE(std::get<5>(rows[i]) == int(i % 256));
    }
  }
}

TEST_CASE("IO: malformed, truncated and non-finite input files get one clear error", "[io][errors]") {
  const std::string dir = test::scratch_folder("malformed");
  struct Case {
    const char* name;
    std::string content;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"truncated.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n", "declares 4"},
      {"bad_count.off", "OFF\nfour 1 0\n0 0 0\n", "not a number"},
      {"not_off.off", "hello\n", "not an OFF file"},
      {"empty.off", "", "not an OFF file"},
      {"truncated_ascii.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
       "1 2 3\n4 5 6\n",
       "truncated"},
      {"truncated_binary.ply", binary_ply({{1, 2, 3}, {4, 5, 6}}, 3), "truncated"},
      {"header_only.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
       "truncated"},
      {"no_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", "end_header"},
      {"nan_ascii.ply",
       "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
       "1 2 3\nnan 5 6\n",
       "malformed"},
      {"nan_binary.ply", binary_ply({{1, 2, 3}, {4, std::nanf(""), 6}}, 2), "point 1 has a non-finite"},
      {"inf_binary.ply", binary_ply({{1, 2, 3}, {4, 5, 1.f / 0.f}}, 2), "point 1 has a non-finite"},
      {"not_ply.ply", "this is not a ply file\n", "not a PLY file"},
      {"empty.ply", "", "not a PLY file"},
      {"words.xyz", "1 2 3\n4 5 abc\n", "malformed"},
      {"nan.xyz", "1 2 3\nnan 1 2\n", "malformed"},
      {"empty.xyz", "", "no points"},
      {"comments_only.xyz", "# nothing\n\n", "no points"},
      {"unknown.txt", "1 2 3\n", "unknown point file extension"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const std::string file = dir + "/" + c.name;
    test::write_text(file, c.content);
    CHECK_THROWS_AS(read(file), dirfield::IO_error);
    CHECK_THROWS_WITH(read(file), Contains(c.name) && Contains(c.message));
  }
  CHECK_THROWS_WITH(read(dir + "/missing.ply"), Contains("missing.ply") && Contains("cannot open"));
}

TEST_CASE("IO: a failed write leaves no file behind", "[io][errors]") {
  const std::string dir = test::scratch_folder("failed_write");
  std::vector<test::Point> p = {test::Point(0, 0, 0), test::Point(1, 0, 0)};
  std::vector<float> value = {1.f, std::nanf("")};
  std::vector<std::size_t> ids = {0, 1};
  const auto np = params::point_map(CGAL::make_property_map(p));
  CHECK_THROWS_WITH(dirfield::IO::write_PLY(dir + "/nan.ply", ids, np,
                                            dirfield::IO::scalar_property<float>("v", CGAL::make_property_map(value))),
                    Contains("nan.ply") && Contains("non-finite"));
  CHECK(files_in(dir) == 0);  // neither the file nor its temporary
  CHECK_THROWS_WITH(dirfield::IO::write_PLY(dir + "/no/such/folder/out.ply", ids, np), Contains("does not exist"));
  p[1] = test::Point(1, std::numeric_limits<double>::infinity(), 0);
  CHECK_THROWS_AS(dirfield::IO::write_PLY(dir + "/inf.ply", ids, np), dirfield::IO_error);
  CHECK(files_in(dir) == 0);
  // An existing file is replaced only by a complete one.
  test::write_text(dir + "/keep.ply", "old");
  CHECK_THROWS(dirfield::IO::write_PLY(dir + "/keep.ply", ids, np));
  std::ifstream kept(dir + "/keep.ply");
  std::string content;
  kept >> content;
  CHECK(content == "old");
}

TEST_CASE("render: blended splats show a smooth function on a sphere without steps between splats", "[io][render]") {
  // 4,000 samples of the unit sphere colored by their height, 400 pixels wide: splats about 10 pixels
  // across. Hard-edged discs change color by a splat's worth at every disc's edge; blended splats change it
  // gradually. Counted on horizontally adjacent pixels inside 0.8 of the disc's radius (no silhouette).
  std::vector<dirfield::Point> points;
  std::vector<dirfield::Vector> normals;
  std::vector<double> height;
  for (const auto& [p, n] : test::sphere_samples(4000, 5)) {
    points.emplace_back(p.x(), p.y(), p.z());
    normals.emplace_back(n.x(), n.y(), n.z());
    height.push_back(p.y());
  }
  const std::vector<dirfield::Color> colors = dirfield::colors_of(height);
  dirfield::Render_options options;
  options.width = options.height = 400;
  const dirfield::IO::Image image = dirfield::render_points(points, normals, options, &colors);
  std::size_t pairs = 0, steps = 0;
  const double center = 200, radius = 0.92 * 200;
  for (int y = 0; y != image.height; ++y)
    for (int x = 0; x + 1 != image.width; ++x) {
      if (std::hypot(x - center, y - center) > 0.8 * radius) continue;
      const std::uint8_t *a = image.pixel(x, y), *b = image.pixel(x + 1, y);
      int jump = 0;
      for (int c = 0; c != 3; ++c) jump = std::max(jump, std::abs(int(a[c]) - int(b[c])));
      ++pairs;
      if (jump > 4) ++steps;
    }
  INFO("adjacent pixel pairs " << pairs << ", of which steps above 4 levels " << steps);
  REQUIRE(pairs > 60000);
  CHECK(double(steps) <= 0.01 * double(pairs));
}

TEST_CASE("IO: XYZ text read in parallel blocks gives CGAL's reader's values to the bit", "[io]") {
  // Numbers in every form a file may hold them, several blocks' worth of lines, blank lines and comments;
  // then files the fast path leaves to CGAL's reader (a point count, '+' signs, a comment after a point,
  // a line of 4 numbers, "-inf" and "-nan"), which must read the same as CGAL's reader or fail the same way.
  const std::string dir = test::scratch_folder("xyz_text");
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> uniform(-1e3, 1e3);
  std::ostringstream plain, normals;
  const char* formats[] = {"%.17g", "%.6e", "%.3f", "%g", "%.0f"};
  char number[64];
  for (int i = 0; i != 200000; ++i) {
    std::string line;
    for (int k = 0; k != 6; ++k) {
      std::snprintf(number, sizeof number, formats[(i + k) % 5], uniform(rng) * std::pow(10., int(i % 13) - 6));
      line += (k ? " " : "") + std::string(number);
      if (k == 2) plain << line << (i % 1000 == 0 ? "\r\n\n# comment\n   \n" : "\n");
    }
    normals << line << '\n';
  }
  test::write_text(dir + "/plain.xyz", plain.str());
  test::write_text(dir + "/normals.xyz", normals.str());
  test::write_text(dir + "/fallback_count.xyz", "3\n1 2 3\n4 5 6\n7 8 9\n");
  test::write_text(dir + "/fallback_plus.xyz", "+1 2 3\n4 +5e+1 6\n");
  test::write_text(dir + "/fallback_comment.xyz", "1 2 3 # a point\n4 5 6\n");
  test::write_text(dir + "/bad_four.xyz", "1 2 3 4\n");
  test::write_text(dir + "/bad_inf.xyz", "1 2 3 0 0 -inf\n4 5 6 0 0 1\n");  // std::from_chars would take these
  test::write_text(dir + "/bad_nan.xyz", "1 2 3 0 0 1\n-nan 5 6 0 0 1\n");
  for (const std::string name :
       {"plain.xyz", "normals.xyz", "fallback_count.xyz", "fallback_plus.xyz", "fallback_comment.xyz"}) {
    INFO(name);
    std::vector<Point_with_normal> cgal;
    REQUIRE(CGAL::IO::read_points(dir + "/" + name, std::back_inserter(cgal),
                                  CGAL::parameters::point_map(pm).normal_map(nm)));
    const auto ours = read(dir + "/" + name);
    REQUIRE(ours.size() == cgal.size());
    std::size_t different = 0;
    for (std::size_t i = 0; i != ours.size(); ++i)
      different += ours[i].first != cgal[i].first || (name == "normals.xyz" && ours[i].second != cgal[i].second);
    CHECK(different == 0);
  }
  for (const std::string bad : {"bad_four.xyz", "bad_inf.xyz", "bad_nan.xyz"})  // as CGAL's reader refuses them
    CHECK_THROWS_WITH(read(dir + "/" + bad), Catch::Matchers::Contains("malformed or truncated xyz file"));
}
