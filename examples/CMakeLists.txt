add_subdirectory(dirfield)

foreach(example bunny_normals)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE dirfield_programs)
endforeach()
