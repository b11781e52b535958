// Where the test, example and benchmark programs find the real data (CGAL's demo data, extracted by
// scripts/get-data.sh): $DIRFIELD_DATA_DIR if set, otherwise the folder CMake compiled in (build/data).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PROGRAMS_DATA_H
#define DIRFIELD_PROGRAMS_DATA_H

#include <cstdlib>
#include <filesystem>
#include <string>

#ifndef DIRFIELD_DEFAULT_DATA_DIR
#define DIRFIELD_DEFAULT_DATA_DIR "build/data"
#endif

namespace dirfield_data {

inline std::string directory() {
  const char* env = std::getenv("DIRFIELD_DATA_DIR");
  return env && *env ? env : DIRFIELD_DEFAULT_DATA_DIR;
}

/// The full path of a data file, e.g. file("meshes/bunny00.off").
inline std::string file(const std::string& relative) { return directory() + "/" + relative; }

inline bool available(const std::string& relative) { return std::filesystem::exists(file(relative)); }

}  // namespace dirfield_data

#endif  // DIRFIELD_PROGRAMS_DATA_H
