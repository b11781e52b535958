// Internal: a texture exemplar as texture synthesis reads it: RGB on a torus (the exemplar wraps around at
// its edges, as GIMP's tileable patterns do), padded so that no window needs a modulo, and the errors
// between a neighborhood grid and the exemplar's windows: for a few windows (the k-coherence candidates)
// exact, from 8-bit colors in SIMD registers, four cells at a time; for every window (the exhaustive
// search) in float, a whole row of windows at a time.
//
// A window at position (x, y) puts grid cell (i, j) (i along the texture's x axis, j along its y axis) on
// pixel (x + i, y - j): image rows grow downward while j grows to the left of the x axis, seen from outside.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_EXEMPLAR_TORUS_H
#define DIRFIELD_INTERNAL_EXEMPLAR_TORUS_H

#include <dirfield/IO/Image.h>
#include <dirfield/errors.h>
#include <dirfield/internal/parallel.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

namespace dirfield {
namespace internal {

/// An RGB color and a zero.
using Texel = std::array<float, 4>;

/// One assigned cell of a neighborhood grid: the color it holds, and where it falls in a window.
struct Grid_cell {
  Texel color;
  std::int32_t offset;  ///< padded index of the cell in the window at (0, 0)
};

/// A grid packed for `Exemplar_torus::window_error`: its assigned cells' colors as 8-bit RGB and a zero, by
/// rows, four cells to a 16-byte chunk (one SIMD register) with a mask of the assigned ones; the chunks
/// without any are left out.
struct Packed_grid {
  struct Chunk {
    std::array<std::uint8_t, 16> color, mask;
    std::int32_t offset;  ///< padded index of the chunk's first cell in the window at (0, 0)
  };
  std::vector<Chunk> chunks;
  std::size_t cells = 0;  ///< assigned
  double scale = 0;       ///< from the sum of squared 8-bit differences to the error: 1 / (255^2 * 3 * cells)
};

class Exemplar_torus {
 public:
  /// No pixel: an unassigned cell.
  static constexpr std::uint32_t no_pixel = 0xffffffffu;

  Exemplar_torus(const IO::Image& image, int pad)
      : width_(image.width), height_(image.height), pad_(pad), padded_width_(image.width + 2 * pad) {
    if (image.width <= 0 || image.height <= 0 || image.rgb.size() != std::size_t(image.width) * std::size_t(image.height) * 3)
      throw Invalid_input("texture exemplar: empty or inconsistent image");
    const std::size_t padded = std::size_t(padded_width_) * std::size_t(height_ + 2 * pad);
    for (auto& plane : planes_) plane.resize(padded);
    bytes_.assign(4 * (padded + 3), 0);  // 3 texels more: the last chunk of a window's last row reads past it
    for (int y = -pad; y != height_ + pad; ++y)
      for (int x = -pad; x != width_ + pad; ++x) {
        const std::uint8_t* p = image.pixel(IO::wrapped(x, width_), IO::wrapped(y, height_));
        const std::size_t k = padded_index(x, y);
        for (int c = 0; c != 3; ++c) planes_[c][k] = float(p[c]) / 255.f, bytes_[4 * k + std::size_t(c)] = p[c];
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
  Texel color(std::uint32_t p) const {
    const std::size_t k = color_index(p);
    return {planes_[0][k], planes_[1][k], planes_[2][k], 0.f};
  }
  /// Packs an N x N grid whose cell c (row j + r, column i + r) holds the color of exemplar pixel
  /// `pixel_of(c)`, or none where that is `no_pixel`.
  template <class Pixel_of>
  void pack(int size, Pixel_of pixel_of, Packed_grid& out) const {
    out.chunks.clear();
    out.cells = 0;
    const int r = size / 2;
    for (int j = -r; j <= r; ++j)
      for (int i0 = -r; i0 <= r; i0 += 4) {
        Packed_grid::Chunk chunk{{}, {}, cell_offset(i0, j)};
        bool any = false;
        for (int i = i0; i < i0 + 4 && i <= r; ++i) {
          const std::uint32_t p = pixel_of((j + r) * size + i + r);
          if (p == no_pixel) continue;
          std::memcpy(&chunk.color[std::size_t(4 * (i - i0))], &bytes_[4 * color_index(p)], 4);
          std::memset(&chunk.mask[std::size_t(4 * (i - i0))], 0xff, 4);  // the fourth byte is 0 in both
          any = true, ++out.cells;
        }
        if (any) out.chunks.push_back(chunk);
      }
    out.scale = out.cells ? 1 / (255. * 255. * 3. * double(out.cells)) : 0;
  }

  /// The mean squared RGB difference (each channel in [0, 1], averaged over channels and cells) between the
  /// grid and the window at pixel p. Exact: the sum of squared 8-bit differences is an integer.
  float window_error(const Packed_grid& grid, std::uint32_t p) const {
    const std::uint8_t* window = &bytes_[4 * window_base(p)];
    std::int64_t sum = 0;
#if defined(__SSE2__)
    // |w - g| as max - min in bytes, widened to 16 bits and squared and summed in pairs (madd).
    const __m128i zero = _mm_setzero_si128();
    __m128i low = zero, high = zero;
    for (const Packed_grid::Chunk& chunk : grid.chunks) {
      const __m128i w = _mm_loadu_si128(reinterpret_cast<const __m128i*>(window + 4 * std::ptrdiff_t(chunk.offset)));
      const __m128i g = _mm_loadu_si128(reinterpret_cast<const __m128i*>(chunk.color.data()));
      const __m128i m = _mm_loadu_si128(reinterpret_cast<const __m128i*>(chunk.mask.data()));
      const __m128i d = _mm_and_si128(_mm_sub_epi8(_mm_max_epu8(w, g), _mm_min_epu8(w, g)), m);
      const __m128i dl = _mm_unpacklo_epi8(d, zero), dh = _mm_unpackhi_epi8(d, zero);
      low = _mm_add_epi32(low, _mm_madd_epi16(dl, dl));
      high = _mm_add_epi32(high, _mm_madd_epi16(dh, dh));
    }
    alignas(16) std::int32_t lanes[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(lanes), _mm_add_epi32(low, high));  // below 2^31: 255^2 * 3 * 31^2
    sum = std::int64_t(lanes[0]) + lanes[1] + lanes[2] + lanes[3];
#else
    for (const Packed_grid::Chunk& chunk : grid.chunks) {
      const std::uint8_t* w = window + 4 * std::ptrdiff_t(chunk.offset);
      for (std::size_t k = 0; k != 16; ++k) {
        const int d = chunk.mask[k] ? int(w[k]) - int(chunk.color[k]) : 0;
        sum += d * d;
      }
    }
#endif
    return float(double(sum) * grid.scale);
  }

  /// The same error (in float) at every pixel: errors[p]; row blocks in parallel with a parallel tag.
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
        const std::size_t k = base + std::size_t(cell_offset(i, j));
        *out++ = planes_[0][k], *out++ = planes_[1][k], *out++ = planes_[2][k];
      }
  }

 private:
  std::size_t color_index(std::uint32_t p) const { return window_base(p) + std::size_t(pad_) * std::size_t(padded_width_ + 1); }
  static int wrap(int v, int n) { return v >= 0 && v < n ? v : IO::wrapped(v, n); }  // mostly without a division

  int width_, height_, pad_, padded_width_;
  std::array<std::vector<float>, 3> planes_;  // per channel, in [0, 1]: the exhaustive sweep's rows, colors, windows
  std::vector<std::uint8_t> bytes_;  // the texels as 8-bit RGB and a zero, for window_error
  std::vector<std::uint32_t> window_base_;  // per pixel
};

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_EXEMPLAR_TORUS_H
