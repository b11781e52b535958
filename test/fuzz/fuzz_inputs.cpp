// libFuzzer target over what dirfield reads from outside: point files (PLY, OFF, XYZ, PWN), exemplar
// images (PNG, GIMP pattern), --directions files and the command line (parsed and validated, not run). scripts/fuzz.sh builds and runs it.
//
// The first byte picks what the rest is. A documented error (dirfield::IO_error, Invalid_input,
// Resource_error, cli::Usage_error) is a correct answer; anything else that escapes, and every sanitizer
// report, is a bug.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli.h"
#include "commands.h"
#include "field_options.h"

#include <dirfield/IO/read_exemplar.h>
#include <dirfield/IO/read_points.h>
#include <dirfield/errors.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

/// A scratch file per fuzzing process, with the extension that selects the reader.
std::string scratch(const std::string& extension, const std::uint8_t* data, std::size_t size) {
  const std::string file = "/tmp/dirfield_fuzz_" + std::to_string(getpid()) + "." + extension;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return file;
}

void read_point_file(const std::string& extension, const std::uint8_t* data, std::size_t size) {
  const cli::Point_cloud cloud = cli::read_point_cloud(scratch(extension, data, size));
  // What the reader returns is usable: finite coordinates, one normal per point.
  if (cloud.points.empty() || cloud.normals.size() != cloud.points.size()) std::abort();
  for (const auto& p : cloud.points)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) std::abort();
}

void read_image(const std::string& extension, const std::uint8_t* data, std::size_t size) {
  const dirfield::IO::Image image = dirfield::IO::read_exemplar(scratch(extension, data, size));
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != 3 * std::size_t(image.width) * std::size_t(image.height))
    std::abort();
}

/// The rest as NUL-separated words: a command's arguments, parsed and validated as the command would.
void parse_command_line(const std::uint8_t* data, std::size_t size) {
  const std::vector<const cli::Command*>& commands = cli::all_commands();
  if (size == 0) return;
  const cli::Command& command = *commands[data[0] % commands.size()];
  std::vector<std::string> words = {"dirfield", command.name};
  std::string word;
  for (std::size_t i = 1; i != size; ++i) {
    if (data[i] == 0) {
      words.push_back(word);
      word.clear();
    } else {
      word += char(data[i]);
    }
  }
  words.push_back(word);
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  const cli::Arguments args = cli::parse(command, int(argv.size()), argv.data(), 2);
  const cli::Field_setup setup = cli::parse_field_options(args, 1000, command.name == "map" ? "a-" : "");
  for (const auto& d : setup.discontinuities)
    if (!(d.radius > 0) || !std::isfinite(d.radius)) std::abort();
  cli::parse_tracing_options(args, "euler");
  args.integer("threads", 0, 0, 1024);
}

/// The rest as a --directions file for a 1000-point input.
void read_directions_file(const std::uint8_t* data, std::size_t size) {
  std::string file = scratch("txt", data, size);
  std::vector<std::string> words = {"dirfield", "field", "in.xyz", "out.ply", "--directions", file};
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  const cli::Field_setup setup = cli::parse_field_options(cli::parse(cli::field_command(), 6, argv.data(), 2), 1000);
  for (const auto& [index, direction] : setup.directions)
    if (index >= 1000 || !std::isfinite(direction.squared_length()) || direction.squared_length() == 0) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t* rest = data + 1;
  const std::size_t rest_size = size - 1;
  try {
    switch (data[0] % 8) {
      case 0: read_point_file("ply", rest, rest_size); break;
      case 1: read_point_file("off", rest, rest_size); break;
      case 2: read_point_file("xyz", rest, rest_size); break;
      case 3: read_point_file("pwn", rest, rest_size); break;
      case 4: read_image("png", rest, rest_size); break;
      case 5: read_image("pat", rest, rest_size); break;
      case 6: read_directions_file(rest, rest_size); break;
      default: parse_command_line(rest, rest_size); break;
    }
  } catch (const dirfield::IO_error&) {
  } catch (const dirfield::Invalid_input&) {
  } catch (const dirfield::Resource_error&) {
  } catch (const cli::Usage_error&) {
  }
  return 0;
}
