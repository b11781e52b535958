// dirfield: texture exemplars, from PNG files or GIMP pattern files (.pat).
//
// A GIMP pattern (the format of the patterns GIMP installs) is a big-endian header
// of 32-bit words: header size, version (1), width, height, bytes per pixel (1 gray, 2 gray and alpha,
// 3 RGB, 4 RGBA), the magic "GPAT", then a NUL-terminated UTF-8 name filling the header; the pixels follow,
// row by row from the top. Alpha is dropped and gray is spread to RGB.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_IO_READ_EXEMPLAR_H
#define DIRFIELD_IO_READ_EXEMPLAR_H

#include <dirfield/IO/PNG.h>
#include <dirfield/errors.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace dirfield {
namespace IO {

/// The largest side `read_GIMP_pattern` accepts (GIMP's own limit is 10,000).
constexpr std::uint32_t maximum_pattern_side = 10000;

/// Reads a GIMP pattern file (alpha is dropped, gray is spread to RGB).
/// \param filename the file
/// \returns the image
/// \throws IO_error naming the file and the problem: it cannot be opened, has no GPAT magic, another
///   version than 1, a side of 0 or above `maximum_pattern_side`, 0 or more than 4 bytes per pixel, an
///   impossible header size, or too few pixels
inline Image read_GIMP_pattern(const std::string& filename) {
  std::ifstream in(filename, std::ios::binary);
  if (!in) throw IO_error(filename + ": cannot open");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto word = [&](std::size_t i) {
    return std::uint32_t(bytes[4 * i]) << 24 | std::uint32_t(bytes[4 * i + 1]) << 16 |
           std::uint32_t(bytes[4 * i + 2]) << 8 | std::uint32_t(bytes[4 * i + 3]);
  };
  if (bytes.size() < 24 || !std::equal(bytes.begin() + 20, bytes.begin() + 24, "GPAT"))
    throw IO_error(filename + ": not a GIMP pattern (no GPAT magic)");
  const std::uint32_t header_size = word(0), version = word(1), width = word(2), height = word(3), depth = word(4);
  if (version != 1) throw IO_error(filename + ": GIMP pattern version " + std::to_string(version) + " (only 1 is known)");
  if (width == 0 || height == 0 || width > maximum_pattern_side || height > maximum_pattern_side)
    throw IO_error(filename + ": GIMP pattern of " + std::to_string(width) + " x " + std::to_string(height) + " pixels");
  if (depth < 1 || depth > 4) throw IO_error(filename + ": GIMP pattern with " + std::to_string(depth) + " bytes per pixel");
  if (header_size < 24 || header_size > bytes.size())
    throw IO_error(filename + ": GIMP pattern header size " + std::to_string(header_size) + " is impossible");
  const std::size_t pixels = std::size_t(width) * height;
  if (bytes.size() - header_size < pixels * depth)
    throw IO_error(filename + ": GIMP pattern truncated (" + std::to_string(bytes.size() - header_size) + " bytes of pixels, " +
                   std::to_string(pixels * depth) + " needed)");
  Image image{int(width), int(height)};
  const unsigned char* p = bytes.data() + header_size;
  for (std::size_t i = 0; i != pixels; ++i, p += depth)
    for (int c = 0; c != 3; ++c) image.rgb[3 * i + std::size_t(c)] = depth >= 3 ? p[c] : p[0];
  return image;
}

/// Reads an exemplar by its extension (in any case): .pat (`read_GIMP_pattern`) or .png (`read_PNG`).
/// \param filename the file
/// \returns the image
/// \throws IO_error for another extension, or what the reader throws
inline Image read_exemplar(const std::string& filename) {
  const auto dot = filename.find_last_of('.');
  std::string extension = dot == std::string::npos ? "" : filename.substr(dot + 1);
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (extension == "pat") return read_GIMP_pattern(filename);
  if (extension == "png") return read_PNG(filename);
  throw IO_error(filename + ": unknown exemplar format (expected .png or .pat)");
}

}  // namespace IO
}  // namespace dirfield

#endif  // DIRFIELD_IO_READ_EXEMPLAR_H
