# The Python module `dirfield`: the package in dirfield/ and its compiled part `dirfield._dirfield`, laid out
# in the build tree as installed, so that PYTHONPATH=<build>/python imports it.
pybind11_add_module(dirfield_python MODULE NO_EXTRAS src/module.cpp src/map.cpp src/trace.cpp src/output.cpp
                    src/texture.cpp)
set_target_properties(dirfield_python PROPERTIES
  OUTPUT_NAME _dirfield
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/dirfield
  CXX_VISIBILITY_PRESET hidden)
target_link_libraries(dirfield_python PRIVATE dirfield::dirfield)
target_compile_options(dirfield_python PRIVATE -Wall -Wextra)
configure_file(dirfield/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/dirfield/__init__.py COPYONLY)

# Where `cmake --install` puts the package, relative to the prefix: the directory the interpreter searches
# under /usr/local (Debian's Python: dist-packages).
if(Python_SITEARCH MATCHES "dist-packages")
  set(dirfield_python_packages dist-packages)
else()
  set(dirfield_python_packages site-packages)
endif()
set(DIRFIELD_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/${dirfield_python_packages}"
    CACHE STRING "Where the Python package is installed, relative to the prefix")
install(TARGETS dirfield_python DESTINATION ${DIRFIELD_PYTHON_INSTALL_DIR}/dirfield)
install(FILES dirfield/__init__.py DESTINATION ${DIRFIELD_PYTHON_INSTALL_DIR}/dirfield)

if(DIRFIELD_BUILD_TESTS AND BUILD_TESTING AND DIRFIELD_BUILD_EXAMPLES)
  # The pytest suite, against the build tree's module and program.
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  # The example scripts, on the data.
  add_test(NAME python_example_sparse_directions
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/sparse_directions.py
                   ${DIRFIELD_DATA_DIR}/meshes/bunny00.off ${CMAKE_CURRENT_BINARY_DIR}/sparse_directions.png)
  add_test(NAME python_example_bunny_to_sphere
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/bunny_to_sphere.py
                   ${DIRFIELD_DATA_DIR}/meshes/bunny00.off ${CMAKE_CURRENT_BINARY_DIR}/bunny_to_sphere.png)
  set_tests_properties(python_tests python_example_sparse_directions python_example_bunny_to_sphere PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};DIRFIELD_CLI=$<TARGET_FILE:dirfield_cli>;DIRFIELD_DATA_DIR=${DIRFIELD_DATA_DIR}")
endif()
