// Internal: a texture exemplar as texture synthesis reads it: float RGB in [0, 1] on a torus (the exemplar
// wraps around at its edges, as GIMP's tileable patterns do), padded so that no window needs a modulo, and
// the errors between a neighborhood grid and the exemplar's windows.
//
// A window at position (x, y) puts grid cell (i, j) (i along the texture's x axis, j along its y axis) on
// pixel (x + i, y - j): image rows grow downward while j grows to the left of the x axis, seen from outside.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_EXEMPLAR_TORUS_H
#define DIRFIELD_INTERNAL_EXEMPLAR_TORUS_H

#include <dirfield/IO/PNG.h>
#include <dirfield/errors.h>
#include <dirfield/internal/parallel.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace dirfield {
namespace internal {

/// An RGB color and a zero: one SIMD register, so that a window error costs one vector operation per cell.
using Texel = std::array<float, 4>;

/// One assigned cell of a neighborhood grid: the color it holds, and where it falls in a window.
struct Grid_cell {
  Texel color;
  std::int32_t offset;  ///< padded index of the cell in the window at (0, 0)
};

class Exemplar_torus {
 public:
  Exemplar_torus(const IO::Image& image, int pad)
      : width_(image.width), height_(image.height), pad_(pad), padded_width_(image.width + 2 * pad) {
    if (image.width <= 0 || image.height <= 0 || image.rgb.size() != std::size_t(image.width) * std::size_t(image.height) * 3)
      throw Invalid_input("texture exemplar: empty or inconsistent image");
    const std::size_t padded = std::size_t(padded_width_) * std::size_t(height_ + 2 * pad);
    for (auto& plane : planes_) plane.resize(padded);
    texels_.resize(padded, Texel{0, 0, 0, 0});
    for (int y = -pad; y != height_ + pad; ++y)
      for (int x = -pad; x != width_ + pad; ++x) {
        const std::uint8_t* p = image.pixel(IO::wrapped(x, width_), IO::wrapped(y, height_));
        const std::size_t k = padded_index(x, y);
        for (int c = 0; c != 3; ++c) planes_[c][k] = texels_[k][std::size_t(c)] = float(p[c]) / 255.f;
      }
    window_base_.resize(pixels());
    for (std::uint32_t p = 0; p != pixels(); ++p) window_base_[p] = (p / std::uint32_t(width_)) * std::uint32_t(padded_width_) + p % std::uint32_t(width_);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  int pad() const { return pad_; }
  std::size_t pixels() const { return std::size_t(width_) * std::size_t(height_); }

  /// x in [-pad, width + pad), y in [-pad, height + pad).
  std::size_t padded_index(int x, int y) const { return std::size_t(y + pad_) * std::size_t(padded_width_) + std::size_t(x + pad_); }
  /// The padded index of pixel p's window corner, for a cell offset (see Grid_cell). (A table: the divisions
  /// by the width cost more than a window error's arithmetic.)
  std::size_t window_base(std::uint32_t p) const { return window_base_[p]; }
  std::int32_t cell_offset(int i, int j) const { return std::int32_t(padded_index(i, -j)); }
  /// The pixel a uniform u in [0, 1) picks.
  std::uint32_t random_pixel(double u) const { return std::uint32_t(std::min(pixels() - 1, std::size_t(u * double(pixels())))); }
  /// The pixel at (x, y), wrapped onto the exemplar.
  std::uint32_t pixel(int x, int y) const { return std::uint32_t(wrap(y, height_) * width_ + wrap(x, width_)); }
  /// The pixel (dx, dy) from p, wrapped.
  std::uint32_t offset_pixel(std::uint32_t p, int dx, int dy) const {
    const std::uint32_t y = p / std::uint32_t(width_);
    return pixel(int(p - y * std::uint32_t(width_)) + dx, int(y) + dy);
  }
  const Texel& color(std::uint32_t p) const { return texels_[window_base(p) + std::size_t(pad_) * std::size_t(padded_width_ + 1)]; }
  /// The mean squared RGB difference (each channel in [0, 1], averaged over channels and cells) between the
  /// cells and the window at pixel p.
  float window_error(const std::vector<Grid_cell>& cells, std::uint32_t p) const {
    using Lanes = Eigen::Map<const Eigen::Array4f>;  // unaligned loads
    const Texel* window = &texels_[window_base(p)];
    // Two sums: one alone waits on the latency of each addition.
    Eigen::Array4f even = Eigen::Array4f::Zero(), odd = Eigen::Array4f::Zero();
    const std::size_t count = cells.size();
    std::size_t k = 0;
    for (; k + 1 < count; k += 2) {
      even += (Lanes(window[cells[k].offset].data()) - Lanes(cells[k].color.data())).square();
      odd += (Lanes(window[cells[k + 1].offset].data()) - Lanes(cells[k + 1].color.data())).square();
    }
    if (k != count) even += (Lanes(window[cells[k].offset].data()) - Lanes(cells[k].color.data())).square();
    even += odd;
    return ((even[0] + even[1]) + even[2]) / float(3 * count);
  }

  /// `window_error` at every pixel (errors[p]), row blocks in parallel with a parallel tag.
  template <class ConcurrencyTag>
  void all_window_errors(const std::vector<Grid_cell>& cells, std::vector<float>& errors) const {
    errors.assign(pixels(), 0.f);
    const float scale = 1.f / float(3 * cells.size());
    for_each_block<ConcurrencyTag>(std::size_t(height_), 16, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t y = begin; y != end; ++y) {
        float* row = &errors[y * std::size_t(width_)];
        for (const Grid_cell& cell : cells)
          for (int c = 0; c != 3; ++c) {
            // Cell by cell over a whole row: contiguous, so the compiler vectorizes it.
            const float* e = &planes_[c][y * std::size_t(padded_width_) + std::size_t(cell.offset)];
            const float target = cell.color[std::size_t(c)];
            for (int x = 0; x != width_; ++x) row[x] += (e[x] - target) * (e[x] - target);
          }
        for (int x = 0; x != width_; ++x) row[x] *= scale;
      }
    });
  }

  /// Pixel p's whole window (every cell, the center included), 3 N^2 values, for similarity search.
  void window(std::uint32_t p, int radius, float* out) const {
    const std::size_t base = window_base(p);
    for (int j = -radius; j <= radius; ++j)
      for (int i = -radius; i <= radius; ++i) {
        const Texel& e = texels_[base + std::size_t(cell_offset(i, j))];
        *out++ = e[0], *out++ = e[1], *out++ = e[2];
      }
  }

 private:
  static int wrap(int v, int n) { return v >= 0 && v < n ? v : IO::wrapped(v, n); }  // mostly without a division

  int width_, height_, pad_, padded_width_;
  std::array<std::vector<float>, 3> planes_;
  std::vector<Texel> texels_;
  std::vector<std::uint32_t> window_base_;  // per pixel
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_EXEMPLAR_TORUS_H
