/// \file
/// The library's version (semantic versioning). CMakeLists.txt checks that its project version is this one.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_VERSION_H
#define DIRFIELD_VERSION_H

/// The major version: changes that break code written for the previous one.
#define DIRFIELD_VERSION_MAJOR 0
/// The minor version: additions.
#define DIRFIELD_VERSION_MINOR 1
/// The patch version: fixes.
#define DIRFIELD_VERSION_PATCH 0
/// The version as a string, "MAJOR.MINOR.PATCH".
#define DIRFIELD_VERSION "0.1.0"

#endif  // DIRFIELD_VERSION_H
