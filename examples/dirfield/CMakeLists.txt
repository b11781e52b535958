add_executable(dirfield_cli main.cpp cli.cpp info.cpp normals.cpp field.cpp field_options.cpp polar.cpp map.cpp render.cpp streamlines.cpp texture.cpp)
set_target_properties(dirfield_cli PROPERTIES OUTPUT_NAME dirfield)
target_link_libraries(dirfield_cli PRIVATE dirfield_programs)
install(TARGETS dirfield_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
