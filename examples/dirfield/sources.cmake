# The command-line program's sources but its main(): the program and the fuzz target (test/fuzz) share them.
set(DIRFIELD_CLI_SOURCES cli.cpp info.cpp normals.cpp field.cpp field_options.cpp polar.cpp map.cpp render.cpp
    streamlines.cpp texture.cpp export.cpp point_set.cpp)
list(TRANSFORM DIRFIELD_CLI_SOURCES PREPEND ${CMAKE_CURRENT_LIST_DIR}/)
