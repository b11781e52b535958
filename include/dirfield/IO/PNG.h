// dirfield: PNG files of RGB images (written with Boost.GIL, read with libpng; link PNG::PNG).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_IO_PNG_H
#define DIRFIELD_IO_PNG_H

#include <dirfield/IO/Image.h>
#include <dirfield/errors.h>
#include <dirfield/internal/Atomic_file.h>

#include <boost/gil.hpp>
#include <boost/gil/extension/io/png.hpp>
#include <png.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace dirfield {
namespace IO {

/// Writes `image` as PNG; whole or not at all (an `IO_error` leaves no file).
/// \param filename the file \param image the image
/// \throws IO_error if the file cannot be written (its folder does not exist, the disk is full, ...)
inline void write_PNG(const std::string& filename, const Image& image) {
  namespace gil = boost::gil;
  const auto view = gil::interleaved_view(image.width, image.height,
                                          reinterpret_cast<const gil::rgb8_pixel_t*>(image.rgb.data()),
                                          std::ptrdiff_t(image.width) * 3);
  dirfield::internal::Atomic_file file(filename);
  try {
    gil::write_view(file.stream(), view, gil::png_tag());
  } catch (const std::exception& e) {
    throw IO_error(filename + ": cannot write PNG: " + e.what());
  }
  file.commit();
}

/// The largest PNG `read_PNG` accepts, in pixels (8192 x 8192): a larger header is refused before any
/// allocation.
constexpr std::size_t maximum_png_pixels = std::size_t(1) << 26;

/// Reads a PNG as RGB (gray, palette and alpha images are converted; 16-bit channels are reduced to 8).
/// Through libpng's simplified API: its errors come back as a message, so nothing is left allocated on a
/// corrupt file (Boost.GIL's reader can leak its row buffer there).
/// \param filename the file
/// \returns the image
/// \throws IO_error naming the file if it is missing, unreadable, not a valid PNG, or larger than
///   `maximum_png_pixels`
inline Image read_PNG(const std::string& filename) {
  if (!std::ifstream(filename, std::ios::binary)) throw IO_error(filename + ": cannot open (missing or unreadable)");
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, filename.c_str()))
    throw IO_error(filename + ": cannot read PNG: " + png.message);
  if (std::size_t(png.width) * png.height > maximum_png_pixels) {
    png_image_free(&png);
    throw IO_error(filename + ": PNG of " + std::to_string(png.width) + " x " + std::to_string(png.height) +
                   " pixels (at most " + std::to_string(maximum_png_pixels) + ")");
  }
  png.format = PNG_FORMAT_RGB;
  Image image(int(png.width), int(png.height));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw IO_error(filename + ": cannot read PNG: " + message);
  }
  return image;
}

}  // namespace IO
}  // namespace dirfield

#endif  // DIRFIELD_IO_PNG_H
