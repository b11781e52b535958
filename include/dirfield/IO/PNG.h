// dirfield: RGB images and PNG files (written with Boost.GIL, read with libpng; link PNG::PNG).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_IO_PNG_H
#define DIRFIELD_IO_PNG_H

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

/// An 8-bit RGB image, row-major from the top-left pixel.
struct Image {
  ///@{
  int width = 0, height = 0;  ///< in pixels
  ///@}
  std::vector<std::uint8_t> rgb;  ///< 3 bytes per pixel

  Image() = default;
  /// A w x h image filled with `background` (white by default).
  Image(int w, int h, std::array<std::uint8_t, 3> background = {255, 255, 255}) : width(w), height(h) {
    rgb.resize(std::size_t(w) * std::size_t(h) * 3);
    for (std::size_t i = 0; i != rgb.size(); ++i) rgb[i] = background[i % 3];
  }
  /// The 3 bytes (R, G, B) of pixel (x, y), x from the left and y from the top.
  std::uint8_t* pixel(int x, int y) { return rgb.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3; }
  /// The 3 bytes (R, G, B) of pixel (x, y), read-only.
  const std::uint8_t* pixel(int x, int y) const {
    return rgb.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
  }
};

/// v modulo n, in [0, n): a pixel coordinate wrapped around an image's edge.
inline int wrapped(int v, int n) { return ((v % n) + n) % n; }

/// The w x h part of `image` from (x, y), wrapping around its edges (a tileable pattern stays so only if
/// w and h divide its size).
inline Image crop(const Image& image, int x, int y, int w, int h) {
  Image out(w, h);
  if (image.width <= 0 || image.height <= 0) return Image();
  for (int j = 0; j != h; ++j)
    for (int i = 0; i != w; ++i) {
      const std::uint8_t* p = image.pixel(wrapped(x + i, image.width), wrapped(y + j, image.height));
      std::copy(p, p + 3, out.pixel(i, j));
    }
  return out;
}

/// Writes `image` as PNG; whole or not at all (an `IO_error` leaves no file).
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

/// Reads a PNG as RGB (gray, palette and alpha images are converted; 16-bit channels are reduced to 8);
/// throws `IO_error` naming the file. libpng's simplified API: its errors come back as a message, so
/// nothing is left allocated (Boost.GIL's reader leaked its row buffer on a corrupt file: found by fuzzing).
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
