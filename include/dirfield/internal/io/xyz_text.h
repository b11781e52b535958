// Internal: XYZ and PWN text at memory speed. The file is read in one go, cut into blocks at line ends,
// and the blocks are parsed in parallel with std::from_chars (correctly rounded, as the stream extraction
// CGAL's reader uses, so the values are the same to the bit), each straight into its place in the output.
// Only plain lines are taken this way: blank lines, '#' comments and lines of exactly 3 (or, with normals,
// 6) decimal numbers. Anything else (a point count on the first line, a missing or extra number, "inf", a
// '+' sign) makes the fast path give up, and CGAL's reader reads the file instead, with its answer and its
// errors.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_IO_XYZ_TEXT_H
#define DIRFIELD_INTERNAL_IO_XYZ_TEXT_H

#include <dirfield/internal/kernel.h>
#include <dirfield/internal/parallel.h>

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dirfield {
namespace internal {

inline bool xyz_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Whether a decimal number's digits start at p (a digit, or a point): not "inf", "nan", '+' or a second '-'.
inline bool starts_number(const char* p, const char* end) {
  return p != end && (*p == '.' || (*p >= '0' && *p <= '9'));
}

/// One row of an XYZ or PWN file.
using Xyz_row = std::pair<Point, Vector>;

/// Parses the lines of [begin, end) into `out` (room for one row per line); the number of rows, or none at
/// the first line the fast path does not take. A number is taken as std::from_chars reads it, and only if
/// its digits start it (after an optional '-': no "inf", "nan" or '+', which CGAL's reader decides) and a
/// space or the line's end follows it.
inline std::optional<std::size_t> parse_xyz_lines(const char* begin, const char* end, int numbers, Xyz_row* out) {
  double v[6];
  std::size_t rows = 0;
  for (const char* line = begin; line < end;) {
    const char* stop = static_cast<const char*>(std::memchr(line, '\n', std::size_t(end - line)));
    if (!stop) stop = end;
    const char* p = line;
    while (p != stop && *p == ' ') ++p;  // CGAL trims spaces only
    if (p != stop && *p != '#') {
      int count = 0;
      while (true) {
        while (p != stop && xyz_space(*p)) ++p;
        if (p == stop) break;
        if (count == numbers || !starts_number(p + (*p == '-'), stop)) return std::nullopt;
        const auto [last, error] = std::from_chars(p, stop, v[count]);
        // (Subnormal values: the stream extraction may refuse them; CGAL's reader decides.)
        const bool subnormal = v[count] != 0 && std::abs(v[count]) < DBL_MIN;
        if (error != std::errc() || (last != stop && !xyz_space(*last)) || subnormal) return std::nullopt;
        p = last;
        ++count;
      }
      if (count != numbers) return std::nullopt;
      out[rows++] = {Point(v[0], v[1], v[2]), numbers == 6 ? Vector(v[3], v[4], v[5]) : CGAL::NULL_VECTOR};
    }
    line = stop + 1;
  }
  return rows;
}

/// Reads an XYZ or PWN file whose lines hold `numbers` (3 or 6) numbers each, in parallel blocks parsed
/// straight into `out`; false (and `out` empty) if any line is not plain.
inline bool read_xyz_text(const std::string& filename, int numbers, Large_vector<Xyz_row>& out) {
  out.clear();
  std::ifstream in(filename, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  if (size <= 0) return false;
  // One read into pages mapped for it (Large_allocator: huge pages, no zero fill).
  const std::size_t bytes = std::size_t(size);
  Large_allocator<char> allocator;
  const std::unique_ptr<char, std::function<void(char*)>> buffer(
      allocator.allocate(bytes), [&](char* p) { allocator.deallocate(p, bytes); });
  in.seekg(0);
  if (!in.read(buffer.get(), size)) return false;
  const std::string_view text(buffer.get(), bytes);
  // Blocks of about 4 MiB, each starting after a line end: the same blocks at any thread count.
  constexpr std::size_t block = std::size_t(4) << 20;
  std::vector<std::size_t> starts = {0};
  while (starts.back() + block < text.size()) {
    const std::size_t cut = text.find('\n', starts.back() + block);
    if (cut == std::string_view::npos) break;
    starts.push_back(cut + 1);
  }
  starts.push_back(text.size());
  const std::size_t blocks = starts.size() - 1;
  // Room for one row per line: each block writes its rows from its first line's place on.
  std::vector<std::size_t> first(blocks + 1, 0), rows(blocks, 0);
  for_each_index<CGAL::Parallel_if_available_tag>(blocks, [&](std::size_t i) {
    first[i + 1] = std::size_t(std::count(text.data() + starts[i], text.data() + starts[i + 1], '\n')) + 1;
  });
  for (std::size_t i = 0; i != blocks; ++i) first[i + 1] += first[i];
  out.resize(first.back());
  std::atomic<bool> plain{true};
  for_each_index<CGAL::Parallel_if_available_tag>(blocks, [&](std::size_t i) {
    const char* block_begin = text.data() + starts[i];
    const char* block_end = text.data() + starts[i + 1];
    const auto parsed = parse_xyz_lines(block_begin, block_end, numbers, out.data() + first[i]);
    if (parsed)
      rows[i] = *parsed;
    else
      plain = false;
  });
  if (!plain) {
    out.clear();
    return false;
  }
  // Close the gaps blank lines and comments left.
  std::size_t total = rows[0];
  for (std::size_t i = 1; i != blocks; ++i) {
    const auto from = out.begin() + std::ptrdiff_t(first[i]);
    if (total != first[i]) std::copy(from, from + std::ptrdiff_t(rows[i]), out.begin() + std::ptrdiff_t(total));
    total += rows[i];
  }
  out.resize(total);
  return true;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_IO_XYZ_TEXT_H
