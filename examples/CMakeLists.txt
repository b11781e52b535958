add_subdirectory(dirfield)

foreach(example manual_samples bunny_normals sources_and_sinks line_and_cross_fields bunny_polar bunny_to_sphere texture_bunny)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE dirfield_programs)
endforeach()

# The manual's samples run on a sphere they make themselves (the ASan suite leaves this out: it builds only
# the tests and the program, see CMakePresets.json).
if(BUILD_TESTING)
  add_test(NAME manual_samples COMMAND manual_samples ${CMAKE_CURRENT_BINARY_DIR}/manual_samples_output)
endif()
