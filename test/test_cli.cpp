// The dirfield command-line program: success paths, and for each bad input its exit code (1 bad input,
// 2 usage), a one-line reason on stderr and no output file.
#include "support.h"

#include <fstream>
#include <sstream>

#include <sys/wait.h>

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

Run run(const std::string& arguments, const std::string& dir) {
  const std::string command =
      std::string(DIRFIELD_CLI) + " " + arguments + " > " + dir + "/stdout 2> " + dir + "/stderr";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir + "/stdout"), slurp(dir + "/stderr")};
}

std::size_t lines(const std::string& s) { return std::size_t(std::count(s.begin(), s.end(), '\n')); }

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

  for (const char* command : {"--help", "info --help", "normals --help"}) {
    INFO(command);
    CHECK(run(command, dir).exit_code == 0);
  }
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
        "normals " + in + " " + out + " --ascii=yes"}) {
    INFO(arguments);
    const Run r = run(arguments, dir);
    CHECK(r.exit_code == 2);
    CHECK(lines(r.err) == (arguments.empty() ? lines(r.err) : 1));  // with no command: the overview
    CHECK_FALSE(std::filesystem::exists(out));
  }
}
