add_subdirectory(dirfield)

foreach(example bunny_normals sources_and_sinks line_and_cross_fields bunny_polar bunny_to_sphere texture_bunny)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE dirfield_programs)
endforeach()
