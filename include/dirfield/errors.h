// dirfield: the exceptions the library throws.
//
// Every error message names the input and the problem ("point 1234 has a non-finite coordinate"); the
// command-line program prefixes the file name and exits with code 1.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_ERRORS_H
#define DIRFIELD_ERRORS_H

#include <stdexcept>
#include <string>

namespace dirfield {

/// The input data cannot be used: empty, non-finite, degenerate, or an option that makes no sense for it.
struct Invalid_input : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// A file cannot be read or written: missing, malformed, truncated, or not writable.
struct IO_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A computation would exceed a resource guard (for instance a radius so large that the graph does not fit).
struct Resource_error : std::length_error {
  using std::length_error::length_error;
};

}  // namespace dirfield

#endif  // DIRFIELD_ERRORS_H
