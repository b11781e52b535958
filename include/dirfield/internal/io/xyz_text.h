// Internal: XYZ and PWN text at memory speed. The file is read in one go, cut into blocks at line ends,
// and the blocks are parsed in parallel with std::from_chars (correctly rounded, as the stream extraction
// CGAL's reader uses, so the values are the same to the bit). Only plain lines are taken this way: blank
// lines, '#' comments and lines of exactly 3 (or, with normals, 6) decimal numbers. Anything else (a point
// count on the first line, a missing or extra number, "inf", a '+' sign) makes the fast path give up, and
// CGAL's reader reads the file as before, with its answer and its errors.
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
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dirfield {
namespace internal {

/// Whether [p, end) is a plain decimal number: digits, at most one point, an optional exponent.
inline bool plain_number(const char* p, const char* end) {
  if (p != end && *p == '-') ++p;
  bool digits = false;
  while (p != end && *p >= '0' && *p <= '9') ++p, digits = true;
  if (p != end && *p == '.') {
    ++p;
    while (p != end && *p >= '0' && *p <= '9') ++p, digits = true;
  }
  if (!digits) return false;
  if (p != end && (*p == 'e' || *p == 'E')) {
    ++p;
    if (p != end && (*p == '-' || *p == '+')) ++p;
    if (p == end || *p < '0' || *p > '9') return false;
    while (p != end && *p >= '0' && *p <= '9') ++p;
  }
  return p == end;
}

inline bool xyz_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Parses the lines of [begin, end) into `out`; false at the first line the fast path does not take.
inline bool parse_xyz_lines(const char* begin, const char* end, int numbers,
                            std::vector<std::pair<Point, Vector>>& out) {
  double v[6];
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
        const char* token = p;
        while (p != stop && !xyz_space(*p)) ++p;
        if (count == numbers || !plain_number(token, p)) return false;
        const auto [last, error] = std::from_chars(token, p, v[count]);
        // (Subnormal values: the stream extraction may refuse them; CGAL's reader decides.)
        if (error != std::errc() || last != p || (v[count] != 0 && std::abs(v[count]) < DBL_MIN)) return false;
        ++count;
      }
      if (count != numbers) return false;
      out.emplace_back(Point(v[0], v[1], v[2]), numbers == 6 ? Vector(v[3], v[4], v[5]) : CGAL::NULL_VECTOR);
    }
    line = stop + 1;
  }
  return true;
}

/// Reads an XYZ or PWN file whose lines hold `numbers` (3 or 6) numbers each, in parallel blocks; false
/// (and `out` empty) if any line is not plain.
inline bool read_xyz_text(const std::string& filename, int numbers, std::vector<std::pair<Point, Vector>>& out) {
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
  std::vector<std::vector<std::pair<Point, Vector>>> parts(starts.size() - 1);
  std::atomic<bool> plain{true};
  for_each_block<CGAL::Parallel_if_available_tag>(parts.size(), 1, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i != end; ++i) {
      const char *first = text.data() + starts[i], *last = text.data() + starts[i + 1];
      parts[i].reserve(std::size_t(std::count(first, last, '\n')) + 1);
      if (!parse_xyz_lines(first, last, numbers, parts[i])) plain = false;
    }
  });
  if (!plain) return false;
  std::size_t total = 0;
  for (const auto& part : parts) total += part.size();
  out.reserve(total);
  for (const auto& part : parts) out.insert(out.end(), part.begin(), part.end());
  return true;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_IO_XYZ_TEXT_H
