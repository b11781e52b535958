/// \file Image.h
/// An RGB image in memory: what texture synthesis reads its exemplar into and rendering draws into
/// (`write_PNG` and `read_PNG` in IO/PNG.h save and load it; this header needs no image library).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_IO_IMAGE_H
#define DIRFIELD_IO_IMAGE_H

#include <algorithm>
#include <array>
#include <cstdint>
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
  /// A w x h image filled with one color.
  /// \param w the width \param h the height, in pixels \pre `w >= 0` and `h >= 0`
  /// \param background the color of every pixel (white by default)
  Image(int w, int h, std::array<std::uint8_t, 3> background = {255, 255, 255}) : width(w), height(h) {
    rgb.resize(std::size_t(w) * std::size_t(h) * 3);
    for (std::size_t i = 0; i != rgb.size(); ++i) rgb[i] = background[i % 3];
  }
  /// \param x the column, from the left \param y the row, from the top
  /// \pre `0 <= x < width` and `0 <= y < height`
  /// \returns the 3 bytes (R, G, B) of pixel (x, y)
  std::uint8_t* pixel(int x, int y) { return rgb.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3; }
  /// \param x the column, from the left \param y the row, from the top
  /// \pre `0 <= x < width` and `0 <= y < height`
  /// \returns the 3 bytes (R, G, B) of pixel (x, y), read-only
  const std::uint8_t* pixel(int x, int y) const {
    return rgb.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
  }
};

/// A pixel coordinate wrapped around an image's edge.
/// \param v a coordinate \param n the image's size along it \pre `n > 0`
/// \returns v modulo n, in [0, n)
inline int wrapped(int v, int n) { return ((v % n) + n) % n; }

/// The w x h part of `image` from (x, y), wrapping around its edges (a tileable pattern stays so only if
/// w and h divide its size).
/// \param image the image \param x the first column \param y the first row (any integers: they wrap)
/// \param w the width \param h the height of the part, in pixels \pre `w >= 0` and `h >= 0`
/// \returns the part; an empty image if `image` is empty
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

}  // namespace IO
}  // namespace dirfield

#endif  // DIRFIELD_IO_IMAGE_H
