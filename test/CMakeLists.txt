find_package(Catch2 2 REQUIRED)
include(Catch)

# Few translation units: CGAL's templates compile slowly.
add_executable(dirfield_tests
  main.cpp test_graph.cpp test_normals.cpp test_io.cpp test_generic.cpp test_cli.cpp test_field.cpp test_guides.cpp test_surface.cpp test_map.cpp test_texture.cpp test_optimum.cpp)
target_link_libraries(dirfield_tests PRIVATE dirfield_programs Catch2::Catch2)
target_compile_definitions(dirfield_tests PRIVATE DIRFIELD_CLI="$<TARGET_FILE:dirfield_cli>")
add_dependencies(dirfield_tests dirfield_cli)
catch_discover_tests(dirfield_tests)
