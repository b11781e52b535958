// The Python module: the bindings each translation unit adds to the module.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PYTHON_BINDINGS_H
#define DIRFIELD_PYTHON_BINDINGS_H

#include <pybind11/pybind11.h>

namespace dirfield_python {

void bind_map(pybind11::module_& m);     ///< surface_map and Map (map.cpp)
void bind_trace(pybind11::module_& m);   ///< trace_streamlines, iso_contours, traced polar (trace.cpp)
void bind_output(pybind11::module_& m);  ///< render and write_ply (output.cpp)
void bind_texture(pybind11::module_& m); ///< synthesize_texture and Texture (texture.cpp)

}  // namespace dirfield_python

#endif  // DIRFIELD_PYTHON_BINDINGS_H
