find_package(Catch2 2 REQUIRED)
include(Catch)

# Few translation units: CGAL's templates compile slowly, and the test files share most of their
# instantiations, so they are compiled as two unity batches, one per core (two test files together
# compile in the time of one; test names and helpers must therefore be unique across files).
add_executable(dirfield_tests
  main.cpp test_graph.cpp test_field.cpp test_map.cpp test_generic.cpp test_cli.cpp
  test_normals.cpp test_io.cpp test_guides.cpp test_surface.cpp test_texture.cpp test_optimum.cpp)
set_target_properties(dirfield_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
set_source_files_properties(main.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)  # Catch's main, compiled once
target_link_libraries(dirfield_tests PRIVATE dirfield_programs Catch2::Catch2)
target_compile_definitions(dirfield_tests PRIVATE DIRFIELD_CLI="$<TARGET_FILE:dirfield_cli>")
add_dependencies(dirfield_tests dirfield_cli)
# Test names must not hold ';' (CMake would split them into names that match no test). --warn NoTests
# makes a name that matches nothing fail instead of passing silently.
# The sanitizer build leaves out the tests on the real scans ([data]: the bunny, the hand, the kitten) and the
# [slow] ones (every point traced on a 20k sphere; two sphere maps; sphere textures from six starts): they
# run the same code as the other tests on larger inputs, and take most of an hour under ASan without threads.
option(DIRFIELD_TESTS_WITHOUT_DATA "Leave out the [data] and [slow] tests (the asan preset does)" OFF)
if(DIRFIELD_TESTS_WITHOUT_DATA)
  catch_discover_tests(dirfield_tests TEST_SPEC "~[data]~[slow]" EXTRA_ARGS --warn NoTests)
else()
  catch_discover_tests(dirfield_tests EXTRA_ARGS --warn NoTests)
  # Every command of the program on the bunny gives the outputs listed in output_hashes.txt, to the bit:
  # a change meant to keep the behaviour (a restructuring) must keep them; one that changes an output
  # updates the list (scripts/output-hashes.sh DIRFIELD DATA > test/output_hashes.txt) in the same commit.
  add_test(NAME cli_output_hashes
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/output-hashes.sh $<TARGET_FILE:dirfield_cli> ${DIRFIELD_DATA_DIR}
                   --check ${CMAKE_CURRENT_SOURCE_DIR}/output_hashes.txt)
endif()

# The viewer-friendly PLY of `dirfield export`, read back by an independent reader (Debian's python3-meshio).
find_program(DIRFIELD_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(DIRFIELD_SYSTEM_PYTHON)
  add_test(NAME cli_export_read_back_by_meshio
           COMMAND ${DIRFIELD_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/viewer_export.py $<TARGET_FILE:dirfield_cli>)
endif()
