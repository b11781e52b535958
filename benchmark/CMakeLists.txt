# Benchmark programs print JSON and are never part of ctest: scripts/bench.sh runs them.
foreach(benchmark graph_build field polar map texture scaling corpus corpus_fields commands)
  add_executable(${benchmark} ${benchmark}.cpp)
  target_link_libraries(${benchmark} PRIVATE dirfield_programs)
endforeach()
# The whole commands, as a user runs them.
target_compile_definitions(commands PRIVATE DIRFIELD_CLI_PATH="$<TARGET_FILE:dirfield_cli>")
add_dependencies(commands dirfield_cli)
