// dirfield: polylines as a Wavefront OBJ file (`v x y z` lines, then one `l i j ...` line per polyline,
// 1-based; a closed polyline repeats its first vertex), which CloudCompare and Blender read as lines (MeshLab
// reads only the vertices). The file appears
// whole or not at all; a non-finite coordinate is an error.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_IO_WRITE_OBJ_H
#define DIRFIELD_IO_WRITE_OBJ_H

#include <dirfield/errors.h>
#include <dirfield/internal/Atomic_file.h>
#include <dirfield/internal/kernel.h>

#include <cmath>
#include <iomanip>
#include <string>
#include <vector>

namespace dirfield {
namespace IO {

/// A polyline to write: its points, and whether the last joins the first.
struct OBJ_polyline {
  const std::vector<dirfield::Point>* points;  ///< not owned: must outlive the write
  bool closed = false;                                  ///< the last point joins the first
};

/// Writes polylines as OBJ lines (a polyline of fewer than 2 points gets its vertices but no `l` line),
/// whole or not at all.
/// \param filename the file
/// \param polylines the polylines \pre each one's `points` is not null
/// \throws Invalid_input for a non-finite point
/// \throws IO_error if the file cannot be written
inline void write_OBJ_polylines(const std::string& filename, const std::vector<OBJ_polyline>& polylines) {
  dirfield::internal::Atomic_file file(filename, std::ios::out);
  std::ostream& out = file.stream();
  out << "# written by dirfield: " << polylines.size() << " polylines\n" << std::setprecision(9);
  for (const OBJ_polyline& line : polylines)
    for (const auto& p : *line.points) {
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
        throw Invalid_input(filename + ": a polyline point is not finite");
      out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
  std::size_t first = 1;
  for (const OBJ_polyline& line : polylines) {
    const std::size_t n = line.points->size();
    if (n >= 2) {
      out << 'l';
      for (std::size_t i = 0; i != n; ++i) out << ' ' << first + i;
      if (line.closed) out << ' ' << first;
      out << '\n';
    }
    first += n;
  }
  file.commit();
}

}  // namespace IO
}  // namespace dirfield

#endif  // DIRFIELD_IO_WRITE_OBJ_H
