include(sources.cmake)
add_executable(dirfield_cli main.cpp ${DIRFIELD_CLI_SOURCES})
# Two unity batches (one per core): the commands share the field pipeline's instantiations.
set_target_properties(dirfield_cli PROPERTIES OUTPUT_NAME dirfield UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
target_link_libraries(dirfield_cli PRIVATE dirfield_programs)
install(TARGETS dirfield_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
