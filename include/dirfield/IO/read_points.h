// dirfield: reading point sets (PLY, OFF, XYZ, PWN) through CGAL's readers, with the checks they lack.
//
// `read_points(filename, output, np)` reads every point, and its normal where the file has normals
// (PLY nx ny nz, XYZ lines of six numbers, PWN), into `output` through the point and normal maps of `np`.
// The format comes from the file's extension. For OFF files only the vertices are read.
//
// CGAL's readers accept some bad files silently (a truncated OFF, a binary PLY holding NaN) and print their
// own messages on std::cerr; here every problem becomes one `IO_error` naming the file ("scan.off: the
// header declares 1000 points but the file holds 800 (truncated?)"), and CGAL's message is folded into it.
// Normals are passed through as read; `prepare_normals` checks them.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_IO_READ_POINTS_H
#define DIRFIELD_IO_READ_POINTS_H

#include <dirfield/errors.h>
#include <dirfield/internal/io/xyz_text.h>
#include <dirfield/internal/kernel.h>
#include <dirfield/parameters.h>

#include <CGAL/IO/read_points.h>
#include <CGAL/Point_set_3.h>
#include <CGAL/property_map.h>
#include <CGAL/value_type_traits.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace dirfield {
/// Files: point sets (read PLY, OFF, XYZ, PWN; write PLY), polylines (OBJ), images (PNG) and texture
/// exemplars.
namespace IO {

/// What `read_points` found in a file.
struct Point_file_info {
  std::string format;        ///< "ply", "off", "xyz" or "pwn"
  std::size_t points = 0;    ///< the number of points read
  bool has_normals = false;  ///< whether the file has normals (else none were written)
};

namespace internal {

using dirfield::Point;
using dirfield::Vector;

/// The format, and what the header (where the format has one) says.
struct Point_file_header {
  std::string format;
  bool has_normals = false;
  std::optional<std::size_t> declared_points;
};

inline std::string lowercase_extension(const std::string& filename) {
  const std::size_t dot = filename.find_last_of('.');
  std::string ext = dot == std::string::npos ? std::string() : filename.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

inline Point_file_header read_ply_header(std::istream& in, const std::string& filename) {
  Point_file_header header{"ply", false, std::nullopt};
  std::string line, word;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) throw IO_error(filename + ": not a PLY file");
  bool in_vertex = false, normal[3] = {false, false, false}, coordinate[3] = {false, false, false};
  bool format = false, element = false;  // seen (CGAL's reader crashes on a property before any element)
  while (std::getline(in, line)) {
    std::istringstream words(line);
    word.clear();  // an empty line is no keyword
    words >> word;
    if (word == "format") {
      std::string kind;
      words >> kind;
      if (kind != "ascii" && kind != "binary_little_endian" && kind != "binary_big_endian")
        throw IO_error(filename + ": unknown PLY format '" + kind + "'");
      format = true;
      continue;
    }
    if (!format && (word == "element" || word == "property" || word == "end_header"))
      throw IO_error(filename + ": the PLY header has no format line before its elements");
    if (word == "property" && !element) throw IO_error(filename + ": a PLY property comes before any element");
    if (word == "end_header") {
      if (!header.declared_points) throw IO_error(filename + ": the PLY header has no vertex element");
      for (int i = 0; i != 3; ++i)
        if (!coordinate[i]) throw IO_error(filename + ": the PLY vertex element has no " + "xyz"[i] + " property");
      header.has_normals = normal[0] && normal[1] && normal[2];
      return header;
    }
    if (word == "element") {
      std::string name;
      std::size_t count = 0;
      words >> name >> count;
      element = true;
      in_vertex = name == "vertex";
      if (in_vertex) header.declared_points = count;
    } else if (word == "property" && in_vertex) {
      std::string type, name;
      words >> type >> name;
      for (int i = 0; i != 3; ++i) {
        const bool is_coordinate = name == std::string(1, "xyz"[i]), is_normal = name == std::string("n") + "xyz"[i];
        // CGAL's reader takes coordinates and normals as float or double only (another type crashes it).
        if ((is_coordinate || is_normal) && type != "float" && type != "float32" && type != "double" && type != "float64")
          throw IO_error(filename + ": the PLY property " + name + " has type " + type + " (expected float or double)");
        coordinate[i] = coordinate[i] || is_coordinate;
        normal[i] = normal[i] || is_normal;
      }
    }
  }
  throw IO_error(filename + ": the PLY header is not terminated by end_header");
}

inline Point_file_header read_off_header(std::istream& in, const std::string& filename) {
  Point_file_header header{"off", false, std::nullopt};
  std::string token;
  auto next = [&](std::string& t) {  // skips '#' comments
    while (in >> t) {
      if (t[0] != '#') return true;
      std::getline(in, t);
    }
    return false;
  };
  if (!next(token) || token.size() < 3 || token.compare(token.size() - 3, 3, "OFF") != 0)
    throw IO_error(filename + ": not an OFF file (it must start with OFF)");
  if (!next(token)) throw IO_error(filename + ": the OFF header has no vertex count");
  try {
    std::size_t used = 0;
    const long long count = std::stoll(token, &used);
    if (used != token.size() || count < 0) throw std::invalid_argument(token);
    header.declared_points = std::size_t(count);
  } catch (const std::exception&) {
    throw IO_error(filename + ": the OFF header's vertex count '" + token + "' is not a number");
  }
  return header;
}

/// Sniffs the format and header of `filename`; throws `IO_error` if it cannot be opened or has an unknown
/// extension.
inline Point_file_header read_header(const std::string& filename) {
  std::ifstream in(filename, std::ios::binary);
  if (!in) throw IO_error(filename + ": cannot open (missing or unreadable)");
  const std::string ext = lowercase_extension(filename);
  if (ext == "ply") return read_ply_header(in, filename);
  if (ext == "off") return read_off_header(in, filename);
  if (ext == "pwn") return {"pwn", true, std::nullopt};
  if (ext == "xyz") {
    // Normals are there if the first line with numbers has six of them.
    std::string line;
    while (std::getline(in, line)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t\r")] == '#')
        continue;
      std::istringstream words(line);
      int count = 0;
      for (std::string w; words >> w;) ++count;
      return {"xyz", count >= 6, std::nullopt};
    }
    return {"xyz", false, std::nullopt};
  }
  throw IO_error(filename + ": unknown point file extension '" + ext + "' (use .ply, .off, .xyz or .pwn)");
}

/// Captures what CGAL's readers print on std::cerr for the time of a read.
class Cerr_capture {
 public:
  Cerr_capture() : old_(std::cerr.rdbuf(captured_.rdbuf())) {}
  ~Cerr_capture() { std::cerr.rdbuf(old_); }
  /// The first line printed, or "".
  std::string first_line() const {
    std::string s = captured_.str();
    s = s.substr(0, s.find('\n'));
    return s;
  }

 private:
  std::ostringstream captured_;
  std::streambuf* old_;
};

/// Reads and checks the points of `filename` in working precision.
inline Large_vector<std::pair<Point, Vector>> read_checked(const std::string& filename, Point_file_header& header) {
  header = read_header(filename);
  using Point_and_normal = std::pair<Point, Vector>;
  Large_vector<Point_and_normal> read;
  bool ok = false;
  std::string cgal_message;
  if (header.format == "xyz" || header.format == "pwn")  // plain lines at memory speed, else CGAL's reader
    ok = dirfield::internal::read_xyz_text(filename, header.has_normals ? 6 : 3, read);
  if (!ok) {
    Cerr_capture capture;
    ok = CGAL::IO::read_points(filename, std::back_inserter(read),
                               CGAL::parameters::point_map(CGAL::First_of_pair_property_map<Point_and_normal>())
                                   .normal_map(CGAL::Second_of_pair_property_map<Point_and_normal>()));
    cgal_message = capture.first_line();
  }
  if (!ok)
    throw IO_error(filename + ": malformed or truncated " + header.format + " file after " +
                   std::to_string(read.size()) + " points" + (cgal_message.empty() ? "" : " (" + cgal_message + ")"));
  if (header.declared_points && *header.declared_points != read.size())
    throw IO_error(filename + ": the header declares " + std::to_string(*header.declared_points) +
                   " points but the file holds " + std::to_string(read.size()) + " (truncated?)");
  if (read.empty()) throw IO_error(filename + ": no points");
  for (std::size_t i = 0; i != read.size(); ++i)
    if (!dirfield::internal::is_finite(read[i].first))
      throw IO_error(filename + ": point " + std::to_string(i) + " has a non-finite coordinate");
  return read;
}

}  // namespace internal

/// Reads the points of `filename`, and their normals if the file has them (otherwise the normals are left
/// as the value type's default). Each element is default-constructed, filled through the maps of `np`
/// (`point_map`, and `normal_map` if given) and written to `output`, in file order. The format comes from
/// the extension (in any case): .ply, .off (the vertices), .xyz or .pwn.
///
/// \tparam OutputIteratorValueType the element type written to `output`, the key type of the maps
/// \tparam OutputIterator an output iterator of `OutputIteratorValueType`
/// \tparam NamedParameters a sequence of named parameters
/// \param filename the file
/// \param output where the elements go
/// \param np a sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{point_map}
///     \cgalParamDescription{where each element's point is written (converted to the map's point type)}
///     \cgalParamType{a writable \ref PointMap of `OutputIteratorValueType`}
///     \cgalParamDefault{`CGAL::Identity_property_map<OutputIteratorValueType>` (the elements are points)}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_map}
///     \cgalParamDescription{where each element's normal is written, if the file has normals}
///     \cgalParamType{a writable \ref NormalMap of `OutputIteratorValueType`}
///     \cgalParamDefault{none: the normals are not read}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the format, the number of points read, and whether the file has normals
/// \throws IO_error naming the file: it is missing or unreadable, has an unknown extension, is malformed or
///   truncated (a header count the file does not hold included), has no points, or has a non-finite
///   coordinate
template <class OutputIteratorValueType, class OutputIterator, class NamedParameters>
Point_file_info read_points(const std::string& filename, OutputIterator output, const NamedParameters& np) {
  using Helper = dirfield::internal::Np_helper<std::vector<OutputIteratorValueType>, NamedParameters>;
  using User_point = typename Helper::Point;
  using FT = typename CGAL::Kernel_traits<User_point>::Kernel::FT;
  auto point_map = Helper::get_point_map(np);
  internal::Point_file_header header;
  const auto read = internal::read_checked(filename, header);
  for (const auto& [p, n] : read) {
    OutputIteratorValueType element{};
    put(point_map, element, User_point(FT(p.x()), FT(p.y()), FT(p.z())));
    if constexpr (Helper::has_normal_map()) {
      auto normal_map = Helper::get_normal_map(np);
      using User_vector = typename boost::property_traits<decltype(normal_map)>::value_type;
      if (header.has_normals) put(normal_map, element, dirfield::internal::from_work_vector<User_vector>(n));
    }
    *output++ = element;
  }
  return {header.format, read.size(), header.has_normals};
}

/// Reads the points of `filename`, as the overload above, with the element type deduced from `output` (the
/// value type of the output iterator, through `CGAL::value_type_traits`: a back inserter's container's).
///
/// \tparam OutputIterator an output iterator
/// \tparam NamedParameters a sequence of named parameters
/// \param filename the file
/// \param output where the elements go
/// \param np an optional sequence of named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{point_map}
///     \cgalParamDescription{where each element's point is written}
///     \cgalParamType{a writable \ref PointMap of the element type}
///     \cgalParamDefault{`CGAL::Identity_property_map` of the element type (the elements are points)}
///   \cgalParamNEnd
///   \cgalParamNBegin{normal_map}
///     \cgalParamDescription{where each element's normal is written, if the file has normals}
///     \cgalParamType{a writable \ref NormalMap of the element type}
///     \cgalParamDefault{none: the normals are not read}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
///
/// \returns the format, the number of points read, and whether the file has normals
/// \throws IO_error as the overload above
template <class OutputIterator, class NamedParameters = parameters::Default_named_parameters>
Point_file_info read_points(const std::string& filename, OutputIterator output,
                            const NamedParameters& np = parameters::default_values()) {
  return read_points<typename CGAL::value_type_traits<OutputIterator>::type>(filename, output, np);
}

/// Reads `filename` into a `CGAL::Point_set_3`, adding a normal map if the file has normals. The points are
/// appended to those the set has.
/// \tparam P the point set's point type, a `Point_3` of a CGAL kernel
/// \tparam V the point set's vector type, a `Vector_3` of a CGAL kernel
/// \param filename the file \param point_set the point set
/// \returns the format, the number of points read, and whether the file has normals
/// \throws IO_error as `read_points`
template <class P, class V>
Point_file_info read_point_set(const std::string& filename, CGAL::Point_set_3<P, V>& point_set) {
  using FT = typename CGAL::Kernel_traits<P>::Kernel::FT;
  internal::Point_file_header header;
  const auto read = internal::read_checked(filename, header);
  if (header.has_normals) point_set.add_normal_map();
  point_set.reserve(point_set.size() + read.size());
  for (const auto& [p, n] : read) {
    auto it = point_set.insert(P(FT(p.x()), FT(p.y()), FT(p.z())));
    if (header.has_normals) point_set.normal(*it) = dirfield::internal::from_work_vector<V>(n);
  }
  return {header.format, read.size(), header.has_normals};
}

}  // namespace IO
}  // namespace dirfield

#endif  // DIRFIELD_IO_READ_POINTS_H
